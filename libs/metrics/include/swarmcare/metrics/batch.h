// Statistics over many runs of a scenario family (the batch runner of issue 6): collision-free
// rate, pass rate, percentiles of following error, clearance and ripple, and the worst seeds so a
// user can replay one. A pure function of its inputs: the same runs give the same summary.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "swarmcare/metrics/metrics.h"

namespace swarmcare::metrics {

// Linear-interpolation percentile (q in [0, 1]; Hyndman & Fan type 7, numpy's default).
// Throws std::invalid_argument on an empty list or q outside [0, 1].
double Percentile(std::vector<double> values, double q);

struct Distribution {
  double min = 0.0;
  double p05 = 0.0;
  double p50 = 0.0;
  double p95 = 0.0;
  double max = 0.0;
  double mean = 0.0;
};
// Throws std::invalid_argument on an empty list.
Distribution Distribute(const std::vector<double>& values);

struct WorstSeed {
  std::uint64_t seed = 0;
  std::string reason;  // e.g. "2 robot-caused collisions", "fails min_clearance_to_person_m"
  int robot_caused_collisions = 0;
  double min_clearance_to_people_m = 0.0;
};

// A standstill of the rehabilitee this long counts as her being boxed in (she walks on otherwise).
inline constexpr double kLongStandstillS = 10.0;

struct BatchSummary {
  int runs = 0;
  int collision_free_runs = 0;  // no robot-caused collision
  double collision_free_rate = 0.0;
  int passed_runs = 0;
  double pass_rate = 0.0;
  int runs_with_passer_by_contacts = 0;  // inattentive passers-by into stopped robots, apart
  Distribution worst_mean_following_error_m;  // per run: the worst robot's mean
  Distribution max_following_error_m;
  Distribution min_clearance_to_person_m;
  Distribution min_clearance_to_people_m;
  Distribution ripple_rms_m;
  Distribution person_longest_standstill_s;
  int runs_with_long_person_standstill = 0;  // a spell longer than kLongStandstillS
  // Runs in which her disc overlapped a wall or a body she cannot step over: the simulated walk
  // is at fault there, not the robots (RunMetrics::person_inside_static_s > 0).
  int runs_with_person_inside_static = 0;
  double worst_protective_stop_reaction_s = 0.0;
  // Per run, summed over its robots, the mean over the runs: time in Figure-6 stops by what fired
  // them (index: StopCause; RobotMetrics::time_stopped_by_cause_s).
  std::array<double, kStopCauseCount> mean_time_stopped_by_cause_s{};
  // Where the worst robot's mean following error accrued (RobotMetrics::following_error_by_mode_m
  // and following_error_stopped_by_cause_m of the robot with the largest mean error in each run),
  // the mean over the runs: the parts sum to worst_mean_following_error_m.mean.
  std::array<double, kRobotModeCount> worst_following_error_by_mode_m{};
  std::array<double, kStopCauseCount> worst_following_error_stopped_by_cause_m{};
  // Failed or collided runs first (most robot-caused collisions, then failures, then the
  // smallest clearance to people), ties by seed; at most `worst_count` entries.
  std::vector<WorstSeed> worst_seeds;
};

// seeds[i] is the seed of runs[i]. Throws std::invalid_argument if the sizes differ or are 0.
BatchSummary Summarize(std::span<const std::uint64_t> seeds, std::span<const RunMetrics> runs,
                       int worst_count = 5);

}  // namespace swarmcare::metrics
