// The simulator's ground-truth record, for metrics and reports: at a fixed rate, every robot's
// true pose and speed, the voltages it was driven with, its exact clearance and contacts (from
// world::Clearance), every team's person, every passer-by. libs/metrics had no recording type
// when this was written, so this plain struct is the record; WriteGroundTruthCsv writes it as
// robots.csv / people.csv (one row per body per frame; columns documented at the functions).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "swarmcare/msgs/messages.h"

namespace swarmcare::simulator {

struct RobotTruth {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;         // v, eq 3
  double turn_rate_radps = 0.0;   // φ̇, eq 3
  double right_voltage_v = 0.0;   // the voltages held over the interval that ended here
  double left_voltage_v = 0.0;
  // Signed distance from the body disc to the nearest other body of any kind (walls, tables,
  // people, robots), and to the nearest person or passer-by; negative = penetration.
  double clearance_m = 0.0;
  std::string closest_kind;       // world::BodyKindName of the nearest body ("" if none)
  double people_clearance_m = 0.0;
  bool collision = false;         // clearance_m < 0
  // Robot velocity component towards the nearest body's closest point (> 0: moving towards it),
  // so metrics can tell contacts the robot caused from a passer-by walking into a stopped robot.
  double approach_speed_mps = 0.0;
  // What the robot's node last reported in RobotStatus (lockstep: the newest with sim_tick <
  // this frame's tick, so the record does not depend on arrival order); status_known = false
  // before the first one.
  bool status_known = false;
  msgs::RobotMode mode = msgs::RobotMode::kStarting;
  msgs::RobotRole role = msgs::RobotRole::kUnassigned;
  msgs::StopReason stop_reason = msgs::StopReason::kNone;
  msgs::StopCause stop_cause = msgs::StopCause::kNone;  // what fired a Figure-6 stop
  bool operator==(const RobotTruth&) const = default;
};

struct PersonTruth {
  std::uint32_t team_id = 0;  // the team escorting this person; 0 for passers-by
  int passer_by_index = -1;   // index in SimulationSetup::passers_by; -1 for a team's person
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  bool operator==(const PersonTruth&) const = default;
};

struct GroundTruthFrame {
  std::uint64_t sim_tick = 0;  // lockstep tick (0: the initial state; real time: 100 Hz index)
  double time_s = 0.0;         // simulated time (lockstep) or steady-clock time since start
  std::vector<RobotTruth> robots;
  std::vector<PersonTruth> people;  // team persons first (in team order), then passers-by
  bool operator==(const GroundTruthFrame&) const = default;
};

struct GroundTruthRecord {
  double rate_hz = 100.0;
  std::vector<GroundTruthFrame> frames;
  bool operator==(const GroundTruthRecord&) const = default;
};

// Writes <dir>/robots.csv (sim_tick,time_s,team_id,robot_id,x_m,y_m,heading_rad,speed_mps,
// turn_rate_radps,right_voltage_v,left_voltage_v,clearance_m,closest_kind,people_clearance_m,
// collision,approach_speed_mps,status_known,mode,role,stop_reason,stop_cause; the last four as
// the msgs enums' numeric values) and <dir>/people.csv (sim_tick,time_s,team_id,passer_by_index,
// x_m,y_m,heading_rad,vx_mps,vy_mps), numbers with 17 significant digits (round-trip exact).
// Creates dir. Throws std::runtime_error when a file cannot be written.
void WriteGroundTruthCsv(const GroundTruthRecord& record, const std::filesystem::path& dir);

}  // namespace swarmcare::simulator
