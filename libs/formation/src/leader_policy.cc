#include "swarmcare/formation/leader_policy.h"

#include <limits>

namespace swarmcare::formation {

namespace {
double DistanceOrInfinity(const LeaderCandidate& c) {
  return c.distance_to_person_m.value_or(std::numeric_limits<double>::infinity());
}
}  // namespace

LeaderPolicy::LeaderPolicy(const LeaderPolicyParams& params) : params_(params) {}

std::uint32_t LeaderPolicy::Choose(double now_s, std::uint32_t current_leader,
                                   const std::vector<LeaderCandidate>& candidates) {
  const LeaderCandidate* current = nullptr;
  const LeaderCandidate* closest = nullptr;
  for (const LeaderCandidate& c : candidates) {
    if (!c.healthy) continue;
    if (c.robot_id == current_leader) current = &c;
    // Strictly closer only: ties keep the earlier (preferred) robot.
    if (closest == nullptr || DistanceOrInfinity(c) < DistanceOrInfinity(*closest)) closest = &c;
  }
  if (closest == nullptr) {
    challenger_ = 0;
    return 0;
  }
  if (current == nullptr) {  // no healthy leader: the closest takes over at once
    challenger_ = 0;
    return closest->robot_id;
  }
  const bool closer_by_margin = closest != current && closest->distance_to_person_m &&
                                current->distance_to_person_m &&
                                *closest->distance_to_person_m + params_.switch_margin_m <
                                    *current->distance_to_person_m;
  if (!closer_by_margin) {
    challenger_ = 0;
    return current->robot_id;
  }
  if (challenger_ != closest->robot_id) {
    challenger_ = closest->robot_id;
    challenger_since_s_ = now_s;
  }
  if (now_s - challenger_since_s_ >= params_.switch_hold_s) {
    challenger_ = 0;
    return closest->robot_id;
  }
  return current->robot_id;
}

}  // namespace swarmcare::formation
