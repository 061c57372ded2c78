// Depth frames built analytically for the perception tests and benchmark: a pinhole camera at a
// CameraMount looks at a floor (z = 0) and axis-aligned boxes in the robot frame; each pixel's
// depth (z along the optical axis) is the nearest ray–box or ray–floor hit, 0 beyond the
// Kinect's 0.5–4.5 m. Optional seeded noise σ = 1.5 mm·(z/1 m)² and dropouts, as the Kinect model
// of issue 3. Independent of libs/world on purpose: it checks perception against plain geometry.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::test {

struct Box {  // robot frame, metres
  double x_min, x_max, y_min, y_max, z_min, z_max;
};

struct AnalyticScene {
  bool floor = true;
  std::vector<Box> boxes;
};

struct AnalyticCamera {
  int width = 640;
  int height = 480;
  double hfov_rad = 57.0 * 3.14159265358979323846 / 180.0;
  double vfov_rad = 43.0 * 3.14159265358979323846 / 180.0;
  double min_depth_m = 0.5;
  double max_depth_m = 4.5;
  double noise_at_1m_m = 0.0;
  double dropout_probability = 0.0;

  CameraIntrinsics Intrinsics() const {
    CameraIntrinsics in;
    in.fx_px = 0.5 * width / std::tan(0.5 * hfov_rad);
    in.fy_px = 0.5 * height / std::tan(0.5 * vfov_rad);
    in.cx_px = 0.5 * (width - 1);
    in.cy_px = 0.5 * (height - 1);
    return in;
  }
};

// Ray p = c + t·d (t ≥ 0) against an axis-aligned box (slab method); returns t or +inf.
inline double HitBox(const double c[3], const double d[3], const Box& box) {
  const double lo[3] = {box.x_min, box.y_min, box.z_min};
  const double hi[3] = {box.x_max, box.y_max, box.z_max};
  double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (c[k] < lo[k] || c[k] > hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double t0 = (lo[k] - c[k]) / d[k], t1 = (hi[k] - c[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return std::numeric_limits<double>::infinity();
  }
  return t_near;
}

inline DepthFrame RenderAnalytic(const AnalyticScene& scene, const AnalyticCamera& camera,
                                 const CameraMount& mount, double stamp_s, std::uint64_t seed = 1) {
  DepthFrame frame;
  frame.width = camera.width;
  frame.height = camera.height;
  frame.intrinsics = camera.Intrinsics();
  frame.metres_per_unit = 0.001;
  frame.stamp_s = stamp_s;
  frame.data.assign(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height), 0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double cy = std::cos(mount.yaw_rad), sy = std::sin(mount.yaw_rad);
  const double ct = std::cos(mount.pitch_down_rad), st = std::sin(mount.pitch_down_rad);
  const double r0[3] = {sy, -cy, 0.0}, r1[3] = {-st * cy, -st * sy, -ct}, r2[3] = {ct * cy, ct * sy, -st};
  const double c[3] = {mount.x_m, mount.y_m, mount.z_m};
  const CameraIntrinsics in = frame.intrinsics;
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const double a = (u - in.cx_px) / in.fx_px, b = (v - in.cy_px) / in.fy_px;
      // Ray with unit optical-z component, so the hit parameter t is the depth.
      const double d[3] = {a * r0[0] + b * r1[0] + r2[0], a * r0[1] + b * r1[1] + r2[1],
                           a * r0[2] + b * r1[2] + r2[2]};
      double t = std::numeric_limits<double>::infinity();
      if (scene.floor && d[2] < 0.0) t = -c[2] / d[2];
      for (const Box& box : scene.boxes) t = std::min(t, HitBox(c, d, box));
      if (camera.noise_at_1m_m > 0.0 && std::isfinite(t)) {
        t += camera.noise_at_1m_m * t * t * gauss(rng);
      }
      if (camera.dropout_probability > 0.0 && uniform(rng) < camera.dropout_probability) continue;
      if (!(t >= camera.min_depth_m && t <= camera.max_depth_m)) continue;
      frame.data[static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) +
                 static_cast<std::size_t>(u)] = static_cast<std::uint16_t>(std::lround(t * 1000.0));
    }
  }
  return frame;
}

}  // namespace swarmcare::test
