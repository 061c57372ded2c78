// Per-run metrics from ground truth (paper-setups.md, "What the paper claims, as measurable
// criteria"; DESIGN.md, "What a run reports"), and pass/fail against a scenario's criteria.
//
// Definitions (body = disc of the recorded radius; clearance = surface-to-surface distance,
// negative = penetration; obstacles = the static scene's walls, tables and boxes whose height
// range overlaps the robot's [0, robot_height_m], open intervals, as world::Clearance):
// - following error: |robot − slot| on samples with a slot; mean is time-weighted.
// - ripple: at each sample, the distance from the robot's position to the polyline its current
//   target (person or robot) has walked so far, extended backwards along the target's initial
//   heading (robots start behind it); RMS over samples with a target.
// - collision: a contiguous run of samples in which the robot's body overlaps one body (an
//   obstacle, the person, a passer-by, another robot). Its cause is judged at the first overlapping
//   sample and the one before: kRobotMovedTowards if the robot's velocity component towards the
//   contact exceeded moving_towards_speed_mps; else kPasserByWalkedIntoStoppedRobot if the robot
//   was stopped (|v| ≤ stop_speed_mps) and a passer-by moved towards it; else kOther.
// - protective stop (Figure 6): an event starts when a passer-by comes inside
//   passer_by_allowed_distance_m of a robot (surface distance); the reaction time runs until the
//   robot's |speed| ≤ stop_speed_mps. Each event is reported.
// - rehabilitee standstill: samples in which her speed ≤ stop_speed_mps; the total and the longest
//   contiguous spell (time-weighted). In the families she walks on for the whole run, so a long
//   spell is her being boxed in by her escort (an attentive walker waits for the robots).
// - the rehabilitee's clearance to the static scene: her disc to walls and to the bodies she
//   cannot step over (z_max > person_step_over_height_m; she steps over low tables), and the time
//   her disc overlapped one. Not a robot's doing: a check of the simulated walk itself (her walker
//   keeps a margin from those bodies), so a world-model bug is seen in every report instead of in
//   replays (10a3ec0 fixed one: she walked through dining tables after stepping round robots).
// - formation health: a sample is healthy if every robot has a slot and is within
//   formation_threshold_m of it; the health is the time-weighted fraction of healthy samples.
// - time weights: each sample counts for the time to the next one (the last for the one before).
// Cost: linear in samples × (robots × (static primitives + passers-by + robots)); the ripple uses a
// grid index over each trail (bench_metrics: 45 ms for 120 s at 100 Hz, two robots, setup h).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmcare/metrics/recording.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::metrics {

struct MetricsOptions {
  double passer_by_allowed_distance_m = 0.5;
  double formation_threshold_m = 0.5;
  double stop_speed_mps = 0.02;            // |v| at or below this counts as standing still
  double moving_towards_speed_mps = 0.02;  // velocity towards a contact above this: robot's fault
  double person_step_over_height_m = 0.3;  // the rehabilitee steps over bodies this low or lower
  bool keep_time_series = true;            // fill RunMetrics::series (for CSV)
};

// What a robot touched.
enum class ContactKind : std::uint8_t { kWall, kTable, kBox, kPerson, kPasserBy, kRobot };
const char* ContactKindName(ContactKind kind);

enum class CollisionCause : std::uint8_t {
  kRobotMovedTowards,
  kPasserByWalkedIntoStoppedRobot,
  kOther,
};
const char* CollisionCauseName(CollisionCause cause);

struct CollisionEvent {
  int robot = 0;
  double start_time_s = 0.0;
  double duration_s = 0.0;         // time-weighted length of the overlap
  ContactKind what = ContactKind::kWall;
  int what_index = -1;             // scene body id (obstacles), passer-by or robot index; −1 person
  double max_penetration_m = 0.0;  // deepest overlap, > 0
  CollisionCause cause = CollisionCause::kOther;
  bool robot_caused() const { return cause == CollisionCause::kRobotMovedTowards; }
};

struct ProtectiveStopEvent {
  int robot = 0;
  int passer_by = 0;
  double enter_time_s = 0.0;     // the passer-by came inside the allowed distance
  bool stopped = false;          // the robot's speed reached zero while it was inside
  double reaction_time_s = 0.0;  // enter → speed zero (valid if stopped)
  double inside_duration_s = 0.0;
  bool left = false;             // the passer-by left the allowed distance before the run ended
};

