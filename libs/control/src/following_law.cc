#include "swarmcare/control/following_law.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::control {

FollowingInputs ComputeFollowingInputs(const Pose2D& robot, const FollowTarget& target,
                                       const FollowingParams& f, const ReferenceModelParams& r,
                                       const MotionLimits& limits) {
  FollowingInputs out;
  const double dx = target.slot.x - robot.x_m, dy = target.slot.y - robot.y_m;
  out.slot_distance_m = std::hypot(dx, dy);
  const double heading_error = WrapAngle(target.heading_rad - robot.heading_rad);
  out.slot_bearing_rad =
      out.slot_distance_m > 0.0 ? WrapAngle(std::atan2(dy, dx) - robot.heading_rad) : heading_error;
  const double w = std::min(out.slot_distance_m / f.heading_blend_radius_m, 1.0);
  const double steering_error = WrapAngle(w * out.slot_bearing_rad + (1.0 - w) * heading_error);

  out.tau_u_nm = f.k_theta_nm_per_rad * steering_error;
  const double along_track_m = out.slot_distance_m * std::cos(out.slot_bearing_rad);
  const double raw = (target.speed_mps * std::cos(heading_error) + f.k_rho_per_s * along_track_m) *
                     std::max(std::cos(steering_error), 0.0);
  out.speed_command_mps = std::clamp(raw, 0.0, limits.max_speed_mps);
  out.f_u_n = r.c_v_ns_per_m * out.speed_command_mps;
  return out;
}

double YieldToSideObstacle(double tau_u_nm, const std::array<double, 4>& shape_values, double side_yield) {
  const double s = tau_u_nm < 0.0 ? shape_values[0] : shape_values[3];  // d_0 right, d_3 left (eq 8)
  return tau_u_nm * std::clamp(1.0 - side_yield * s, 0.0, 1.0);
}

Vec2 SlotBehind(const Pose2D& target, double distance_m) {
  return {target.x_m - distance_m * std::cos(target.heading_rad),
          target.y_m - distance_m * std::sin(target.heading_rad)};
}

Vec2 SlotOnLineOfSight(Vec2 target, Vec2 robot, double distance_m) {
  const Vec2 towards_robot = robot - target;
  const double n = Norm(towards_robot);
  if (n < 1e-9) return target;
  return target + (distance_m / n) * towards_robot;
}

Vec2 SlotOutside(Vec2 slot, Vec2 target, Vec2 robot, double min_distance_m) {
  const Vec2 from_target = slot - target;
  const double n = Norm(from_target);
  if (n >= min_distance_m) return slot;
  const Vec2 towards_robot = robot - target;
  const Vec2 direction = n > 0.05 ? (1.0 / n) * from_target
                                  : (1.0 / std::max(Norm(towards_robot), 1e-6)) * towards_robot;
  return target + min_distance_m * direction;
}

Vec2 SlotAtOffset(const Pose2D& target, Vec2 offset) { return RobotToWorld(target, offset); }

}  // namespace swarmcare::control
