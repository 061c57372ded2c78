// Who leads the team (the robot that follows the person): the supervisor's documented policy.
//
//   1. Only healthy candidates lead (alive, not faulty, own pose and obstacle data fresh).
//   2. A healthy current leader keeps the role — unless another healthy robot has been closer to
//      the person by more than `switch_margin_m` for `switch_hold_s` without interruption
//      (hysteresis in distance and time, so the role does not flap between two robots at almost
//      the same distance).
//   3. Without a healthy current leader the healthy robot closest to the person leads; when the
//      person's position is unknown, or distances tie, the earlier robot in the candidate list
//      (the configured preference order) wins.
// Deterministic: the same sequence of calls gives the same choices.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace swarmcare::formation {

struct LeaderCandidate {
  std::uint32_t robot_id = 0;
  bool healthy = false;
  std::optional<double> distance_to_person_m;  // unknown: no pose or no person position
};

struct LeaderPolicyParams {
  double switch_margin_m = 1.0;
  double switch_hold_s = 3.0;
};

class LeaderPolicy {
 public:
  explicit LeaderPolicy(const LeaderPolicyParams& params = {});

  // The leader at time now_s given the current one (0: none) and the candidates in preference
  // order; 0 when no candidate is healthy.
  std::uint32_t Choose(double now_s, std::uint32_t current_leader,
                       const std::vector<LeaderCandidate>& candidates);

 private:
  LeaderPolicyParams params_;
  std::uint32_t challenger_ = 0;    // the robot closer than the leader by the margin
  double challenger_since_s_ = 0.0;
};

}  // namespace swarmcare::formation
