// msgs <-> generated C structs, one pair of functions per topic type (see dds_conversions.h).
#include "dds_conversions.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace swarmcare::transport::dds {

// The C enumerators must keep the values of the msgs enums (both follow the IDL order).
static_assert(swarmcare_RFID_FIX_PERSON_TAG == static_cast<int>(msgs::RfidFixKind::kPersonTag));
static_assert(swarmcare_ROBOT_MODE_PROTECTIVE_STOP ==
              static_cast<int>(msgs::RobotMode::kProtectiveStop));
static_assert(swarmcare_ROBOT_MODE_AVOIDING == static_cast<int>(msgs::RobotMode::kAvoiding));
static_assert(swarmcare_ROBOT_HEALTH_FAULT == static_cast<int>(msgs::RobotHealth::kFault));
static_assert(swarmcare_STOP_REASON_OPERATOR == static_cast<int>(msgs::StopReason::kOperator));
static_assert(swarmcare_STOP_REASON_PERSON_TOO_CLOSE ==
              static_cast<int>(msgs::StopReason::kPersonTooClose));
static_assert(swarmcare_STOP_CAUSE_KINECT_SECTOR == static_cast<int>(msgs::StopCause::kKinectSector));
// The counts receivers check values against (the simulator's recorder) end with the IDL's enums.
static_assert(swarmcare_ROBOT_MODE_PROTECTIVE_STOP + 1 == msgs::kRobotModeCount);
static_assert(swarmcare_ROBOT_ROLE_FOLLOWER + 1 == msgs::kRobotRoleCount);
static_assert(swarmcare_STOP_REASON_ROLE_UNCONFIRMED + 1 == msgs::kStopReasonCount);
static_assert(swarmcare_STOP_CAUSE_KINECT_SECTOR + 1 == msgs::kStopCauseCount);
static_assert(swarmcare_STOP_CAUSE_REHABILITEE == static_cast<int>(msgs::StopCause::kRehabilitee));
static_assert(swarmcare_ROBOT_ROLE_FOLLOWER == static_cast<int>(msgs::RobotRole::kFollower));
static_assert(swarmcare_TEAM_STATUS_LOST == static_cast<int>(msgs::TeamStatus::kLost));
static_assert(swarmcare_SECTOR_OUTSIDE_FIELD_OF_VIEW ==
              static_cast<int>(msgs::SectorStatus::kOutsideFieldOfView));
static_assert(swarmcare_SECTOR_TOO_CLOSE == static_cast<int>(msgs::SectorStatus::kTooClose));

swarmcare_SectorStatus* WriteScratch::SectorStatuses(std::size_t count) {
  sector_statuses.resize(count);
  return sector_statuses.data();
}

namespace {

std::uint32_t SequenceLength(std::size_t size) {
  if (size > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("sequence longer than 2^32-1 elements");
  }
  return static_cast<std::uint32_t>(size);
}

// Points a C sequence at `count` elements owned elsewhere (never freed by Cyclone).
template <class Seq, class V>
void Borrow(Seq& seq, const V* data, std::size_t count) {
  seq._maximum = SequenceLength(count);
  seq._length = seq._maximum;
  seq._buffer = const_cast<V*>(data);
  seq._release = false;
}

template <class Seq, class V>
void CopySequence(const Seq& seq, std::vector<V>& out) {
  if (seq._length == 0 || seq._buffer == nullptr) {
    out.clear();
    return;
  }
  out.assign(seq._buffer, seq._buffer + seq._length);
}

template <class E, class CE>
E FromCEnum(CE value) {
  return static_cast<E>(static_cast<std::uint32_t>(value));
}

template <class CE, class E>
CE ToCEnum(E value) {
  return static_cast<CE>(static_cast<std::uint32_t>(value));
}

}  // namespace

// ---- PersonPose ----

void ToDds(const msgs::PersonPose& in, swarmcare_PersonPose& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.x_m = in.x_m;
  out.y_m = in.y_m;
  out.heading_rad = in.heading_rad;
  out.vx_mps = in.vx_mps;
  out.vy_mps = in.vy_mps;
  std::copy(in.covariance.begin(), in.covariance.end(), out.covariance);
}

