// Plain C++ mirrors of the topic types of idl/swarmcare.idl: one struct per IDL type, the same
// field names and order, std::vector for sequences, std::string for strings, enum classes with
// the IDL enumerators' order (the conversion in libs/transport checks each value).
//
// The conventions of the IDL file hold here too (read its header comment):
// - team_id / robot_id (and RfidFix::kind) are the DDS @key fields: one instance per key value;
//   KeyOf() below returns them for the in-process bus.
// - stamp_ns is the time the data refers to, in nanoseconds of the data clock (lockstep: simulated
//   time since the start of the run; real time: CLOCK_REALTIME of the publisher).
// - sim_tick is the lockstep tick the sample belongs to, 0 outside lockstep (ticks start at 1).
// - SI units, in the field names; frames as in swarmcare/common/types.h.
// Plain aggregates with value semantics and defaulted ==, so tests compare them field by field.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swarmcare::msgs {

// ---- poses and positions --------------------------------------------------------------------

// Row-major 3x3 covariance of (x_m, y_m, heading_rad).
using PoseCovariance = std::array<double, 9>;

// The escorted person's pose (from the person's RFID tag, or the simulator). One per team.
struct PersonPose {
  std::uint32_t team_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  PoseCovariance covariance{};
  bool operator==(const PersonPose&) const = default;
};

// A robot's own pose estimate (RFID fixes fused with odometry), from its robot node.
// RobotPose.passage_width_m when nothing narrows the robot's path.
inline constexpr double kOpenPassageWidthM = 10.0;

struct RobotPose {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double linear_speed_mps = 0.0;
  double angular_speed_radps = 0.0;
  PoseCovariance covariance{};
  double passage_width_m = kOpenPassageWidthM;  // what its Kinect sees ahead (idl)
  bool operator==(const RobotPose&) const = default;
};

enum class RfidFixKind : std::uint32_t {
  kRobotSelf = 0,  // the reading robot's own antenna position
  kPersonTag = 1,  // the person's tag as located by the reading robot
};

// One RFID position fix. Key: (team_id, robot_id, kind).
struct RfidFix {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  RfidFixKind kind = RfidFixKind::kRobotSelf;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double std_dev_m = 0.0;  // 1-sigma isotropic position uncertainty
  bool valid = false;      // false: a due reading without a fix (miss, dropout); x, y unused
  bool operator==(const RfidFix&) const = default;
};

// ---- wheels ---------------------------------------------------------------------------------

// Cumulative (wrap-free) wheel angles and wheel angular speeds.
struct WheelEncoders {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  double left_wheel_angle_rad = 0.0;
  double right_wheel_angle_rad = 0.0;
  double left_wheel_speed_radps = 0.0;
  double right_wheel_speed_radps = 0.0;
  bool operator==(const WheelEncoders&) const = default;
};

// Motor voltages from a robot node's PI loop (eq 11-12); in lockstep the reply for sim_tick.
struct WheelCommand {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  double left_voltage_v = 0.0;
  double right_voltage_v = 0.0;
  bool braking = false;  // true while the node commands a (protective) stop
  bool operator==(const WheelCommand&) const = default;
};

// ---- obstacle sensing -----------------------------------------------------------------------

inline constexpr int kProximityRangeCount = 4;  // eq 8: 0 right, 1 front-right, 2 front-left, 3 left

struct ProximityRanges {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  std::array<double, kProximityRangeCount> range_m{};
  std::array<bool, kProximityRangeCount> valid{};  // false: no echo within max_range_m
  double max_range_m = 0.0;
  bool operator==(const ProximityRanges&) const = default;
};

// One depth image, row-major, width*height values, metres = value * metres_per_unit, 0 = none.
struct DepthFrame {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  double metres_per_unit = 0.001;
  std::vector<std::uint16_t> data;
  bool operator==(const DepthFrame&) const = default;
};

enum class SectorStatus : std::uint32_t {
  kObstacle = 0,            // range holds the nearest obstacle
  kClear = 1,               // enough valid pixels, nothing within max_range_m
  kNoData = 2,              // too few valid pixels, or the frame was rejected
  kOutsideFieldOfView = 3,  // the camera cannot see this sector
  kTooClose = 4,            // fine sectors: something nearer than the camera ranges fills it (no range)
};

