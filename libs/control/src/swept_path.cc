#include "swarmcare/control/swept_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace swarmcare::control {

namespace {

constexpr double kNoLimit = std::numeric_limits<double>::infinity();
constexpr double kStandingSpeedMps = 0.02;  // below this (forward plus the disc's edge turning) memory does not age

// Where range i puts its point (robot frame); none for "nothing sensed". NaN counts as touching.
std::optional<Vec2> RangePoint(double range_m, const ProximityMount& mount) {
  const double range = std::isnan(range_m) ? 0.0 : range_m;
  if (!std::isfinite(range)) return std::nullopt;
  return Vec2{mount.x_m + range * std::cos(mount.heading_rad), mount.y_m + range * std::sin(mount.heading_rad)};
}

// Stopping short of a disc of radius reach_m − R (a point: the lateral margin) centred at `point`.
double LimitFor(Vec2 point, double reach_m, const SweptPathParams& p) {
  if (point.x <= 0.0 || std::abs(point.y) >= reach_m) return kNoLimit;
  const double gap_m = point.x - std::sqrt(reach_m * reach_m - point.y * point.y);
  return std::sqrt(2.0 * p.deceleration_mps2 * std::max(gap_m - p.stop_margin_m, 0.0));
}

double LimitFor(Vec2 point, const SweptPathParams& p) {
  return LimitFor(point, p.body_radius_m + p.lateral_margin_m, p);
}

}  // namespace

double SweptPathSpeedLimit(const std::array<double, 4>& obstacle_distance_m, const ProximityLayout& layout,
                           const SweptPathParams& p) {
  double limit = kNoLimit;
  if (!(p.deceleration_mps2 > 0.0)) return limit;
  for (std::size_t i = 0; i < obstacle_distance_m.size(); ++i)
    if (const std::optional<Vec2> point = RangePoint(obstacle_distance_m[i], layout[i]))
      limit = std::min(limit, LimitFor(*point, p));
  return limit;
}

double SweptPathSpeedLimit(const std::vector<Vec2>& points_m, const SweptPathParams& p) {
  double limit = kNoLimit;
  if (!(p.deceleration_mps2 > 0.0)) return limit;
  for (const Vec2& point : points_m) limit = std::min(limit, LimitFor(point, p));
  return limit;
}

double SpeedLimitBeforeDisc(Vec2 centre_m, double keep_off_radius_m, const SweptPathParams& p) {
  if (!(p.deceleration_mps2 > 0.0)) return kNoLimit;
  return LimitFor(centre_m, p.body_radius_m + keep_off_radius_m, p);
}

void SweptPathLimiter::Reset() {
  step_ = 0;
  moving_steps_ = 0;
  odom_ = {};
  points_.clear();
}

double SweptPathLimiter::Step(const std::array<double, 4>& obstacle_distance_m, double forward_m, double turn_rad,
                              const std::array<bool, 4>& keep) {
  if (!(params_.deceleration_mps2 > 0.0)) return kNoLimit;
  ++step_;
  if (std::isfinite(forward_m) && std::isfinite(turn_rad)) {
    odom_ = AdvanceAlongArc(odom_, forward_m, turn_rad);
    // Moving: the body's edge sweeps faster than kStandingSpeedMps (forward, or turning).
    if (std::abs(forward_m) + params_.body_radius_m * std::abs(turn_rad) > kStandingSpeedMps * period_s_)
      ++moving_steps_;
  }
  // Forget what is older than memory_s of motion or max_memory_s (1e-9: N steps of dt reach N·dt).
  // Both ages grow with the order of insertion, so the old points are a prefix.
  const auto young = std::find_if(points_.begin(), points_.end(), [&](const Kept& k) {
    return static_cast<double>(moving_steps_ - k.seen_moving_step) * period_s_ <= params_.memory_s + 1e-9 &&
           static_cast<double>(step_ - k.seen_step) * period_s_ <= params_.max_memory_s + 1e-9;
  });
  points_.erase(points_.begin(), young);
  scratch_.clear();
  for (std::size_t i = 0; i < obstacle_distance_m.size(); ++i) {
    const std::optional<Vec2> point = RangePoint(obstacle_distance_m[i], layout_[i]);
    if (!point) continue;
    scratch_.push_back(*point);
    // What the rangers could not measure (NaN: touching for now) is not kept: once they measure
    // again they say what is there. (Kept, it held a robot after every stale-data stop.)
    const double range = obstacle_distance_m[i];
    if (keep[i] && params_.memory_s > 0.0 && range < params_.remember_within_m)
      points_.push_back({RobotToWorld(odom_, *point), step_, moving_steps_});
  }
  // WorldToRobot with the rotation computed once for all kept points (a few hundred per step).
  const double c = std::cos(odom_.heading_rad), s = std::sin(odom_.heading_rad);
  for (const Kept& k : points_) {
    const double dx = k.odom_m.x - odom_.x_m, dy = k.odom_m.y - odom_.y_m;
    scratch_.push_back({c * dx + s * dy, -s * dx + c * dy});
  }
  return SweptPathSpeedLimit(scratch_, params_);
}

}  // namespace swarmcare::control
