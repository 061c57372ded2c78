// Ground truth of one run, sampled at a fixed rate by the simulator (or the batch runner): the
// plain input of the metrics and of the plots. No transport types: the enums mirror msgs::RobotMode
// msgs::RobotRole and msgs::StopCause value for value, so a recorder converts with a static_cast.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::metrics {

// Same numbering as msgs::RobotMode.
enum class RobotMode : std::uint8_t {
  kStarting = 0,
  kFollowing = 1,
  kAvoiding = 2,
  kStopped = 3,         // on purpose (a person inside the allowed distance, Figure 6)
  kProtectiveStop = 4,  // inputs stale or invalid
};
inline constexpr int kRobotModeCount = 5;
const char* RobotModeName(RobotMode mode);

// Same numbering as msgs::StopCause: what fired the latest Figure-6 stop (mode kStopped).
enum class StopCause : std::uint8_t {
  kNone = 0,
  kRehabilitee = 1,
  kSideBeam = 2,
  kFrontSector = 3,
  kKinectSector = 4,
};
inline constexpr int kStopCauseCount = 5;
const char* StopCauseName(StopCause cause);

// Same numbering as msgs::RobotRole.
enum class RobotRole : std::uint8_t { kUnassigned = 0, kLeader = 1, kFollower = 2 };
const char* RobotRoleName(RobotRole role);

// Whom a robot follows: the rehabilitee, another robot (its index ≥ 0), or nobody.
inline constexpr int kTargetPerson = -1;
inline constexpr int kNoTarget = -2;

struct RobotSample {
  Pose2D pose;                 // ground truth
  double speed_mps = 0.0;      // ground-truth forward speed (signed)
  RobotMode mode = RobotMode::kStarting;
  RobotRole role = RobotRole::kUnassigned;
  StopCause stop_cause = StopCause::kNone;  // what the node reported for a stop (mode kStopped)
  int target = kNoTarget;      // kTargetPerson, a robot index, or kNoTarget
  bool has_slot = false;       // false: no slot assigned (no following error this sample)
  Vec2 slot_m;                 // the slot the robot is steering to, world frame
  bool target_lost = false;    // the robot had no valid target data (its own view)
};

struct PasserBySample {
  Vec2 position_m;
  Vec2 velocity_mps;
};

struct Sample {
  double time_s = 0.0;
  Pose2D person;                   // the rehabilitee, ground truth
  Vec2 person_velocity_mps;
  std::vector<PasserBySample> passers_by;  // one per passer-by, in scenario order
  std::vector<RobotSample> robots;         // one per robot, in team order
};

// Body sizes the metrics need (robots share one configuration).
struct RecordingInfo {
  std::string name;  // scenario name (and seed), for reports
  double robot_radius_m = 0.2;
  double robot_height_m = 0.45;
  double person_radius_m = 0.25;
  std::vector<double> passer_by_radius_m;  // one per passer-by
  std::vector<bool> passer_by_inattentive;
  int robot_count = 0;
  int passer_by_count = 0;
};

// Samples in increasing time order; every sample has robot_count robots and passer_by_count
// passers-by (ComputeMetrics throws std::invalid_argument otherwise).
struct Recording {
  RecordingInfo info;
  std::vector<Sample> samples;
};

}  // namespace swarmcare::metrics