// Obstacle distances from a perception service (robot frame); see the IDL comment.
// eq8_*: the sectors of the four proximity sensors of eq 8, ranges from each sensor's mount.
// Fine sectors: sector i spans [first_sector_start_rad + i*sector_width_rad, +sector_width_rad);
// all four sequences have one entry per sector. Ranges and rates mean something only where the
// status is kObstacle. Approach rate = d(distance)/dt, negative when closing.
struct ObstacleScan {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  std::array<SectorStatus, 4> eq8_status{SectorStatus::kNoData, SectorStatus::kNoData,
                                         SectorStatus::kNoData, SectorStatus::kNoData};
  std::array<double, 4> eq8_range_m{};
  std::array<double, 4> eq8_approach_rate_raw_mps{};
  std::array<double, 4> eq8_approach_rate_compensated_mps{};
  double first_sector_start_rad = 0.0;
  double sector_width_rad = 0.0;
  double max_range_m = 0.0;
  std::vector<double> range_m;
  std::vector<double> approach_rate_raw_mps;
  std::vector<double> approach_rate_compensated_mps;
  std::vector<SectorStatus> status;
  bool operator==(const ObstacleScan&) const = default;
};

// ---- robot and team state -------------------------------------------------------------------

enum class RobotMode : std::uint32_t {
  kStarting = 0,
  kFollowing = 1,
  kAvoiding = 2,
  kStopped = 3,         // on purpose (person inside the allowed distance, Figure 6)
  kProtectiveStop = 4,  // inputs went stale or invalid
};
inline constexpr std::uint32_t kRobotModeCount = 5;  // (a received value at or past it is unknown)

enum class RobotHealth : std::uint32_t { kOk = 0, kDegraded = 1, kFault = 2 };

enum class StopReason : std::uint32_t {
  kNone = 0,
  kObstacleDataStale = 1,
  kTargetStale = 2,
  kPoseStale = 3,
  kPersonTooClose = 4,
  kNoRole = 5,
  kOperator = 6,
  kAssignmentExpired = 7,
  kRoleUnconfirmed = 8,
};
inline constexpr std::uint32_t kStopReasonCount = 9;

// What fired the latest Figure-6 stop (StopReason::kPersonTooClose), as in the IDL: the first
// rule that fires in the node's order (her gap, side beams, front eq-8 sectors, fine sectors).
enum class StopCause : std::uint32_t {
  kNone = 0,
  kRehabilitee = 1,   // her gap, tracked or predicted, inside her allowed distance
  kSideBeam = 2,      // a side proximity beam (outside the camera's view) closing in
  kFrontSector = 3,   // a front eq-8 sector (the Kinect, or its beam when too near) closing in
  kKinectSector = 4,  // a fine Kinect sector closing in
};
inline constexpr std::uint32_t kStopCauseCount = 5;

enum class RobotRole : std::uint32_t { kUnassigned = 0, kLeader = 1, kFollower = 2 };
inline constexpr std::uint32_t kRobotRoleCount = 3;

// Inputs dropped since start, per reason.
struct DroppedInputCounters {
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t wrong_size = 0;
  std::uint64_t stale = 0;
  std::uint64_t out_of_order = 0;
  bool operator==(const DroppedInputCounters&) const = default;
};

struct RobotStatus {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  RobotMode mode = RobotMode::kStarting;
  RobotHealth health = RobotHealth::kOk;
  RobotRole role = RobotRole::kUnassigned;
  std::uint64_t role_epoch = 0;  // epoch of the RoleAssignment acted on (0: from configuration)
  StopReason stop_reason = StopReason::kNone;
  StopCause stop_cause = StopCause::kNone;  // kNone unless stop_reason is kPersonTooClose
  DroppedInputCounters dropped;
  std::uint64_t control_cycles = 0;
  std::uint64_t missed_control_deadlines = 0;
  std::uint64_t make_room_manoeuvres = 0;  // drove aside for the rehabilitee in its way
  std::uint32_t role_supervisor_id = 0;  // 0: role from configuration
  std::uint32_t leader_robot_id = 0;     // followers
  double slot_offset_x_m = 0.0;          // followers, leader's frame
  double slot_offset_y_m = 0.0;
  double clearance_m = 0.0;              // min fused obstacle distance (eq 8 sectors)
  double encoder_age_s = -1.0;           // -1: no sample yet
  double obstacle_age_s = -1.0;
  double target_age_s = -1.0;
  bool operator==(const RobotStatus&) const = default;
};

// A robot's slot: offset in the leader's frame (x ahead, y left).
struct SlotAssignment {
  std::uint32_t robot_id = 0;
  RobotRole role = RobotRole::kUnassigned;
  double slot_offset_x_m = 0.0;
  double slot_offset_y_m = 0.0;
  bool operator==(const SlotAssignment&) const = default;
};