struct RobotMetrics {
  double mean_following_error_m = 0.0;
  double max_following_error_m = 0.0;
  double min_clearance_obstacles_m = 0.0;  // +inf if no obstacle qualifies
  double min_clearance_person_m = 0.0;
  double min_clearance_passers_by_m = 0.0; // +inf without passers-by
  double min_clearance_robots_m = 0.0;     // +inf for a team of one
  double ripple_rms_m = 0.0;
  double max_lateral_deviation_m = 0.0;
  std::array<double, kRobotModeCount> time_in_mode_s{};
  // Time in mode kStopped by what fired the stop (index: StopCause; kNone: not reported).
  std::array<double, kStopCauseCount> time_stopped_by_cause_s{};
  // Where mean_following_error_m accrued: the error integral over the samples in each mode,
  // divided by the same time as the mean, so the parts sum to it (index: RobotMode). A stop's
  // cost shows partly here and partly in the following that catches up after it.
  std::array<double, kRobotModeCount> following_error_by_mode_m{};
  // The kStopped part of it by what fired the stop (index: StopCause).
  std::array<double, kStopCauseCount> following_error_stopped_by_cause_m{};
  double target_lost_s = 0.0;
  int robot_caused_collisions = 0;
  int passer_by_contacts = 0;  // kPasserByWalkedIntoStoppedRobot
  int other_contacts = 0;
};

// A time interval [start, end] in which the formation was not healthy.
struct Interval {
  double start_time_s = 0.0;
  double end_time_s = 0.0;
};

struct TeamMetrics {
  double formation_health = 0.0;  // fraction of time healthy, [0, 1]
  std::vector<Interval> unhealthy_intervals;
};

// Per-sample series for CSV output (indexed [robot][sample]).
struct TimeSeries {
  std::vector<double> time_s;
  std::vector<std::vector<double>> following_error_m;  // NaN without slot
  std::vector<std::vector<double>> clearance_obstacles_m;
  std::vector<std::vector<double>> clearance_people_m;
  std::vector<std::vector<double>> lateral_deviation_m;  // NaN without target
  std::vector<bool> formation_healthy;
};

// Pass criteria (scenario::CriteriaOf fills these from a scenario file); absent = not checked.
struct PassCriteria {
  std::optional<int> max_robot_caused_collisions;
  std::optional<int> max_passer_by_contacts;
  std::optional<double> min_clearance_to_person_m;
  std::optional<double> min_clearance_to_obstacles_m;
  std::optional<double> max_mean_following_error_m;  // per robot
  std::optional<double> max_following_error_m;
  std::optional<double> max_ripple_rms_m;            // per robot
  std::optional<double> max_protective_stop_reaction_s;
  std::optional<double> min_formation_health;
};

struct CriterionResult {
  std::string name;      // the scenario field, e.g. "max_mean_following_error_m"
  double limit = 0.0;
  double measured = 0.0;  // the worst value over robots / events
  bool passed = false;
};

struct RunMetrics {
  std::string name;
  double duration_s = 0.0;
  int sample_count = 0;
  std::vector<RobotMetrics> robots;
  TeamMetrics team;
  std::vector<CollisionEvent> collisions;  // in order of start time
  std::vector<ProtectiveStopEvent> protective_stops;
  double person_standstill_s = 0.0;          // the rehabilitee stood still, in all
  double person_longest_standstill_s = 0.0;  // the longest spell of it
  // Her disc to walls and bodies she cannot step over (+inf when there are none), and the time it
  // overlapped one: a simulated walk that goes through a table (see the definitions above).
  double person_min_clearance_static_m = std::numeric_limits<double>::infinity();
  double person_inside_static_s = 0.0;
  std::vector<CriterionResult> criteria;   // filled by Evaluate
  bool passed = true;                      // all criteria hold (true with none)
  TimeSeries series;                       // not part of the JSON report

  // Team-wide aggregates (worst over robots).
  int RobotCausedCollisions() const;
  int PasserByContacts() const;
  double MinClearanceToPerson() const;
  double MinClearanceToPeople() const;  // person and passers-by
  double MinClearanceToObstacles() const;
  double WorstMeanFollowingError() const;
  // The robot with the largest mean following error (the first on ties), nullptr without robots.
  const RobotMetrics* WorstFollowingRobot() const;
  double MaxFollowingError() const;
  double WorstRipple() const;
  // Longest reaction (an event without a stop counts its time inside); 0 without events.
  double WorstProtectiveStopReaction() const;
  // The first failed criterion's name, empty if passed.
  std::string FirstFailure() const;
};

// Computes everything but the criteria. `static_scene` supplies the obstacles (only walls, tables
// and boxes are used, so a simulator may pass its live scene). Throws std::invalid_argument on an
// empty or inconsistent recording (sample sizes, non-increasing time, a mode value outside
// RobotMode).
RunMetrics ComputeMetrics(const Recording& recording, const world::Scene& static_scene,
                          const MetricsOptions& options = {});

// Fills metrics->criteria and metrics->passed.
void Evaluate(const PassCriteria& criteria, RunMetrics* metrics);

// Distance from a point to a polyline (one point: the distance to it). Exposed for tests.
double PointPolylineDistance(Vec2 point, const std::vector<Vec2>& polyline);

}  // namespace swarmcare::metrics