void FromDds(const swarmcare_PersonPose& in, msgs::PersonPose& out) {
  out.team_id = in.team_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.x_m = in.x_m;
  out.y_m = in.y_m;
  out.heading_rad = in.heading_rad;
  out.vx_mps = in.vx_mps;
  out.vy_mps = in.vy_mps;
  std::copy(std::begin(in.covariance), std::end(in.covariance), out.covariance.begin());
}

// ---- RobotPose ----

void ToDds(const msgs::RobotPose& in, swarmcare_RobotPose& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.x_m = in.x_m;
  out.y_m = in.y_m;
  out.heading_rad = in.heading_rad;
  out.linear_speed_mps = in.linear_speed_mps;
  out.angular_speed_radps = in.angular_speed_radps;
  std::copy(in.covariance.begin(), in.covariance.end(), out.covariance);
  out.passage_width_m = in.passage_width_m;
}

void FromDds(const swarmcare_RobotPose& in, msgs::RobotPose& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.x_m = in.x_m;
  out.y_m = in.y_m;
  out.heading_rad = in.heading_rad;
  out.linear_speed_mps = in.linear_speed_mps;
  out.angular_speed_radps = in.angular_speed_radps;
  std::copy(std::begin(in.covariance), std::end(in.covariance), out.covariance.begin());
  out.passage_width_m = in.passage_width_m;
}

// ---- RfidFix ----

void ToDds(const msgs::RfidFix& in, swarmcare_RfidFix& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.kind = ToCEnum<swarmcare_RfidFixKind>(in.kind);
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.x_m = in.x_m;
  out.y_m = in.y_m;
  out.std_dev_m = in.std_dev_m;
  out.valid = in.valid;
}

void FromDds(const swarmcare_RfidFix& in, msgs::RfidFix& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.kind = FromCEnum<msgs::RfidFixKind>(in.kind);
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.x_m = in.x_m;
  out.y_m = in.y_m;
  out.std_dev_m = in.std_dev_m;
  out.valid = in.valid;
}

// ---- WheelEncoders ----

void ToDds(const msgs::WheelEncoders& in, swarmcare_WheelEncoders& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.left_wheel_angle_rad = in.left_wheel_angle_rad;
  out.right_wheel_angle_rad = in.right_wheel_angle_rad;
  out.left_wheel_speed_radps = in.left_wheel_speed_radps;
  out.right_wheel_speed_radps = in.right_wheel_speed_radps;
}

void FromDds(const swarmcare_WheelEncoders& in, msgs::WheelEncoders& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.left_wheel_angle_rad = in.left_wheel_angle_rad;
  out.right_wheel_angle_rad = in.right_wheel_angle_rad;
  out.left_wheel_speed_radps = in.left_wheel_speed_radps;
  out.right_wheel_speed_radps = in.right_wheel_speed_radps;
}

// ---- WheelCommand ----

void ToDds(const msgs::WheelCommand& in, swarmcare_WheelCommand& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.left_voltage_v = in.left_voltage_v;
  out.right_voltage_v = in.right_voltage_v;
  out.braking = in.braking;
}

void FromDds(const swarmcare_WheelCommand& in, msgs::WheelCommand& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.left_voltage_v = in.left_voltage_v;
  out.right_voltage_v = in.right_voltage_v;
  out.braking = in.braking;
}

// ---- ProximityRanges ----

void ToDds(const msgs::ProximityRanges& in, swarmcare_ProximityRanges& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  std::copy(in.range_m.begin(), in.range_m.end(), out.range_m);
  std::copy(in.valid.begin(), in.valid.end(), out.valid);
  out.max_range_m = in.max_range_m;
}

void FromDds(const swarmcare_ProximityRanges& in, msgs::ProximityRanges& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  std::copy(std::begin(in.range_m), std::end(in.range_m), out.range_m.begin());
  std::copy(std::begin(in.valid), std::end(in.valid), out.valid.begin());
  out.max_range_m = in.max_range_m;
}

// ---- DepthFrame ----

void ToDds(const msgs::DepthFrame& in, swarmcare_DepthFrame& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.width = in.width;
  out.height = in.height;
  out.fx_px = in.fx_px;
  out.fy_px = in.fy_px;
  out.cx_px = in.cx_px;
  out.cy_px = in.cy_px;
  out.metres_per_unit = in.metres_per_unit;
  Borrow(out.data, in.data.data(), in.data.size());
}

