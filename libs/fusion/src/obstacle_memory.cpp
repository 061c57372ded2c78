#include "swarmcare/fusion/obstacle_memory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarmcare::fusion {

namespace {

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ObstacleMemorySettings: ") + what);
}

// A point the camera should see again is "no longer there" when its sector now reads clear, or
// an obstacle this much farther away.
constexpr double kContradictionMarginM = 0.15;

}  // namespace

ObstacleMemory::ObstacleMemory(const ObstacleMemorySettings& s) : settings_(s) {
  Require(s.lifetime_s > 0.0 && s.lifetime_s <= 60.0, "lifetime_s must be in (0, 60]");
  Require(s.max_range_m > 0.0 && s.max_range_m <= 10.0, "max_range_m must be in (0, 10]");
  Require(s.cell_m > 0.0 && s.cell_m <= 1.0, "cell_m must be in (0, 1]");
  Require(s.max_static_rate_mps >= 0.0 && s.max_static_rate_mps <= 5.0, "max_static_rate_mps must be in [0, 5]");
  Require(s.contradict_beyond_m >= 0.0 && std::isfinite(s.contradict_beyond_m), "contradict_beyond_m must be >= 0");
  Require(s.max_points >= 1 && s.max_points <= 1'000'000, "max_points must be in [1, 1e6]");
}

void ObstacleMemory::AdvanceBy(double distance_m, double turn_rad) {
  if (!std::isfinite(distance_m) || !std::isfinite(turn_rad)) return;
  odom_ = AdvanceAlongArc(odom_, distance_m, turn_rad);
}

Vec2 ObstacleMemory::ToOdom(Vec2 p) const { return RobotToWorld(odom_, p); }

void ObstacleMemory::Observe(double stamp_s, double origin_x_m, const std::vector<FineSectorView>& sectors,
                             std::optional<Vec2> exclude_m, double exclude_radius_m) {
  const Vec2 origin{origin_x_m, 0.0};
  const double c = std::cos(odom_.heading_rad), s = std::sin(odom_.heading_rad);
  auto to_robot = [&](Vec2 q) {
    const Vec2 d{q.x - odom_.x_m, q.y - odom_.y_m};
    return Vec2{c * d.x + s * d.y, -s * d.x + c * d.y};
  };
  // Forget what the camera now looks at from far enough to see it, and does not see.
  std::erase_if(points_, [&](const Point& p) {
    const Vec2 rel = to_robot(p.odom_m) - origin;
    const double range = Norm(rel);
    if (range <= settings_.contradict_beyond_m) return false;
    const double bearing = std::atan2(rel.y, rel.x);
    for (const FineSectorView& sector : sectors) {
      if (!sector.has_data || std::abs(WrapAngle(bearing - sector.centre_bearing_rad)) > sector.half_width_rad)
        continue;
      if (!sector.obstacle || sector.range_m > range + kContradictionMarginM) return true;
    }
    return false;
  });
  for (const FineSectorView& sector : sectors) {
    if (!sector.obstacle || !std::isfinite(sector.range_m) || sector.range_m > settings_.max_range_m) continue;
    if (!std::isfinite(sector.compensated_rate_mps) ||
        std::abs(sector.compensated_rate_mps) > settings_.max_static_rate_mps)
      continue;
    const Vec2 robot_frame =
        origin + sector.range_m * Vec2{std::cos(sector.centre_bearing_rad), std::sin(sector.centre_bearing_rad)};
    if (exclude_m && Norm(robot_frame - *exclude_m) <= exclude_radius_m) continue;
    const Vec2 q = ToOdom(robot_frame);
    const auto cx = static_cast<std::int64_t>(std::floor(q.x / settings_.cell_m));
    const auto cy = static_cast<std::int64_t>(std::floor(q.y / settings_.cell_m));
    // One point per cell: a newer sighting replaces the older (moved to the back, newest last).
    std::erase_if(points_, [&](const Point& p) { return p.cell_x == cx && p.cell_y == cy; });
    points_.push_back({q, stamp_s, cx, cy});
  }
  if (points_.size() > settings_.max_points)
    points_.erase(points_.begin(), points_.begin() + static_cast<std::ptrdiff_t>(points_.size() - settings_.max_points));
}

void ObstacleMemory::Expire(double now_s) {
  std::erase_if(points_, [&](const Point& p) { return now_s - p.stamp_s > settings_.lifetime_s; });
}

double ObstacleMemory::NearestInWedge(const ProximityMount& mount, double half_angle_rad) const {
  return NearestForSensor(mount, half_angle_rad, 0.0);
}

double ObstacleMemory::NearestForSensor(const ProximityMount& mount, double half_angle_rad,
                                        double corridor_half_width_m) const {
  double nearest = std::numeric_limits<double>::infinity();
  const Vec2 at{mount.x_m, mount.y_m};
  const bool looks_ahead = corridor_half_width_m > 0.0 && std::abs(WrapAngle(mount.heading_rad)) <= half_angle_rad;
  const double side = mount.y_m >= 0.0 ? 1.0 : -1.0;  // the mount's side of the centre line
  const double c = std::cos(odom_.heading_rad), s = std::sin(odom_.heading_rad);
  for (const Point& p : points_) {
    const Vec2 d{p.odom_m.x - odom_.x_m, p.odom_m.y - odom_.y_m};
    const Vec2 robot{c * d.x + s * d.y, -s * d.x + c * d.y};
    const Vec2 rel = robot - at;
    const double range = Norm(rel);
    if (range >= nearest) continue;
    const bool in_path = looks_ahead && rel.x >= 0.0 && side * robot.y >= 0.0 && side * robot.y <= corridor_half_width_m;
    if (in_path || std::abs(WrapAngle(std::atan2(rel.y, rel.x) - mount.heading_rad)) <= half_angle_rad) nearest = range;
  }
  return nearest;
}

std::vector<Vec2> ObstacleMemory::PointsInRobotFrame() const {
  std::vector<Vec2> out;
  out.reserve(points_.size());
  for (const Point& p : points_) out.push_back(WorldToRobot(odom_, p.odom_m));
  return out;
}

void ObstacleMemory::Clear() { points_.clear(); }

}  // namespace swarmcare::fusion
