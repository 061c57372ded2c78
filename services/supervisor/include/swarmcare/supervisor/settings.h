// Everything a supervisor needs, assembled once at start-up from its validated configuration
// (supervisor.proto).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarmcare/config/supervisor.pb.h"
#include "swarmcare/formation/leader_policy.h"
#include "swarmcare/formation/slots.h"
#include "swarmcare/supervisor/health.h"

namespace swarmcare::supervisor {

struct SupervisorSettings {
  std::uint32_t team_id = 0;
  std::uint32_t supervisor_id = 1;
  std::int32_t ownership_strength = 100;
  std::vector<std::uint32_t> robot_ids;  // preference order
  formation::Shape shape = formation::Shape::kColumn;
  double spacing_m = 1.0;
  double leader_following_distance_m = 1.0;
  double robot_lease_s = 0.4;
  double takeover_s = 0.4;
  double startup_listen_s = 0.5;
  double heartbeat_period_s = 0.1;
  double assignment_refresh_s = 0.2;
  double health_period_s = 0.1;
  formation::LeaderPolicyParams leader_policy;
  double leader_unhealthy_grace_s = 1.0;
  double rejoin_probation_s = 15.0;
  HealthThresholds thresholds;
  // Lockstep simulation: the assignment is fixed before tick 1 (robot_ids order, first leads) and
  // never changes (a silent robot stalls the simulation rather than dying); ages are in simulated
  // time (the newest pose stamp).
  bool lockstep = false;
};

// Throws config::ConfigError naming the field (e.g. a robot listed twice).
SupervisorSettings MakeSupervisorSettings(const config::SupervisorConfig& config,
                                          const std::string& origin);

}  // namespace swarmcare::supervisor