void FromDds(const swarmcare_DepthFrame& in, msgs::DepthFrame& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.width = in.width;
  out.height = in.height;
  out.fx_px = in.fx_px;
  out.fy_px = in.fy_px;
  out.cx_px = in.cx_px;
  out.cy_px = in.cy_px;
  out.metres_per_unit = in.metres_per_unit;
  CopySequence(in.data, out.data);
}

// ---- ObstacleScan ----

void ToDds(const msgs::ObstacleScan& in, swarmcare_ObstacleScan& out, WriteScratch& scratch) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  for (int i = 0; i < 4; ++i) {
    out.eq8_status[i] = ToCEnum<swarmcare_SectorStatus>(in.eq8_status[static_cast<std::size_t>(i)]);
    out.eq8_range_m[i] = in.eq8_range_m[static_cast<std::size_t>(i)];
    out.eq8_approach_rate_raw_mps[i] = in.eq8_approach_rate_raw_mps[static_cast<std::size_t>(i)];
    out.eq8_approach_rate_compensated_mps[i] =
        in.eq8_approach_rate_compensated_mps[static_cast<std::size_t>(i)];
  }
  out.first_sector_start_rad = in.first_sector_start_rad;
  out.sector_width_rad = in.sector_width_rad;
  out.max_range_m = in.max_range_m;
  Borrow(out.range_m, in.range_m.data(), in.range_m.size());
  Borrow(out.approach_rate_raw_mps, in.approach_rate_raw_mps.data(),
         in.approach_rate_raw_mps.size());
  Borrow(out.approach_rate_compensated_mps, in.approach_rate_compensated_mps.data(),
         in.approach_rate_compensated_mps.size());
  // msgs::SectorStatus has the IDL enumerators' values (static_assert above); idlc's C enum is
  // int-sized, so the statuses are converted into scratch space rather than borrowed.
  swarmcare_SectorStatus* status = scratch.SectorStatuses(in.status.size());
  for (std::size_t i = 0; i < in.status.size(); ++i)
    status[i] = ToCEnum<swarmcare_SectorStatus>(in.status[i]);
  Borrow(out.status, status, in.status.size());
}

void FromDds(const swarmcare_ObstacleScan& in, msgs::ObstacleScan& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  for (std::size_t i = 0; i < 4; ++i) {
    out.eq8_status[i] = FromCEnum<msgs::SectorStatus>(in.eq8_status[i]);
    out.eq8_range_m[i] = in.eq8_range_m[i];
    out.eq8_approach_rate_raw_mps[i] = in.eq8_approach_rate_raw_mps[i];
    out.eq8_approach_rate_compensated_mps[i] = in.eq8_approach_rate_compensated_mps[i];
  }
  out.first_sector_start_rad = in.first_sector_start_rad;
  out.sector_width_rad = in.sector_width_rad;
  out.max_range_m = in.max_range_m;
  CopySequence(in.range_m, out.range_m);
  CopySequence(in.approach_rate_raw_mps, out.approach_rate_raw_mps);
  CopySequence(in.approach_rate_compensated_mps, out.approach_rate_compensated_mps);
  out.status.resize(in.status._length);
  for (std::uint32_t i = 0; i < in.status._length; ++i)
    out.status[i] = FromCEnum<msgs::SectorStatus>(in.status._buffer[i]);
}

// ---- RobotStatus ----

void ToDds(const msgs::RobotStatus& in, swarmcare_RobotStatus& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.mode = ToCEnum<swarmcare_RobotMode>(in.mode);
  out.health = ToCEnum<swarmcare_RobotHealth>(in.health);
  out.role = ToCEnum<swarmcare_RobotRole>(in.role);
  out.role_epoch = in.role_epoch;
  out.stop_reason = ToCEnum<swarmcare_StopReason>(in.stop_reason);
  out.stop_cause = ToCEnum<swarmcare_StopCause>(in.stop_cause);
  out.dropped.non_finite = in.dropped.non_finite;
  out.dropped.out_of_range = in.dropped.out_of_range;
  out.dropped.wrong_size = in.dropped.wrong_size;
  out.dropped.stale = in.dropped.stale;
  out.dropped.out_of_order = in.dropped.out_of_order;
  out.control_cycles = in.control_cycles;
  out.missed_control_deadlines = in.missed_control_deadlines;
  out.make_room_manoeuvres = in.make_room_manoeuvres;
  out.role_supervisor_id = in.role_supervisor_id;
  out.leader_robot_id = in.leader_robot_id;
  out.slot_offset_x_m = in.slot_offset_x_m;
  out.slot_offset_y_m = in.slot_offset_y_m;
  out.clearance_m = in.clearance_m;
  out.encoder_age_s = in.encoder_age_s;
  out.obstacle_age_s = in.obstacle_age_s;
  out.target_age_s = in.target_age_s;
}

