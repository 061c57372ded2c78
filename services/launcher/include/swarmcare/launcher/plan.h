// What runs for a simulation setup: per robot a robot node and (with a Kinect) a perception
// service, with the configuration each gets. One plan serves both ways of running a scenario —
// as separate processes (the plan's configurations are written as .pbtxt files and passed to the
// executables) and in one process over the in-process bus — so both runs configure every node
// identically and give the same trajectories.
//
// Roles until the supervisor assigns them: the first robot of a team leads (follows the person);
// each further robot follows the robot before it, one following distance behind (a column).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarmcare/config/perception_service.pb.h"
#include "swarmcare/config/robot_node.pb.h"
#include "swarmcare/simulator/setup.h"

namespace swarmcare::launcher {

struct RobotPlan {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  config::RobotNodeConfig node;              // robot_config: absolute path
  config::PerceptionServiceConfig perception;
  bool with_perception = true;
};

std::vector<RobotPlan> PlanNodes(const simulator::SimulationSetup& setup);

}  // namespace swarmcare::launcher
