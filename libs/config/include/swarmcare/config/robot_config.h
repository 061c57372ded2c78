// A robot's configuration (robot.proto): load, validate once, convert to the parameter structs of
// the control and stability libraries.
#pragma once

#include <string>
#include <vector>

#include "swarmcare/config/robot.pb.h"
#include "swarmcare/config/text_config.h"
#include "swarmcare/control/params.h"
#include "swarmcare/stability/wall_model.h"

namespace swarmcare::config {

// The shipped default (deploy/config/robot_default.pbtxt in the source tree).
std::string DefaultRobotConfigPath();

// Schema rules plus cross-field checks (d̄ < d_max, sensor count 0 or 4, range_min < range_max,
// side sensors ahead of the axle; the local-minimum escape's sensor ranges inside (d̄, range_max]
// and its detour speed within v_max). Each problem names origin and field.
std::vector<std::string> ValidateRobotConfig(const RobotConfig& config, const std::string& origin);

// Parses and validates; throws ConfigError listing every problem.
RobotConfig LoadRobotConfig(const std::string& path);
RobotConfig ParseRobotConfig(const std::string& text, const std::string& origin);

// The sensor layout the configuration describes (the paper's front corners when none is given).
swarmcare::ProximityLayout ProximityLayoutOf(const RobotConfig& config);

control::ControllerParams ToControllerParams(const RobotConfig& config);
stability::StabilityParams ToStabilityParams(const RobotConfig& config);

}  // namespace swarmcare::config
