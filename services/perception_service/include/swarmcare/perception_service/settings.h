// The perception service's settings from its configuration file (perception_service.proto) and
// the robot's configuration (sensor layout, wheels).
#pragma once

#include <string>

#include "swarmcare/config/perception_service.pb.h"
#include "swarmcare/config/robot_config.h"
#include "swarmcare/perception_service/perception_service_core.h"

namespace swarmcare::perception_service {

// Throws config::ConfigError naming the field when the combination is invalid.
ServiceSettings MakeServiceSettings(const config::PerceptionServiceConfig& service,
                                    const config::RobotConfig& robot, const std::string& origin);

}  // namespace swarmcare::perception_service
