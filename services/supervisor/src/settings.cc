#include "swarmcare/supervisor/settings.h"

#include <algorithm>

#include "swarmcare/config/text_config.h"

namespace swarmcare::supervisor {

SupervisorSettings MakeSupervisorSettings(const config::SupervisorConfig& c, const std::string& origin) {
  SupervisorSettings s;
  s.team_id = c.team_id();
  s.supervisor_id = c.supervisor_id();
  s.ownership_strength = c.ownership_strength();
  s.robot_ids.assign(c.robot_ids().begin(), c.robot_ids().end());
  if (s.robot_ids.empty())
    throw config::ConfigError({config::Problem(origin, "robot_ids", "list the team's robots (1 to 6)")});
  for (std::size_t i = 0; i < s.robot_ids.size(); ++i)
    if (std::count(s.robot_ids.begin(), s.robot_ids.end(), s.robot_ids[i]) > 1)
      throw config::ConfigError({config::Problem(origin, "robot_ids[" + std::to_string(i) + "]",
                                                 "robot " + std::to_string(s.robot_ids[i]) + " listed twice")});
  switch (c.formation()) {
    case config::COLUMN: s.shape = formation::Shape::kColumn; break;
    case config::WEDGE: s.shape = formation::Shape::kWedge; break;
    case config::LINE_ABREAST: s.shape = formation::Shape::kLineAbreast; break;
  }
  s.spacing_m = c.spacing_m();
  s.leader_following_distance_m = c.leader_following_distance_m();
  s.robot_lease_s = c.robot_lease_s();
  s.takeover_s = c.takeover_s();
  s.startup_listen_s = c.startup_listen_s();
  s.heartbeat_period_s = c.heartbeat_period_s();
  s.assignment_refresh_s = c.assignment_refresh_s();
  s.health_period_s = c.health_period_s();
  s.leader_policy.switch_margin_m = c.leader_switch_margin_m();
  s.leader_policy.switch_hold_s = c.leader_switch_hold_s();
  s.leader_unhealthy_grace_s = c.leader_unhealthy_grace_s();
  s.rejoin_probation_s = c.rejoin_probation_s();
  s.thresholds.max_slot_error_m = c.max_slot_error_m();
  s.thresholds.max_leader_to_person_m = c.max_leader_to_person_m();
  s.thresholds.max_input_age_s = c.max_input_age_s();
  s.thresholds.max_status_age_s = c.max_status_age_s();
  // A standby must notice a dead primary before robots give up their assignment, and the
  // assignment must be refreshed well within the takeover time.
  if (s.assignment_refresh_s >= s.takeover_s + s.startup_listen_s + 1.0)
    throw config::ConfigError({config::Problem(origin, "assignment_refresh_s",
                                               "must be shorter than takeover_s + startup_listen_s + 1 s")});
  if (s.heartbeat_period_s >= s.takeover_s)
    throw config::ConfigError({config::Problem(origin, "heartbeat_period_s",
                                               "must be shorter than takeover_s (a live primary would look dead)")});
  return s;
}

}  // namespace swarmcare::supervisor