void FromDds(const swarmcare_RobotStatus& in, msgs::RobotStatus& out) {
  out.team_id = in.team_id;
  out.robot_id = in.robot_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.mode = FromCEnum<msgs::RobotMode>(in.mode);
  out.health = FromCEnum<msgs::RobotHealth>(in.health);
  out.role = FromCEnum<msgs::RobotRole>(in.role);
  out.role_epoch = in.role_epoch;
  out.stop_reason = FromCEnum<msgs::StopReason>(in.stop_reason);
  out.stop_cause = FromCEnum<msgs::StopCause>(in.stop_cause);
  out.dropped.non_finite = in.dropped.non_finite;
  out.dropped.out_of_range = in.dropped.out_of_range;
  out.dropped.wrong_size = in.dropped.wrong_size;
  out.dropped.stale = in.dropped.stale;
  out.dropped.out_of_order = in.dropped.out_of_order;
  out.control_cycles = in.control_cycles;
  out.missed_control_deadlines = in.missed_control_deadlines;
  out.make_room_manoeuvres = in.make_room_manoeuvres;
  out.role_supervisor_id = in.role_supervisor_id;
  out.leader_robot_id = in.leader_robot_id;
  out.slot_offset_x_m = in.slot_offset_x_m;
  out.slot_offset_y_m = in.slot_offset_y_m;
  out.clearance_m = in.clearance_m;
  out.encoder_age_s = in.encoder_age_s;
  out.obstacle_age_s = in.obstacle_age_s;
  out.target_age_s = in.target_age_s;
}

// ---- RoleAssignment ----

void ToDds(const msgs::RoleAssignment& in, swarmcare_RoleAssignment& out, WriteScratch& scratch) {
  out.team_id = in.team_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.epoch = in.epoch;
  out.leader_robot_id = in.leader_robot_id;
  out.supervisor_id = in.supervisor_id;
  scratch.slots.resize(in.slots.size());
  for (std::size_t i = 0; i < in.slots.size(); ++i) {
    scratch.slots[i].robot_id = in.slots[i].robot_id;
    scratch.slots[i].role = ToCEnum<swarmcare_RobotRole>(in.slots[i].role);
    scratch.slots[i].slot_offset_x_m = in.slots[i].slot_offset_x_m;
    scratch.slots[i].slot_offset_y_m = in.slots[i].slot_offset_y_m;
  }
  Borrow(out.slots, scratch.slots.data(), scratch.slots.size());
}

void FromDds(const swarmcare_RoleAssignment& in, msgs::RoleAssignment& out) {
  out.team_id = in.team_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.epoch = in.epoch;
  out.leader_robot_id = in.leader_robot_id;
  out.supervisor_id = in.supervisor_id;
  out.slots.resize(in.slots._length);
  for (std::uint32_t i = 0; i < in.slots._length; ++i) {
    const swarmcare_SlotAssignment& slot = in.slots._buffer[i];
    out.slots[i] = {slot.robot_id, FromCEnum<msgs::RobotRole>(slot.role), slot.slot_offset_x_m,
                    slot.slot_offset_y_m};
  }
}

// ---- FormationHealth ----

namespace {
template <class From, class To>
void CopyDropped(const From& in, To& out) {
  out.non_finite = in.non_finite;
  out.out_of_range = in.out_of_range;
  out.wrong_size = in.wrong_size;
  out.stale = in.stale;
  out.out_of_order = in.out_of_order;
}
}  // namespace

