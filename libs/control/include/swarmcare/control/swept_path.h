// The swept-path speed limit: this project's safety layer under the paper's law, not the paper's;
// switched by SweptPathParams::deceleration_mps2 (0 = off, the law as printed).
//
// Why. Eq 7 brakes with F1 = β1·(s1 + s2) (eq 8) against the pull F_u = C_v·v_cmd. With one front
// sensor at or below d̄ (s = 1) and the other free, F1 = β1 = 20 N against F_u up to C_v·v_max =
// 16 N: the net 4 N lets v_d decay with the model's time constant M/C_v = 0.5 s, so a robot at
// 0.6 m/s covers about 0.3 m more. A table leg seen 6 cm ahead, or 4 cm beside the front corner
// by a side sensor (inside the disc's path: the side sensors sit at y = ±L = ±0.14 m, the body's
// radius is 0.2 m), is run into. Legs are most of the families' contacts (README, "Batch experiments").
//
// What. Each of the four eq-8 ranges is a point: its sensor mount plus the range along the beam
// (robot frame; NaN counts as touching, at the mount). A point ahead of the axle (x > 0) whose
// lateral offset is less than the body's radius plus lateral_margin_m lies in the path the body
// sweeps driving straight on; its gap along the path is x − √((R + margin)² − y²). The forward
// reference speed v_d is capped at √(2·a·max(gap − stop_margin_m, 0)), the speed from which the
// robot stops within the gap at deceleration a; backing and turning are not limited. Outside
// ~0.35 m of anything in the path the cap is above v_max and the law is unchanged, so the stability
// analysis of section 3.3 (steady driving, nothing that close) holds.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::control {

struct SweptPathParams {
  double deceleration_mps2 = 1.0;  // a; 0: off (the law as printed)
  double body_radius_m = 0.2;      // R
  double lateral_margin_m = 0.05;
  double stop_margin_m = 0.02;
  double memory_s = 1.0;            // SweptPathLimiter: of motion; 0: what the rangers see now only
  double remember_within_m = 0.3;   // only ranges this near are kept
  double max_memory_s = 5.0;        // kept at most this long, moving or not
};

// The highest forward speed (m/s) from which the robot stops short of what the four ranges see in
// its path: +∞ when nothing is in it or the limit is off.
double SweptPathSpeedLimit(const std::array<double, 4>& obstacle_distance_m, const ProximityLayout& layout,
                           const SweptPathParams& params);
// The same for robot-frame points.
double SweptPathSpeedLimit(const std::vector<Vec2>& points_m, const SweptPathParams& params);

// The same for a disc the robot's body must keep out of (a person and the distance allowed to
// her: keep_off_radius_m = her radius plus that distance), centred at `centre_m` (robot frame):
// driving straight on, the body's edge stops keep_off_radius_m from her centre.
double SpeedLimitBeforeDisc(Vec2 centre_m, double keep_off_radius_m, const SweptPathParams& params);

// The limit with a short memory: a thin leg that slips out of a beam as the robot turns lies in
// the unseen wedge between the front and the side beam of a corner, still in the path. Points the
// rangers saw nearer than remember_within_m are kept in a wheel-odometry frame (dead reckoning of
// the measured wheel rates, free of the pose estimate's fix jumps) and count as seen. They age only
// while the robot moves: standing, what it saw is still where it was (forgetting by time, a robot
// that stopped for a leg stood a second with nothing on its beams and drove into it: f_family
// seed 32, g_family seed 13). Forgotten after memory_s of motion, or max_memory_s after they were
// seen at the latest (a passer-by who stood in the path and walked off). NaN readings count as
// touching for the step they come in, and are not kept.
class SweptPathLimiter {
 public:
  SweptPathLimiter(const SweptPathParams& params, const ProximityLayout& layout, double control_period_s)
      : params_(params), layout_(layout), period_s_(control_period_s) {}
  // One control step (control_period_s): the robot moved `forward_m` and turned `turn_rad` since
  // the last. A range whose `keep` is false counts this step but is not kept.
  double Step(const std::array<double, 4>& obstacle_distance_m, double forward_m, double turn_rad,
              const std::array<bool, 4>& keep = {true, true, true, true});
  void Reset();
  std::size_t remembered() const { return points_.size(); }

 private:
  struct Kept {
    Vec2 odom_m;
    std::uint64_t seen_step;         // step_ when seen
    std::uint64_t seen_moving_step;  // moving_steps_ when seen
  };
  SweptPathParams params_;
  ProximityLayout layout_;
  double period_s_;
  std::uint64_t step_ = 0;
  std::uint64_t moving_steps_ = 0;  // control steps in which the robot moved
  Pose2D odom_;  // the robot in its odometry frame
  std::vector<Kept> points_;  // oldest first
  std::vector<Vec2> scratch_;
};

}  // namespace swarmcare::control
