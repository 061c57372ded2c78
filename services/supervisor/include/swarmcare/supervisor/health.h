// The team's health verdict (FormationHealth.team_status and reason) from the per-robot entries
// the supervisor has filled: a pure function, thresholds from the configuration.
//
//   LOST      no live leader, or the leader farther from the person than max_leader_to_person_m;
//   STOPPED   every live robot of the assignment is stopped (protective stop or person too close);
//   DEGRADED  a robot of the assignment is dead (no pose within the lease), its status is stale,
//             it reports an input older than max_input_age_s, it is more than max_slot_error_m
//             off its slot, or it is in protective stop;
//   OK        none of these.
// The reason names every robot and figure involved, e.g. "robot 3 stale 1.4 s; robot 2 0.9 m off
// its slot", "leader 2 is 2.6 m from the person".
#pragma once

#include <string>
#include <vector>

#include "swarmcare/msgs/messages.h"

namespace swarmcare::supervisor {

struct HealthThresholds {
  double max_slot_error_m = 0.75;
  double max_leader_to_person_m = 2.5;
  double max_input_age_s = 0.3;
  double max_status_age_s = 0.5;
};

struct TeamVerdict {
  msgs::TeamStatus status = msgs::TeamStatus::kOk;
  std::string reason;
};

// `robots`: the assignment's robots (entries filled by the supervisor); `leader_robot_id`: 0 if
// none; `leader_to_person_m` < 0 when unknown (not checked then).
TeamVerdict AssessTeam(const std::vector<msgs::RobotHealthEntry>& robots,
                       std::uint32_t leader_robot_id, double leader_to_person_m,
                       const HealthThresholds& thresholds);

const char* StopReasonName(msgs::StopReason reason);
// "her gap", "side beam", ... ("?" for a value outside the enum).
const char* StopCauseName(msgs::StopCause cause);

}  // namespace swarmcare::supervisor
