// ObstacleMemory: what the Kinect saw and can no longer see, as extra eq-8 distances.
//
// Why: the camera (0.45 m up, pitched 10° down, ±21.5° vertically) loses a dining table's top
// (0.70 m) within 1.2 m and sees nothing nearer than its minimum range (≈ 0.5 m) at all, while
// the shape function (eq 9) acts only within d_max = 0.6 m. The proximity sensors (0.1 m up)
// see the legs only where a beam happens to hit one. Without a memory the robot drives under a
// dining table into its legs: most robot-caused contacts of the randomized families.
//
// What: static obstacle points of the Kinect's fine sectors (kObstacle, |compensated ḋ| ≤
// max_static_rate_mps, nearer than max_range_m), kept in an odometry frame (dead reckoning of the
// robot's own wheel speeds, exact enough over a few seconds and free of the RFID fix jumps) at
// most one per cell_m grid cell, for lifetime_s. A point is forgotten early when the camera looks
// at it from farther than contradict_beyond_m (where a 0.70 m table top is still in view: ~1.23 m
// with the paper mount; taller overhangs leave the view earlier and may be forgotten) and sees
// nothing there any more, or only something more than 0.15 m farther. Points inside an exclusion disc (the person a leader follows, the
// leader a follower follows: bodies that stand still and then walk off) are not remembered.
//
// NearestForSensor gives, for a sensor mount of eq 8, the distance from the mount to the nearest
// remembered point within ±half_angle of its beam (and, for the two front sensors, in the robot's
// path on their side), in the robot's current frame. The robot node takes d_i = min(sensed d_i,
// remembered d_i) (README "Obstacle memory").
//
// Deterministic: driven only by its inputs (no clock, no randomness).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::fusion {

struct ObstacleMemorySettings {
  double lifetime_s = 2.5;            // (0, 60]
  double max_range_m = 1.6;           // remembered when seen at most this far from the camera, (0, 10]
  double cell_m = 0.05;               // one point per cell, (0, 1]
  double max_static_rate_mps = 0.2;   // |compensated ḋ| above this: moving, not remembered, [0, 5]
  double contradict_beyond_m = 1.3;   // forget a point the camera looks at from beyond this and no longer sees, ≥ 0
  std::size_t max_points = 4096;      // the least recently seen dropped first, [1, 1e6]
};

// One fine sector of a scan, as the node received it (robot frame at the scan, origin the
// camera's floor projection at origin_x_m ahead of the axle centre).
struct FineSectorView {
  double centre_bearing_rad = 0.0;
  double half_width_rad = 0.0;
  bool obstacle = false;   // kObstacle
  bool has_data = false;   // kObstacle or kClear
  double range_m = std::numeric_limits<double>::infinity();
  double compensated_rate_mps = std::numeric_limits<double>::quiet_NaN();
};

class ObstacleMemory {
 public:
  // Throws std::invalid_argument naming the setting when one is out of range.
  explicit ObstacleMemory(const ObstacleMemorySettings& settings);

  // Dead reckoning: the robot travelled distance_m along an arc while turning by turn_rad (wheel
  // odometry between two encoder samples; midpoint heading). Non-finite input is ignored.
  void AdvanceBy(double distance_m, double turn_rad);

  // A scan at stamp_s: remembers its static obstacle points and forgets contradicted ones.
  // `exclude_m` (robot frame) with `exclude_radius_m`: a body whose points are not remembered.
  void Observe(double stamp_s, double origin_x_m, const std::vector<FineSectorView>& sectors,
               std::optional<Vec2> exclude_m = std::nullopt, double exclude_radius_m = 0.0);

  // Drops points older than lifetime_s at now_s.
  void Expire(double now_s);

  // Distance from `mount` (robot frame) to the nearest remembered point within ±half_angle_rad of
  // the mount's beam; +∞ when there is none.
  double NearestInWedge(const ProximityMount& mount, double half_angle_rad) const;
  // The same, also counting, for a mount looking ahead (beam within ±half_angle of the robot's x
  // axis), every point ahead of it in the robot's path on the mount's side of the centre line
  // (0 ≤ ±y ≤ corridor_half_width_m). Two corner wedges leave the path between them unseen near
  // the robot; the memory must not (an edge right ahead slips out of both wedges at ~0.3 m).
  double NearestForSensor(const ProximityMount& mount, double half_angle_rad, double corridor_half_width_m) const;

  std::size_t size() const { return points_.size(); }
  // The remembered points in the robot's current frame (tests, diagnostics).
  std::vector<Vec2> PointsInRobotFrame() const;
  void Clear();

 private:
  struct Point {
    Vec2 odom_m;
    double stamp_s;
    std::int64_t cell_x, cell_y;
  };
  Vec2 ToOdom(Vec2 robot_m) const;

  ObstacleMemorySettings settings_;
  Pose2D odom_;  // the robot in the odometry frame
  std::vector<Point> points_;  // oldest first
};

}  // namespace swarmcare::fusion