// The team's roles from the swarm supervisor (exclusive ownership); epoch grows with each change.
struct RoleAssignment {
  std::uint32_t team_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  std::uint64_t epoch = 0;
  std::uint32_t leader_robot_id = 0;
  std::uint32_t supervisor_id = 0;
  std::vector<SlotAssignment> slots;
  bool operator==(const RoleAssignment&) const = default;
};

enum class TeamStatus : std::uint32_t { kOk = 0, kDegraded = 1, kLost = 2, kStopped = 3 };

struct RobotHealthEntry {
  std::uint32_t robot_id = 0;
  RobotRole role = RobotRole::kUnassigned;
  RobotMode mode = RobotMode::kStarting;
  RobotHealth health = RobotHealth::kOk;
  StopReason stop_reason = StopReason::kNone;
  StopCause stop_cause = StopCause::kNone;
  bool alive = false;
  std::uint64_t role_epoch = 0;
  double slot_error_m = -1.0;  // -1: unknown
  double clearance_m = 0.0;
  double pose_age_s = -1.0;    // -1: never
  double status_age_s = -1.0;
  double input_age_s = -1.0;
  DroppedInputCounters dropped;
  bool operator==(const RobotHealthEntry&) const = default;
};

struct FormationHealth {
  std::uint32_t team_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  TeamStatus team_status = TeamStatus::kOk;
  std::string reason;  // empty when kOk
  std::uint64_t epoch = 0;
  std::uint32_t leader_robot_id = 0;
  std::uint32_t supervisor_id = 0;
  double leader_to_person_m = -1.0;
  std::vector<RobotHealthEntry> robots;
  bool operator==(const FormationHealth&) const = default;
};

// A supervisor's announcement (10 Hz): active or standby, and the highest epoch it knows.
struct SupervisorHeartbeat {
  std::uint32_t team_id = 0;
  std::uint32_t supervisor_id = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t sim_tick = 0;
  std::int32_t ownership_strength = 0;
  bool active = false;
  std::uint64_t epoch = 0;
  bool operator==(const SupervisorHeartbeat&) const = default;
};

// ---- simulation -----------------------------------------------------------------------------

// The lockstep clock: nodes compute tick-k outputs from inputs stamped <= k and reply.
struct SimTick {
  std::uint32_t simulation_id = 0;
  std::int64_t stamp_ns = 0;  // = sim_time_ns
  std::uint64_t sim_tick = 0;
  std::int64_t sim_time_ns = 0;
  std::int64_t tick_period_ns = 0;
  bool operator==(const SimTick&) const = default;
};

// ---- instance keys --------------------------------------------------------------------------

// The @key fields of a sample, widened to one comparable value (unused parts stay 0).
struct InstanceKey {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::uint32_t discriminator = 0;  // RfidFix::kind; SimTick::simulation_id
  auto operator<=>(const InstanceKey&) const = default;
};

inline InstanceKey KeyOf(const PersonPose& m) { return {m.team_id, 0, 0}; }
inline InstanceKey KeyOf(const RobotPose& m) { return {m.team_id, m.robot_id, 0}; }
inline InstanceKey KeyOf(const RfidFix& m) {
  return {m.team_id, m.robot_id, static_cast<std::uint32_t>(m.kind)};
}
inline InstanceKey KeyOf(const WheelEncoders& m) { return {m.team_id, m.robot_id, 0}; }
inline InstanceKey KeyOf(const WheelCommand& m) { return {m.team_id, m.robot_id, 0}; }
inline InstanceKey KeyOf(const ProximityRanges& m) { return {m.team_id, m.robot_id, 0}; }
inline InstanceKey KeyOf(const DepthFrame& m) { return {m.team_id, m.robot_id, 0}; }
inline InstanceKey KeyOf(const ObstacleScan& m) { return {m.team_id, m.robot_id, 0}; }
inline InstanceKey KeyOf(const RobotStatus& m) { return {m.team_id, m.robot_id, 0}; }
inline InstanceKey KeyOf(const RoleAssignment& m) { return {m.team_id, 0, 0}; }
inline InstanceKey KeyOf(const FormationHealth& m) { return {m.team_id, 0, 0}; }
inline InstanceKey KeyOf(const SimTick& m) { return {0, 0, m.simulation_id}; }
inline InstanceKey KeyOf(const SupervisorHeartbeat& m) { return {m.team_id, m.supervisor_id, 0}; }

}  // namespace swarmcare::msgs
