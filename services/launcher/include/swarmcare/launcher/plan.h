// What runs for a simulation setup: per robot a robot node and (with a Kinect) a perception
// service, with the configuration each gets. One plan serves both ways of running a scenario —
// as separate processes (the plan's configurations are written as .pbtxt files and passed to the
// executables) and in one process over the in-process bus — so both runs configure every node
// identically and give the same trajectories.
//
// Roles: every node is supervised (role_source SUPERVISOR): its team's supervisor assigns the
// leader and the slots, which in simulation are always the initial ones (lockstep: fixed before
// tick 1; real time: the first robot is the closest to the person). The node configurations
// still carry the same roles (first robot leads, followers in the team's formation around it,
// libs/formation), so a node started without a supervisor (role_source CONFIGURATION) drives the
// same slots.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarmcare/config/perception_service.pb.h"
#include "swarmcare/config/robot_node.pb.h"
#include "swarmcare/config/supervisor.pb.h"
#include "swarmcare/simulator/setup.h"

namespace swarmcare::launcher {

struct RobotPlan {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  config::RobotNodeConfig node;              // robot_config: absolute path
  config::PerceptionServiceConfig perception;
  bool with_perception = true;
};

// `supervised`: the nodes take their roles from the supervisor (the launcher's runs), else from
// their configuration.
std::vector<RobotPlan> PlanNodes(const simulator::SimulationSetup& setup, bool supervised = true);

struct SupervisorPlan {
  std::uint32_t team_id = 0;
  std::string name;                 // child name, e.g. "supervisor-1" or "supervisor-1-standby"
  config::SupervisorConfig config;
};

// One supervisor per team (id 1, strength 100); with `standby` also a hot standby per team
// (id 2, strength 50, listening 1 s at start-up so that it finds the primary active).
std::vector<SupervisorPlan> PlanSupervisors(const simulator::SimulationSetup& setup, bool standby = false);

}  // namespace swarmcare::launcher
