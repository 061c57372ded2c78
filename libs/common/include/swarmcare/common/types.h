// Plain value types used across swarmcare's pure libraries.
//
// Conventions (ERRATA.md): world frame x right, y up (paper-setups.md); heading φ counter-clockwise
// positive from the world x axis; robot frame x forward, y left, z up. SI units, in names where
// a value has one.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace swarmcare {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Norm(Vec2 a) { return std::hypot(a.x, a.y); }

// A planar pose: position and heading (CCW from world x).
struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

// Wraps an angle to (−π, π].
inline double WrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

// Robot-frame point → world frame.
inline Vec2 RobotToWorld(const Pose2D& pose, Vec2 p_robot) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  return {pose.x_m + c * p_robot.x - s * p_robot.y, pose.y_m + s * p_robot.x + c * p_robot.y};
}

// Dead reckoning: `pose` after driving `distance_m` along an arc while turning by `turn_rad`
// (wheel odometry between two samples; midpoint heading).
inline Pose2D AdvanceAlongArc(const Pose2D& pose, double distance_m, double turn_rad) {
  const double mid = pose.heading_rad + 0.5 * turn_rad;
  return {pose.x_m + distance_m * std::cos(mid), pose.y_m + distance_m * std::sin(mid),
          WrapAngle(pose.heading_rad + turn_rad)};
}

// World-frame point → robot frame.
inline Vec2 WorldToRobot(const Pose2D& pose, Vec2 p_world) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  const double dx = p_world.x - pose.x_m, dy = p_world.y - pose.y_m;
  return {c * dx + s * dy, -s * dx + c * dy};
}

// One proximity sensor's mount on the robot body (robot frame). Index convention of eq 8:
// 0 right, 1 front-right (looking ahead), 2 front-left (looking ahead), 3 left.
struct ProximityMount {
  double x_m = 0.0;          // ahead of the axle centre
  double y_m = 0.0;          // to the left of the axle centre
  double heading_rad = 0.0;  // direction of the beam, CCW from robot x
};

inline constexpr int kProximitySensorCount = 4;
using ProximityLayout = std::array<ProximityMount, kProximitySensorCount>;

// The paper's front-corner layout (ERRATA.md, "Sensor layout"): all four sensors at the front
// corners (L ahead of the axle, ±L sideways); 0 looks right, 1 and 2 ahead, 3 left.
inline ProximityLayout PaperProximityLayout(double half_width_m) {
  const double L = half_width_m;
  const double quarter = std::numbers::pi / 2.0;
  return {{{L, -L, -quarter}, {L, -L, 0.0}, {L, L, 0.0}, {L, L, quarter}}};
}

// Pinhole intrinsics of a depth camera, in pixels.
struct CameraIntrinsics {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
};

// Where the depth camera sits on the robot (robot frame) and how it is tilted.
// pitch_down_rad > 0 tilts the optical axis towards the floor.
struct CameraMount {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;
  double pitch_down_rad = 0.0;
};

// One depth image as a sensor delivers it: row-major, one uint16 per pixel, 0 = no measurement.
// metres_per_unit converts a raw value to metres (Kinect/OpenNI: 0.001; TUM RGB-D PNGs: 1/5000).
// Depth is the z coordinate along the optical axis, not the ray length (Kinect convention).
struct DepthFrame {
  int width = 0;
  int height = 0;
  CameraIntrinsics intrinsics;
  double metres_per_unit = 0.001;
  double stamp_s = 0.0;
  std::vector<std::uint16_t> data;
};

}  // namespace swarmcare