void ToDds(const msgs::FormationHealth& in, swarmcare_FormationHealth& out,
           WriteScratch& scratch) {
  out.team_id = in.team_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.team_status = ToCEnum<swarmcare_TeamStatus>(in.team_status);
  out.reason = const_cast<char*>(in.reason.c_str());  // read-only use by the serializer
  out.epoch = in.epoch;
  out.leader_robot_id = in.leader_robot_id;
  out.supervisor_id = in.supervisor_id;
  out.leader_to_person_m = in.leader_to_person_m;
  scratch.robots.resize(in.robots.size());
  for (std::size_t i = 0; i < in.robots.size(); ++i) {
    const msgs::RobotHealthEntry& r = in.robots[i];
    swarmcare_RobotHealthEntry& c = scratch.robots[i];
    c.robot_id = r.robot_id;
    c.role = ToCEnum<swarmcare_RobotRole>(r.role);
    c.mode = ToCEnum<swarmcare_RobotMode>(r.mode);
    c.health = ToCEnum<swarmcare_RobotHealth>(r.health);
    c.stop_reason = ToCEnum<swarmcare_StopReason>(r.stop_reason);
    c.stop_cause = ToCEnum<swarmcare_StopCause>(r.stop_cause);
    c.alive = r.alive;
    c.role_epoch = r.role_epoch;
    c.slot_error_m = r.slot_error_m;
    c.clearance_m = r.clearance_m;
    c.pose_age_s = r.pose_age_s;
    c.status_age_s = r.status_age_s;
    c.input_age_s = r.input_age_s;
    CopyDropped(r.dropped, c.dropped);
  }
  Borrow(out.robots, scratch.robots.data(), scratch.robots.size());
}

void FromDds(const swarmcare_FormationHealth& in, msgs::FormationHealth& out) {
  out.team_id = in.team_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.team_status = FromCEnum<msgs::TeamStatus>(in.team_status);
  out.reason = in.reason != nullptr ? std::string(in.reason) : std::string();
  out.epoch = in.epoch;
  out.leader_robot_id = in.leader_robot_id;
  out.supervisor_id = in.supervisor_id;
  out.leader_to_person_m = in.leader_to_person_m;
  out.robots.resize(in.robots._length);
  for (std::uint32_t i = 0; i < in.robots._length; ++i) {
    const swarmcare_RobotHealthEntry& c = in.robots._buffer[i];
    msgs::RobotHealthEntry& r = out.robots[i];
    r.robot_id = c.robot_id;
    r.role = FromCEnum<msgs::RobotRole>(c.role);
    r.mode = FromCEnum<msgs::RobotMode>(c.mode);
    r.health = FromCEnum<msgs::RobotHealth>(c.health);
    r.stop_reason = FromCEnum<msgs::StopReason>(c.stop_reason);
    r.stop_cause = FromCEnum<msgs::StopCause>(c.stop_cause);
    r.alive = c.alive;
    r.role_epoch = c.role_epoch;
    r.slot_error_m = c.slot_error_m;
    r.clearance_m = c.clearance_m;
    r.pose_age_s = c.pose_age_s;
    r.status_age_s = c.status_age_s;
    r.input_age_s = c.input_age_s;
    CopyDropped(c.dropped, r.dropped);
  }
}

// ---- SimTick ----

void ToDds(const msgs::SimTick& in, swarmcare_SimTick& out, WriteScratch&) {
  out.simulation_id = in.simulation_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.sim_time_ns = in.sim_time_ns;
  out.tick_period_ns = in.tick_period_ns;
}

void FromDds(const swarmcare_SimTick& in, msgs::SimTick& out) {
  out.simulation_id = in.simulation_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.sim_time_ns = in.sim_time_ns;
  out.tick_period_ns = in.tick_period_ns;
}

// ---- SupervisorHeartbeat ----

void ToDds(const msgs::SupervisorHeartbeat& in, swarmcare_SupervisorHeartbeat& out, WriteScratch&) {
  out.team_id = in.team_id;
  out.supervisor_id = in.supervisor_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.ownership_strength = in.ownership_strength;
  out.active = in.active;
  out.epoch = in.epoch;
}

void FromDds(const swarmcare_SupervisorHeartbeat& in, msgs::SupervisorHeartbeat& out) {
  out.team_id = in.team_id;
  out.supervisor_id = in.supervisor_id;
  out.stamp_ns = in.stamp_ns;
  out.sim_tick = in.sim_tick;
  out.ownership_strength = in.ownership_strength;
  out.active = in.active;
  out.epoch = in.epoch;
}

}  // namespace swarmcare::transport::dds
