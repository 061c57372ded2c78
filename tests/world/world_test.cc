// Tests of libs/world with known answers: ray casts, the dining-table legs/top distinction, the
// depth renderer against geometry and against a per-pixel reference, noise statistics,
// determinism, pedestrians, sensors and contacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarmcare/world/contacts.h"
#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/example_scenes.h"
#include "swarmcare/world/geometry.h"
#include "swarmcare/world/pedestrians.h"
#include "swarmcare/world/scene.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::world {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ---- Ray casts -----------------------------------------------------------------------------------

TEST(RayCast, SegmentHitAtKnownRange) {
  // Ray from the origin along +x; segment x = 2, y ∈ [−1, 1].
  EXPECT_DOUBLE_EQ(RaySegment({0, 0}, {1, 0}, {2, -1}, {2, 1}), 2.0);
  // Non-unit direction: t is in units of the direction.
  EXPECT_DOUBLE_EQ(RaySegment({0, 0}, {2, 0}, {2, -1}, {2, 1}), 1.0);
  EXPECT_EQ(RaySegment({0, 0}, {-1, 0}, {2, -1}, {2, 1}), kNoHit);  // behind
  EXPECT_EQ(RaySegment({0, 0}, {1, 0}, {2, 0.5}, {2, 1}), kNoHit);  // passes below the segment
  EXPECT_EQ(RaySegment({0, 0}, {1, 0}, {1, 0}, {3, 0}), kNoHit);    // parallel
}

TEST(RayCast, CircleEntryAndInside) {
  // Circle at (3, 0.6) radius 1: entry at x = 3 − √(1 − 0.36) = 2.2.
  EXPECT_NEAR(RayCircle({0, 0}, {1, 0}, {3, 0.6}, 1.0), 2.2, 1e-12);
  EXPECT_EQ(RayCircle({0, 0}, {1, 0}, {3, 1.2}, 1.0), kNoHit);
  EXPECT_EQ(RayCircle({3, 0.6}, {1, 0}, {3, 0.6}, 1.0), kNoHit);  // starts inside
}

TEST(RayCast, RotatedRectangle) {
  // A 2 × 2 square centred at (4, 0) rotated 45°: its left corner is at x = 4 − √2.
  Scene scene;
  BoxSpec box;
  box.centre_m = {4, 0};
  box.length_m = box.width_m = 2.0;
  box.yaw_rad = 45 * kDeg;
  box.z_max_m = 1.0;
  scene.AddBox(box);
  const Primitive& p = scene.primitives()[0];
  EXPECT_NEAR(RayRectangle({0, 0}, {1, 0}, p), 4 - std::sqrt(2.0), 1e-12);
  // A ray at y = 0.5 meets the lower-left face x − 4 = −√2 + |y| → x = 4 − √2 + 0.5.
  EXPECT_NEAR(RayRectangle({0, 0.5}, {1, 0}, p), 4 - std::sqrt(2.0) + 0.5, 1e-12);
  EXPECT_EQ(RayRectangle({4, 0}, {1, 0}, p), kNoHit);  // inside
}

TEST(RayCast, SceneRespectsHeightsKindsAndExclusion) {
  Scene scene;
  scene.AddWall({5, -5}, {5, 5}, 2.5);
  BoxSpec low;
  low.centre_m = {2, 0};
  low.length_m = low.width_m = 0.5;
  low.z_max_m = 0.3;
  const int box = scene.AddBox(low);
  const int robot = scene.AddCylinder(BodyKind::kRobot, {1, 0}, 0.2, 0.4);
  RayHit hit = scene.CastRay({0, 0}, {1, 0}, 0.1, 10.0);
  EXPECT_TRUE(hit.hit);
  EXPECT_EQ(hit.body_id, robot);
  EXPECT_NEAR(hit.range_m, 0.8, 1e-12);
  hit = scene.CastRay({0, 0}, {1, 0}, 0.1, 10.0, robot);
  EXPECT_EQ(hit.body_id, box);
  EXPECT_EQ(hit.kind, BodyKind::kBox);
  EXPECT_NEAR(hit.range_m, 1.75, 1e-12);
  hit = scene.CastRay({0, 0}, {1, 0}, 0.5, 10.0);  // above the box and the robot
  EXPECT_EQ(hit.kind, BodyKind::kWall);
  EXPECT_NEAR(hit.range_m, 5.0, 1e-12);
  EXPECT_FALSE(scene.CastRay({0, 0}, {1, 0}, 0.5, 4.0).hit);  // beyond max range
  hit = scene.CastRay({0, 0}, {1, 0}, 0.1, 10.0, -1, MaskOf(BodyKind::kWall));
  EXPECT_EQ(hit.kind, BodyKind::kWall);
}

// ---- Dining table: proximity at 0.1 m vs Kinect ------------------------------------------------

// Top view: a robot at the origin faces +x; a dining table (1.2 long across the view, 0.6 deep)
// centred 1.5 m ahead; legs 0.05 square, 0.05 inside the corners (y = ±0.5, x = 1.5 ± 0.2).
TEST(DiningTable, ProximityPassesBetweenLegsKinectSeesTop) {
  Scene scene;
  scene.AddTable(DiningTable({1.5, 0.0}, 90 * kDeg));
  ProximityModel model;
  model.max_range_m = 3.0;
  ProximitySensors sensors(model, 1);
  const ProximityReadings r = sensors.ReadNoiseless(scene, {0, 0, 0}, -1);
  // The two front sensors at y = ±0.15 look between the legs (y = ±0.5): no echo.
  EXPECT_FALSE(r[1].valid);
  EXPECT_FALSE(r[2].valid);
  EXPECT_EQ(r[1].status, ProximityReading::Status::kNoEcho);
  // A ray at the leg's y hits its near face: x = 1.5 − 0.225 − 0.025 = 1.25 (sensor at x = 0.15).
  const RayHit leg = scene.CastRay({0.15, 0.5}, {1, 0}, 0.1, 3.0);
  ASSERT_TRUE(leg.hit);
  EXPECT_NEAR(leg.range_m, 1.25 - 0.15, 1e-12);
  // The same ray at 0.72 m (table-top height) hits the top's edge at x = 1.2.
  const RayHit top = scene.CastRay({0.15, 0.0}, {1, 0}, 0.72, 3.0);
  ASSERT_TRUE(top.hit);
  EXPECT_NEAR(top.range_m, 1.05, 1e-12);

  // Kinect at 0.45 m, level: the centre column sees the slab's front face (x = 1.2, z 0.70–0.75)
  // at depth 1.2 − 0.1 (camera 0.1 ahead): rows where z = 0.45 − yn·1.1 ∈ [0.70, 0.75].
  DepthRenderer renderer(KinectModel{}, 7);
  CameraMount mount;
  mount.x_m = 0.1;
  mount.z_m = 0.45;
  DepthFrame frame;
  renderer.RenderNoiseless(scene, {0, 0, 0}, mount, 0.0, &frame);
  const CameraIntrinsics k = frame.intrinsics;
  const int u = 320;
  int table_rows = 0;
  for (int v = 0; v < frame.height; ++v) {
    const double yn = (v - k.cy_px) / k.fy_px;
    const double z = 0.45 - yn * 1.1;
    if (z > 0.705 && z < 0.745) {
      EXPECT_EQ(frame.data[v * frame.width + u], 1100) << "row " << v;
      ++table_rows;
    }
  }
  EXPECT_GT(table_rows, 5);
}

// ---- Depth renderer: geometry --------------------------------------------------------------------

// A wall across the view 2 m ahead of a level camera at 0.5 m: every wall pixel reads 2000 mm (depth
// along the optical axis, not ray length); floor rows read h/yn where that is nearer than the wall.
TEST(DepthRenderer, WallTwoMetresAheadAndFloor) {
  Scene scene;
  scene.AddWall({2.0, -10}, {2.0, 10}, 2.5);
  CameraMount mount;
  mount.z_m = 0.5;
  DepthRenderer renderer(KinectModel{}, 1);
  DepthFrame f;
  renderer.RenderNoiseless(scene, {0, 0, 0}, mount, 1.25, &f);
  ASSERT_EQ(f.width, 640);
  ASSERT_EQ(f.height, 480);
  EXPECT_EQ(f.stamp_s, 1.25);
  EXPECT_EQ(f.metres_per_unit, 0.001);
  const CameraIntrinsics k = f.intrinsics;
  EXPECT_NEAR(k.fx_px, 320.0 / std::tan(28.5 * kDeg), 1e-9);
  EXPECT_NEAR(k.fy_px, 240.0 / std::tan(21.5 * kDeg), 1e-9);
  int wall = 0, floor = 0;
  for (int v = 0; v < f.height; ++v) {
    const double yn = (v - k.cy_px) / k.fy_px;
    const double floor_depth = yn > 0 ? 0.5 / yn : 1e9;
    for (int u = 0; u < f.width; u += 7) {
      const std::uint16_t d = f.data[v * f.width + u];
      if (floor_depth < 2.0 - 1e-6) {
        EXPECT_EQ(d, static_cast<std::uint16_t>(std::floor(floor_depth * 1000 + 0.5))) << u << "," << v;
        ++floor;
      } else if (floor_depth > 2.0 + 1e-6) {
        EXPECT_EQ(d, 2000) << u << "," << v;
        ++wall;
      }
    }
  }
  EXPECT_GT(wall, 1000);
  EXPECT_GT(floor, 100);
}

// With the camera tilted down 15°, floor pixels read h / (sin θ + yn·cos θ).
TEST(DepthRenderer, TiltedFloorMatchesGeometry) {
  Scene empty;
  CameraMount mount;
  mount.z_m = 0.45;
  mount.pitch_down_rad = 15 * kDeg;
  DepthRenderer renderer(KinectModel{}, 1);
  DepthFrame f;
  renderer.RenderNoiseless(empty, {1, 2, 0.7}, mount, 0.0, &f);
  const CameraIntrinsics k = f.intrinsics;
  int checked = 0;
  for (int v = 0; v < f.height; v += 3) {
    const double yn = (v - k.cy_px) / k.fy_px;
    const double denom = std::sin(15 * kDeg) + yn * std::cos(15 * kDeg);
    const double depth = denom > 0 ? 0.45 / denom : 0.0;
    const bool valid = depth >= 0.5 && depth <= 4.5;
    for (int u = 0; u < f.width; u += 11) {
      const std::uint16_t expect = valid ? static_cast<std::uint16_t>(std::floor(depth * 1000 + 0.5)) : 0;
      EXPECT_EQ(f.data[v * f.width + u], expect) << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST(DepthRenderer, InvalidOutsideRange) {
  CameraMount mount;
  mount.z_m = 3.0;  // high camera, level: the floor is far away in the upper half anyway
  DepthRenderer renderer(KinectModel{}, 1);
  DepthFrame f;
  for (const double distance : {0.4, 4.7}) {
    Scene scene;
    scene.AddWall({distance, -20}, {distance, 20}, 10.0);
    renderer.RenderNoiseless(scene, {0, 0, 0}, mount, 0.0, &f);
    for (std::uint16_t d : f.data) ASSERT_EQ(d, 0) << "wall at " << distance;
  }
  Scene scene;
  scene.AddWall({4.4, -20}, {4.4, 20}, 10.0);
  renderer.RenderNoiseless(scene, {0, 0, 0}, mount, 0.0, &f);
  EXPECT_EQ(f.data[240 * 640 + 320], 4400);
}

// ---- Depth renderer: exactness against a per-pixel reference -----------------------------------

int CountDifferences(const DepthFrame& a, const DepthFrame& b, int* max_abs_mm) {
  int count = 0;
  *max_abs_mm = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    const int d = std::abs(int{a.data[i]} - int{b.data[i]});
    if (d > 0) ++count;
    *max_abs_mm = std::max(*max_abs_mm, d);
  }
  return count;
}

TEST(DepthRenderer, MatchesPerPixelReferenceOnBusyScenes) {
  SetupHSnapshot h = BuildSetupHSnapshot();
  struct View {
    Pose2D pose;
    CameraMount mount;
  };
  CameraMount tilted = PaperKinectMount();
  CameraMount steep = tilted;
  steep.pitch_down_rad = 30 * kDeg;
  steep.yaw_rad = 12 * kDeg;
  CameraMount high = tilted;
  high.z_m = 1.2;  // above the table tops and robots: sees their top faces
  high.pitch_down_rad = 25 * kDeg;
  CameraMount up = tilted;
  up.pitch_down_rad = -8 * kDeg;
  CameraMount down = tilted;  // so steep that the lowest rows look backwards: no azimuth culling
  down.z_m = 1.0;
  down.pitch_down_rad = 75 * kDeg;
  const std::vector<View> views = {
      {h.follower_pose, tilted}, {h.follower_pose, steep}, {h.follower_pose, high},
      {h.follower_pose, up},     {{4.2, 2.2, 0.8}, tilted}, {{6.0, 4.0, -2.5}, high},
      {{2.4, 4.0, -0.3}, steep},  {{2.6, 2.6, 2.0}, high},   {{3.3, 2.5, 0.4}, down}};
  for (const KinectModel& model : {KinectModel{}, KinectQvgaModel()}) {
    DepthRenderer renderer(model, 3);
    for (const View& view : views) {
      DepthFrame fast, reference;
      renderer.RenderNoiseless(h.scene, view.pose, view.mount, 0.0, &fast);
      RenderPerPixelReference(h.scene, model, view.pose, view.mount, 0.0, &reference);
      int max_abs = 0;
      const int differing = CountDifferences(fast, reference, &max_abs);
      EXPECT_EQ(differing, 0) << "view at " << view.pose.x_m << "," << view.pose.y_m;
      EXPECT_LT(max_abs, 1) << "mm";
      const auto valid = std::count_if(fast.data.begin(), fast.data.end(), [](auto d) { return d > 0; });
      EXPECT_GT(valid, static_cast<long>(fast.data.size() / 4));
    }
  }
}

// Random viewpoints all over the home (any heading, camera 0.1–1.7 m high, pitch −29°…+74°, yaw
// offsets), with an extra rotated, floating box: the fast renderer equals the reference everywhere.
TEST(DepthRenderer, MatchesPerPixelReferenceFromRandomViewpoints) {
  SetupHSnapshot h = BuildSetupHSnapshot();
  BoxSpec box;
  box.centre_m = {7.5, 3.2};
  box.length_m = 0.8;
  box.width_m = 0.4;
  box.yaw_rad = 0.5;
  box.z_min_m = 0.2;
  box.z_max_m = 0.9;
  h.scene.AddBox(box);
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const KinectModel model = KinectQvgaModel();
  DepthRenderer renderer(model, 1);
  for (int i = 0; i < 24; ++i) {
    const Pose2D pose{0.3 + 9.4 * unit(rng), 0.3 + 5.4 * unit(rng), -kPi + 2 * kPi * unit(rng)};
    CameraMount mount;
    mount.x_m = 0.1;
    mount.z_m = 0.1 + 1.6 * unit(rng);
    mount.yaw_rad = -0.5 + unit(rng);
    mount.pitch_down_rad = -0.5 + 1.8 * unit(rng);
    DepthFrame fast, reference;
    renderer.RenderNoiseless(h.scene, pose, mount, 0.0, &fast);
    RenderPerPixelReference(h.scene, model, pose, mount, 0.0, &reference);
    int max_abs = 0;
    EXPECT_EQ(CountDifferences(fast, reference, &max_abs), 0) << "view " << i;
    EXPECT_LT(max_abs, 1);
  }
}

// The AVX2 and AVX-512 kernels (used when the CPU has them) and the SSE2/scalar ones render
// byte-identical frames, noisy and noiseless, at both resolutions, from setup h's follower and
// random viewpoints (tilted, level, looking up and steeply down), frame after frame of the same
// noise sequence.
TEST(DepthRenderer, WideKernelsRenderTheSameFramesAsTheBaselineKernels) {
  using Kernels = DepthRenderer::Kernels;
  SetupHSnapshot h = BuildSetupHSnapshot();
  for (const KinectModel& model : {KinectModel{}, KinectQvgaModel()}) {
    DepthRenderer baseline(model, 5);
    baseline.set_kernels(Kernels::kBaseline);
    EXPECT_EQ(baseline.kernels(), Kernels::kBaseline);
    for (const Kernels wider : {Kernels::kAvx2, Kernels::kAvx512}) {
      DepthRenderer wide(model, 5);
      wide.set_kernels(wider);
      if (wide.kernels() != wider) {
        std::printf("kernel set %d not on this CPU: not compared\n", static_cast<int>(wider));
        continue;
      }
      DepthRenderer reference(model, 5);
      reference.set_kernels(Kernels::kBaseline);
      std::mt19937_64 rng(20261213);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      for (int i = 0; i < 16; ++i) {
        Pose2D pose = h.follower_pose;
        CameraMount mount = PaperKinectMount();
        if (i > 0) {
          pose = {0.3 + 9.4 * unit(rng), 0.3 + 5.4 * unit(rng), -kPi + 2 * kPi * unit(rng)};
          mount.z_m = 0.1 + 1.6 * unit(rng);
          mount.yaw_rad = -0.5 + unit(rng);
          mount.pitch_down_rad = -0.5 + 1.8 * unit(rng);
        }
        DepthFrame a, b;
        wide.Render(h.scene, pose, mount, 0.0, &a);
        reference.Render(h.scene, pose, mount, 0.0, &b);
        EXPECT_TRUE(a.data == b.data) << "noisy, set " << static_cast<int>(wider) << ", view " << i;
        wide.RenderNoiseless(h.scene, pose, mount, 0.0, &a);
        reference.RenderNoiseless(h.scene, pose, mount, 0.0, &b);
        EXPECT_TRUE(a.data == b.data) << "noiseless, set " << static_cast<int>(wider) << ", view " << i;
      }
    }
  }
}

// A pixel subset renders its pixels exactly as a full frame does (noise keyed by the pixel), with
// every kernel set, and 0 everywhere else: random views of the setup-h snapshot, the perception's
// footprint (rows and columns around every 8th) and random sparse subsets.
TEST(DepthRenderer, APixelSubsetRendersThosePixelsExactlyAndZeroElsewhere) {
  using Kernels = DepthRenderer::Kernels;
  SetupHSnapshot h = BuildSetupHSnapshot();
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const KinectModel& model : {KinectModel{}, KinectQvgaModel()}) {
    auto random_subset = [&](double share) {
      DepthRenderer::PixelSubset subset;
      for (int v = 0; v < model.height; ++v)
        if (unit(rng) < share) subset.rows.push_back(v);
      for (int u = 0; u < model.width; ++u)
        if (unit(rng) < share) subset.columns.push_back(u);
      if (subset.rows.empty()) subset.rows.push_back(model.height - 1);
      if (subset.columns.empty()) subset.columns.push_back(0);
      return subset;
    };
    // As perception reads a frame: every 8th (or 4th) pixel and its four neighbours.
    DepthRenderer::PixelSubset grid;
    const int stride = model.width / 80;
    for (int v = stride / 2; v <= model.height - 2; v += stride) {
      grid.rows.push_back(v);
      grid.thin_rows.push_back(v - 1);
      grid.thin_rows.push_back(v + 1);
    }
    for (int u = stride / 2; u <= model.width - 2; u += stride) {
      for (int k = u - 1; k <= u + 1; ++k) grid.columns.push_back(k);
      grid.thin_columns.push_back(u);
    }
    DepthRenderer::PixelSubset overlapping = random_subset(0.3);  // a thin block over the first
    overlapping.thin_rows = random_subset(0.2).rows;
    overlapping.thin_columns = random_subset(0.7).columns;
    const std::vector<DepthRenderer::PixelSubset> subsets = {grid, random_subset(0.1), overlapping,
                                                             random_subset(0.5), random_subset(0.02)};
    for (const Kernels kernels : {Kernels::kBaseline, Kernels::kAvx2, Kernels::kAvx512}) {
      DepthRenderer full(model, 9), part(model, 9);
      full.set_kernels(kernels);
      part.set_kernels(kernels);
      if (part.kernels() != kernels) {
        std::printf("kernel set %d not on this CPU: not compared\n", static_cast<int>(kernels));
        continue;
      }
      for (int i = 0; i < 8; ++i) {
        Pose2D pose = h.follower_pose;
        CameraMount mount = PaperKinectMount();
        if (i > 0) {
          pose = {0.3 + 9.4 * unit(rng), 0.3 + 5.4 * unit(rng), -kPi + 2 * kPi * unit(rng)};
          mount.z_m = 0.1 + 1.6 * unit(rng);
          mount.pitch_down_rad = -0.5 + 1.8 * unit(rng);
        }
        const DepthRenderer::PixelSubset& subset = subsets[static_cast<std::size_t>(i) % subsets.size()];
        part.set_pixel_subset(subset);
        std::vector<std::uint8_t> in_subset(static_cast<std::size_t>(model.width * model.height));
        auto mark = [&](const std::vector<int>& rows, const std::vector<int>& columns) {
          for (const int v : rows)
            for (const int u : columns) in_subset[static_cast<std::size_t>(v * model.width + u)] = 1;
        };
        mark(subset.rows, subset.columns);
        mark(subset.thin_rows, subset.thin_columns);
        for (const bool noisy : {true, false}) {
          DepthFrame a, b;
          // A reused buffer's stale values must go (and a new one is zero-filled).
          if (noisy) b.data.assign(static_cast<std::size_t>(model.width * model.height), 777);
          if (noisy) {
            full.Render(h.scene, pose, mount, 0.0, &a);
            part.Render(h.scene, pose, mount, 0.0, &b);
          } else {
            full.RenderNoiseless(h.scene, pose, mount, 0.0, &a);
            part.RenderNoiseless(h.scene, pose, mount, 0.0, &b);
          }
          int wrong = 0, nonzero_outside = 0, valid_inside = 0;
          for (int v = 0; v < model.height; ++v)
            for (int u = 0; u < model.width; ++u) {
              const std::size_t k = static_cast<std::size_t>(v * model.width + u);
              if (in_subset[k]) {
                wrong += a.data[k] != b.data[k];
                valid_inside += b.data[k] != 0;
              } else {
                nonzero_outside += b.data[k] != 0;
              }
            }
          EXPECT_EQ(wrong, 0) << "set " << static_cast<int>(kernels) << ", view " << i << (noisy ? ", noisy" : "");
          EXPECT_EQ(nonzero_outside, 0) << "set " << static_cast<int>(kernels) << ", view " << i;
          if (i == 0) {
            EXPECT_GT(valid_inside, 100) << "the snapshot view sees something";
          }
        }
      }
    }
  }
}

TEST(DepthRenderer, RejectsAPixelSubsetThatDoesNotFitTheImage) {
  DepthRenderer renderer(KinectModel{}, 1);
  auto rejects = [&](std::vector<int> rows, std::vector<int> columns, const char* expected,
                     std::vector<int> thin_rows = {}, std::vector<int> thin_columns = {}) {
    try {
      renderer.set_pixel_subset(DepthRenderer::PixelSubset{std::move(rows), std::move(columns), std::move(thin_rows),
                                                           std::move(thin_columns)});
      ADD_FAILURE() << "accepted; expected an error naming " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  rejects({}, {1}, "no rows");
  rejects({1}, {}, "no columns");
  rejects({1, 480}, {1}, "rows");
  rejects({-1}, {1}, "rows");
  rejects({1}, {3, 2}, "columns");
  rejects({1}, {2, 2}, "columns");
  rejects({1}, {640}, "columns");
  rejects({1}, {1}, "thin_rows", {480}, {1});
  rejects({1}, {1}, "thin_columns", {2}, {5, 4});
  rejects({1}, {1}, "both", {2}, {});
  EXPECT_FALSE(renderer.pixel_subset().has_value()) << "a rejected subset is not kept";
  renderer.set_pixel_subset(DepthRenderer::PixelSubset{{0, 479}, {0, 639}, {}, {}});
  EXPECT_TRUE(renderer.pixel_subset().has_value());
  renderer.set_pixel_subset(std::nullopt);
  EXPECT_FALSE(renderer.pixel_subset().has_value());
}

// The busy view really contains every kind of body (so the comparison above means something).
TEST(DepthRenderer, SetupHViewSeesTablesPeopleAndRobots) {
  SetupHSnapshot h = BuildSetupHSnapshot();
  const CameraMount mount = PaperKinectMount();
  DepthRenderer renderer(KinectModel{}, 3);
  DepthFrame with, without;
  renderer.RenderNoiseless(h.scene, h.follower_pose, mount, 0.0, &with);
  // Remove people and robots by moving them far away, and compare.
  Scene empty_of_movers = h.scene;
  for (int id : {h.person_body_id, h.leader_body_id, h.passer_by_body_ids[0]}) {
    empty_of_movers.SetCylinderState(id, {50.0, 50.0});
  }
  renderer.RenderNoiseless(empty_of_movers, h.follower_pose, mount, 0.0, &without);
  int changed = 0;
  for (std::size_t i = 0; i < with.data.size(); ++i) changed += with.data[i] != without.data[i];
  EXPECT_GT(changed, 20000);
  // The leader robot straight ahead (1 m, radius 0.2) occupies the centre-bottom: depth ≈ 0.8–1.0 m
  // minus the camera offset.
  const std::uint16_t centre_low = with.data[300 * 640 + 320];
  EXPECT_GT(centre_low, 600);
  EXPECT_LT(centre_low, 1000);
}

// The example scenes are what the paper-setups.md text says, and the snapshot's movers stand free.
TEST(ExampleScenes, HomeWallsDoorwayAndSetupHSnapshot) {
  const SceneDescription home = PaperHomeDescription();
  ASSERT_EQ(home.walls.size(), 6u);
  const Scene walls(home);
  // Through the doorway (x = 5, y = 3) a ray crosses to the far wall; at y = 1 it meets x = 5.
  EXPECT_NEAR(walls.CastRay({1, 3}, {1, 0}, 1.0, 20).range_m, 9.0, 1e-12);
  EXPECT_NEAR(walls.CastRay({1, 1}, {1, 0}, 1.0, 20).range_m, 4.0, 1e-12);
  // A person (r 0.25) fits through the 1.2 m doorway with 0.35 m to spare on each side.
  EXPECT_NEAR(Clearance(walls, {{5, 3}, 0.25, 0, 1.7}).clearance_m, 0.35, 1e-12);
  const SetupHSnapshot h = BuildSetupHSnapshot();
  EXPECT_EQ(SetupHDescription().tables.size(), 5u);
  for (int id : {h.person_body_id, h.leader_body_id, h.follower_body_id, h.passer_by_body_ids[0],
                 h.passer_by_body_ids[1], h.passer_by_body_ids[2]}) {
    const Primitive& body = h.scene.Cylinder(id);
    EXPECT_FALSE(InCollision(h.scene, {body.a, body.radius_m, body.z_min_m, body.z_max_m, id}))
        << BodyKindName(body.kind) << " " << id;
  }
}

// ---- Noise, dropouts, determinism ----------------------------------------------------------------

TEST(DepthRenderer, NoiseStatisticsMatchQuadraticModel) {
  KinectModel model;
  CameraMount mount;
  mount.z_m = 1.5;
  for (const double distance : {1.0, 2.0, 3.5}) {
    Scene scene;
    scene.AddWall({distance, -20}, {distance, 20}, 10.0);
    DepthRenderer renderer(model, 42);
    DepthFrame clean, noisy;
    renderer.RenderNoiseless(scene, {0, 0, 0}, mount, 0.0, &clean);
    renderer.Render(scene, {0, 0, 0}, mount, 0.0, &noisy);
    double sum = 0, sum2 = 0, sum4 = 0;
    int n = 0, dropped = 0, valid_clean = 0;
    for (std::size_t i = 0; i < clean.data.size(); ++i) {
      if (clean.data[i] != static_cast<std::uint16_t>(distance * 1000)) continue;  // wall pixels only
      ++valid_clean;
      if (noisy.data[i] == 0) {
        ++dropped;
        continue;
      }
      const double e = double(noisy.data[i]) - double(clean.data[i]);
      sum += e;
      sum2 += e * e;
      sum4 += e * e * e * e;
      ++n;
    }
    ASSERT_GT(n, 100000);
    const double sigma_mm = 1000 * model.noise_at_1m_m * distance * distance;
    // Rounding to whole millimetres adds 1/12 mm² (Sheppard).
    const double expected_std = std::sqrt(sigma_mm * sigma_mm + 1.0 / 12.0);
    const double mean = sum / n, std_dev = std::sqrt(sum2 / n - mean * mean);
    // Sampling error of a Gaussian's standard deviation: σ/√(2n); allow 5 of them.
    EXPECT_NEAR(std_dev, expected_std, 5 * expected_std / std::sqrt(2.0 * n)) << "at " << distance << " m";
    EXPECT_NEAR(mean, 0.0, 5 * expected_std / std::sqrt(double(n)));
    // Gaussian shape: kurtosis 3 (sampling error √(24/n) ≈ 0.01; the ±3.7σ table cut lowers it
    // slightly).
    const double kurtosis = (sum4 / n) / (std_dev * std_dev * std_dev * std_dev);
    EXPECT_NEAR(kurtosis, 3.0, 0.1) << "at " << distance << " m";
    const double p = model.speckle_dropout_probability;
    const double dropout = double(dropped) / valid_clean;
    EXPECT_NEAR(dropout, p, 5 * std::sqrt(p * (1 - p) / valid_clean));
  }
}

TEST(DepthRenderer, SameSeedSameFramesDifferentSeedDifferent) {
  SetupHSnapshot h = BuildSetupHSnapshot();
  const CameraMount mount = PaperKinectMount();
  DepthRenderer a(KinectModel{}, 99), b(KinectModel{}, 99), c(KinectModel{}, 100);
  DepthFrame fa, fb, fc;
  for (int frame = 0; frame < 3; ++frame) {
    a.Render(h.scene, h.follower_pose, mount, frame / 30.0, &fa);
    b.Render(h.scene, h.follower_pose, mount, frame / 30.0, &fb);
    c.Render(h.scene, h.follower_pose, mount, frame / 30.0, &fc);
    EXPECT_EQ(fa.data, fb.data) << "frame " << frame;
    EXPECT_NE(fa.data, fc.data) << "frame " << frame;
  }
  // Consecutive frames of one renderer differ (fresh noise per frame).
  DepthFrame next;
  a.Render(h.scene, h.follower_pose, mount, 0.1, &next);
  EXPECT_NE(next.data, fa.data);
}

TEST(DepthRenderer, RejectsInvalidModel) {
  KinectModel m;
  m.min_range_m = 5.0;
  EXPECT_THROW(DepthRenderer(m, 1), std::invalid_argument);
  m = KinectModel{};
  m.speckle_dropout_probability = 1.5;
  EXPECT_THROW(DepthRenderer(m, 1), std::invalid_argument);
  DepthRenderer renderer(KinectModel{}, 1);
  DepthFrame f;
  EXPECT_THROW(renderer.Render(Scene{}, {std::nan(""), 0, 0}, CameraMount{}, 0.0, &f),
               std::invalid_argument);
}

// ---- Pedestrians -----------------------------------------------------------------------------

TEST(PathWalker, WalksAtSpeedTurnsSmoothlyAndArrives) {
  PathWalkerParams params;
  params.speed_mps = 0.5;
  params.max_turn_rate_radps = 1.5;
  // An L-shaped path: 3 m along x, then 2 m along y.
  PathWalker walker({{0, 0}, {3, 0}, {3, 2}}, params);
  const double dt = 0.01;
  double max_turn = 0.0, heading = walker.pose().heading_rad;
  bool straight_speed_checked = false;
  for (int i = 0; i < 3000 && !walker.arrived(); ++i) {
    const Vec2 before = walker.position_m();
    walker.Step(dt);
    const double step = Norm(walker.position_m() - before);
    if (walker.position_m().x < 2.5) {  // on the straight first leg
      EXPECT_NEAR(step, 0.5 * dt, 1e-12);
      straight_speed_checked = true;
    }
    max_turn = std::max(max_turn, std::abs(WrapAngle(walker.pose().heading_rad - heading)));
    heading = walker.pose().heading_rad;
  }
  EXPECT_TRUE(straight_speed_checked);
  EXPECT_TRUE(walker.arrived());
  EXPECT_NEAR(walker.position_m().x, 3.0, 0.05);
  EXPECT_NEAR(walker.position_m().y, 2.0, 0.011);
  EXPECT_LE(max_turn, 1.5 * dt + 1e-12);  // no heading jump
  EXPECT_NEAR(walker.pose().heading_rad, kPi / 2, 0.05);
  walker.Step(dt);
  EXPECT_EQ(walker.speed_mps(), 0.0);
}

TEST(PathWalker, LoopsAroundARectangle) {
  PathWalkerParams params;
  params.loop = true;
  PathWalker walker({{1, 1}, {4, 1}, {4, 5}, {1, 5}}, params);
  double travelled = 0;
  for (int i = 0; i < 60000; ++i) {
    const Vec2 before = walker.position_m();
    walker.Step(0.01);
    travelled += Norm(walker.position_m() - before);
  }
  EXPECT_FALSE(walker.arrived());
  // 600 s at ≤ 0.5 m/s, slowing only into the corners: most of 300 m.
  EXPECT_GT(travelled, 250.0);
  EXPECT_LE(travelled, 300.0 + 1e-9);
  EXPECT_GT(walker.position_m().x, 0.7);
  EXPECT_LT(walker.position_m().x, 4.3);
}

TEST(RandomWalk, WaypointsReachableAndWalkCollisionFree) {
  const Scene scene(SetupHDescription());
  RandomWalkParams plan;
  plan.region_min_m = {0.3, 0.3};
  plan.region_max_m = {9.7, 5.7};
  plan.via_points_m = {kPaperDoorwayCentre};
  RandomWalkPlanner planner(plan, 2024);
  const Vec2 start{2.0, 3.0};
  const std::vector<Vec2> waypoints = planner.Waypoints(scene, start, 40);
  ASSERT_EQ(waypoints.size(), 40u);
  int room2 = 0;
  Vec2 from = start;
  for (const Vec2& w : waypoints) {
    room2 += w.x > 5.0;
    // The disc (plus margin) at the waypoint touches nothing, low tables included.
    BodyDisc disc{w, plan.person_radius_m + plan.margin_m, 0.0, 1.7};
    EXPECT_FALSE(InCollision(scene, disc));
    // Along the segment, every 1 cm: clear of walls and of anything taller than 0.3 m (heights
    // (0.3, 1.7] ignore the low tables, which the person steps over).
    const double length = Norm(w - from);
    ASSERT_GT(length, 0.0);
    for (double s = 0; s <= length; s += 0.01) {
      const Vec2 p = from + (s / length) * (w - from);
      BodyDisc body{p, plan.person_radius_m, 0.3, 1.7};
      ASSERT_GE(Clearance(scene, body).clearance_m, plan.margin_m - 1e-9) << "segment to " << w.x << "," << w.y;
    }
    from = w;
  }
  EXPECT_GT(room2, 3);   // it really goes through the doorway
  EXPECT_LT(room2, 37);

  // The walked path (smooth turns) stays collision-free for 120 s; the same seed repeats it.
  PathWalkerParams walk;
  RandomWalker a(scene, start, walk, plan, 7), b(scene, start, walk, plan, 7), c(scene, start, walk, plan, 8);
  double min_clearance = 1e9;
  for (int i = 0; i < 12000; ++i) {
    a.Step(scene, 0.01);
    b.Step(scene, 0.01);
    c.Step(scene, 0.01);
    BodyDisc body{a.walker().position_m(), plan.person_radius_m, 0.3, 1.7};
    min_clearance = std::min(min_clearance, Clearance(scene, body).clearance_m);
  }
  EXPECT_GT(min_clearance, 0.0);
  EXPECT_EQ(a.walker().position_m().x, b.walker().position_m().x);
  EXPECT_EQ(a.walker().position_m().y, b.walker().position_m().y);
  EXPECT_NE(a.walker().position_m().x, c.walker().position_m().x);
}

// The rehabilitee keeps clear of her escort (RobotAvoidanceParams). Clearance body to body.
double RobotClearance(const Scene& scene, const PathWalker& walker) {
  double clearance = 1e9;
  for (const Primitive& q : scene.primitives()) {
    if (q.kind != BodyKind::kRobot) continue;
    clearance = std::min(clearance, Norm(q.a - walker.position_m()) - q.radius_m -
                                        walker.params().body_radius_m);
  }
  return clearance;
}

TEST(PathWalker, AttentiveWalksRoundARobotOnHerPathInattentiveWalksIntoIt) {
  Scene scene;
  scene.AddCylinder(BodyKind::kRobot, {3, 0.05}, 0.2, 0.4);  // standing on her straight path
  PathWalkerParams params;
  PathWalker attentive({{0, 0}, {6, 0}}, params);
  double min_attentive = 1e9, max_off_path = 0.0;
  for (int i = 0; i < 3000 && !attentive.arrived(); ++i) {
    attentive.Step(0.01, &scene);
    min_attentive = std::min(min_attentive, RobotClearance(scene, attentive));
    max_off_path = std::max(max_off_path, std::abs(attentive.position_m().y));
  }
  EXPECT_TRUE(attentive.arrived());
  EXPECT_GE(min_attentive, params.robots.clearance_m - 1e-3);  // the comfortable clearance, kept
  EXPECT_GT(max_off_path, 0.8);                                 // she went round, not through
  EXPECT_EQ(attentive.held_total_s(), 0.0);

  params.robots.enabled = false;
  PathWalker inattentive({{0, 0}, {6, 0}}, params);
  double min_inattentive = 1e9;
  for (int i = 0; i < 3000 && !inattentive.arrived(); ++i) {
    inattentive.Step(0.01, &scene);
    min_inattentive = std::min(min_inattentive, RobotClearance(scene, inattentive));
  }
  EXPECT_TRUE(inattentive.arrived());
  EXPECT_LT(min_inattentive, -0.3);  // straight through the robot
  // ... exactly as a walker stepped without a scene (the walk before robot avoidance existed).
  PathWalker blind({{0, 0}, {6, 0}}, params), no_scene({{0, 0}, {6, 0}}, params);
  for (int i = 0; i < 1500; ++i) {
    blind.Step(0.01, &scene);
    no_scene.Step(0.01);
    ASSERT_EQ(blind.position_m().x, no_scene.position_m().x) << "step " << i;
    ASSERT_EQ(blind.pose().heading_rad, no_scene.pose().heading_rad) << "step " << i;
  }
}

// Stepping round robots can leave her where the straight way to her waypoint crosses a table she
// cannot step over (g_family seed 13: through a dining table, 0.13 m deep with her centre). Here
// she starts so: her waypoint lies straight across a dining table. Attentive, she walks round it,
// keeping her margin; as a walker without a scene she would walk through.
TEST(PathWalker, AttentiveSheWalksRoundATableAcrossTheWayToHerWaypoint) {
  Scene scene;
  TableSpec table;
  table.centre_m = {2.0, 0.0};
  table.yaw_rad = std::numbers::pi / 2;  // x 1.7-2.3, y -0.6-0.6
  scene.AddTable(table);
  PathWalkerParams params;
  auto walk = [&](bool with_scene) {
    PathWalker walker({{0.0, 0.3}, {4.0, 0.3}}, params);
    double min_clearance = 1e9;
    for (int i = 0; i < 4000 && !walker.arrived(); ++i) {
      walker.Step(0.01, with_scene ? &scene : nullptr);
      const BodyDisc body{walker.position_m(), params.body_radius_m, 0.3, 1.7};
      min_clearance = std::min(min_clearance, Clearance(scene, body).clearance_m);
    }
    EXPECT_TRUE(walker.arrived());
    return min_clearance;
  };
  const double attentive = walk(true), blind = walk(false);
  std::printf("her clearance to the table: attentive %.3f m, without a scene %.3f m\n", attentive, blind);
  EXPECT_GE(attentive, params.robots.wall_margin_m - 0.02);
  EXPECT_LT(blind, -0.3);
}

// In a corner nothing may be clear a full look-ahead away (f_family seed 61, 54.5 s: robots had
// led her along the north wall past a dining table; every heading within ±100° of her waypoint's
// came within her margin of the wall or the table 1 m out, and the fallback, her waypoint's
// straight way, took her 0.40 m into the table). She looks nearer before giving up, and gets
// round the table's end. Both parts of the fix count: without the nearer looks she goes 0.40 m in;
// without the rounding tolerance (a way along the table's end, keeping her distance to a leg
// exactly, read as approaching it), 0.18 m.
TEST(PathWalker, CorneredBetweenAWallAndATableSheStillWalksRoundTheTable) {
  Scene scene;
  scene.AddWall({0.0, 6.0}, {10.0, 6.0}, 2.5);  // north
  scene.AddWall({0.0, 0.0}, {0.0, 6.0}, 2.5);   // west
  scene.AddTable(DiningTable({1.436, 4.787}));  // x 0.84-2.04, y 4.49-5.09
  PathWalkerParams params;
  PathWalker walker({{2.3, 5.55}, {1.396, 5.533}, {0.59, 4.01}}, params);
  double min_clearance = 1e9;
  for (int i = 0; i < 3000 && !walker.arrived(); ++i) {
    walker.Step(0.01, &scene);
    const BodyDisc body{walker.position_m(), params.body_radius_m, 0.3, 1.7};
    min_clearance = std::min(min_clearance, Clearance(scene, body).clearance_m);
  }
  std::printf("her clearance to the wall and the table: %.3f m, arrived %d at (%.2f, %.2f)\n", min_clearance,
              walker.arrived(), walker.position_m().x, walker.position_m().y);
  EXPECT_TRUE(walker.arrived());
  EXPECT_GE(min_clearance, 0.0);
}

TEST(PathWalker, FarFromRobotsAttentiveWalksExactlyAsWithoutAScene) {
  Scene scene(PaperHomeDescription());
  scene.AddCylinder(BodyKind::kRobot, {9, 5}, 0.2, 0.4);  // far from the path
  PathWalkerParams params;
  PathWalker with_scene({{1, 1}, {4, 1}, {4, 5}}, params), without({{1, 1}, {4, 1}, {4, 5}}, params);
  for (int i = 0; i < 3000; ++i) {
    with_scene.Step(0.01, &scene);
    without.Step(0.01);
    ASSERT_EQ(with_scene.position_m().x, without.position_m().x) << "step " << i;
    ASSERT_EQ(with_scene.position_m().y, without.position_m().y) << "step " << i;
  }
}

TEST(PathWalker, BoxedInSheKeepsClearThenSqueezesPastAfterHerPatience) {
  // A corridor 1.1 m wide (walls at y = ±0.55) with a robot in its middle: no way round at
  // either clearance. She stands (short of the robot) until patience_s of being held up, then
  // walks on regardless. (By default her patience never ends.)
  Scene scene;
  scene.AddWall({-5, -0.55}, {15, -0.55}, 2.5);
  scene.AddWall({-5, 0.55}, {15, 0.55}, 2.5);
  scene.AddCylinder(BodyKind::kRobot, {3, 0}, 0.2, 0.4);
  PathWalkerParams params;
  EXPECT_EQ(params.robots.patience_s, std::numeric_limits<double>::infinity());
  params.robots.patience_s = 4.0;
  PathWalker walker({{0, 0}, {6, 0}}, params);
  double min_before_squeezing = 1e9, max_x_before_squeezing = 0.0;
  bool squeezed = false;
  int steps = 0;
  for (; steps < 6000 && !walker.arrived(); ++steps) {
    walker.Step(0.01, &scene);
    squeezed = squeezed || walker.held_s() > params.robots.patience_s;
    if (!squeezed) {
      min_before_squeezing = std::min(min_before_squeezing, RobotClearance(scene, walker));
      max_x_before_squeezing = std::max(max_x_before_squeezing, walker.position_m().x);
    }
  }
  EXPECT_TRUE(squeezed);
  EXPECT_GE(min_before_squeezing, params.robots.min_clearance_m - 1e-3);
  // She stopped where no direction was free any more: 1 m of look-ahead short of min clearance.
  EXPECT_LT(max_x_before_squeezing, 3.0 - 0.45 - params.robots.min_clearance_m + 1e-3);
  EXPECT_GT(max_x_before_squeezing, 3.0 - 0.45 - params.robots.min_clearance_m - 1.1);
  EXPECT_GE(walker.held_total_s(), params.robots.patience_s);
  EXPECT_TRUE(walker.arrived());  // squeezed past (through the robot: it would have to move)
  EXPECT_LT(steps * 0.01, 30.0);
}

TEST(PathWalker, InsideHerMinimumClearanceSheEdgesPastAStoppedRobot) {
  // A robot stopped 0.31 m from her (inside min_clearance_m: she may only move away from it) on
  // the left of her way, a wall 0.75 m to her right: every metre-long way aside comes within the
  // wall margin. Half a metre at the edge clearance (0.30 m, the escort's target) gets her past.
  Scene scene;
  scene.AddWall({-5, -0.75}, {15, -0.75}, 2.5);
  scene.AddCylinder(BodyKind::kRobot, {0.38, 0.658}, 0.2, 0.4);
  PathWalkerParams params;
  PathWalker walker({{0, 0}, {3, 0}}, params);
  const double start = RobotClearance(scene, walker);
  ASSERT_GT(start, params.robots.edge_clearance_m);
  ASSERT_LT(start, params.robots.min_clearance_m);
  double min_clearance = start, min_wall_clearance = 1e9;
  for (int i = 0; i < 2000 && !walker.arrived(); ++i) {
    walker.Step(0.01, &scene);
    min_clearance = std::min(min_clearance, RobotClearance(scene, walker));
    min_wall_clearance = std::min(min_wall_clearance, walker.position_m().y + 0.75 - params.body_radius_m);
  }
  EXPECT_TRUE(walker.arrived());
  EXPECT_GE(min_clearance, params.robots.edge_clearance_m - 1e-3);
  EXPECT_GT(min_wall_clearance, 0.05);

  // Without the edge tier (its clearance and look-ahead those of the tier before) she stands and
  // waits for the robot.
  params.robots.edge_clearance_m = params.robots.min_clearance_m;
  params.robots.edge_look_ahead_m = params.robots.look_ahead_m;
  PathWalker waiting({{0, 0}, {3, 0}}, params);
  for (int i = 0; i < 2000; ++i) waiting.Step(0.01, &scene);
  EXPECT_FALSE(waiting.arrived());
  EXPECT_LT(Norm(waiting.position_m()), 0.05);
}

TEST(PathWalker, RejectsBadRobotAvoidanceParameters) {
  PathWalkerParams params;
  params.robots.look_ahead_m = 0.0;
  EXPECT_THROW(PathWalker({{0, 0}, {1, 0}}, params), std::invalid_argument);
  params = PathWalkerParams{};
  params.robots.heading_step_rad = 0.0;
  EXPECT_THROW(PathWalker({{0, 0}, {1, 0}}, params), std::invalid_argument);
  params = PathWalkerParams{};
  params.robots.min_clearance_m = -0.1;
  EXPECT_THROW(PathWalker({{0, 0}, {1, 0}}, params), std::invalid_argument);
  params = PathWalkerParams{};
  params.body_radius_m = 0.0;
  EXPECT_THROW(PathWalker({{0, 0}, {1, 0}}, params), std::invalid_argument);
  params = PathWalkerParams{};
  params.robots.edge_look_ahead_m = 0.1;
  EXPECT_THROW(PathWalker({{0, 0}, {1, 0}}, params), std::invalid_argument);
  params = PathWalkerParams{};
  params.robots.edge_clearance_m = -0.01;
  EXPECT_THROW(PathWalker({{0, 0}, {1, 0}}, params), std::invalid_argument);
}

struct SocialRun {
  double min_clearance_m = 1e9;
  double max_abs_y_m = 0.0;
  bool arrived = false;
};

SocialRun RunPasserBy(Scene scene, const PedestrianSpec& spec, const SocialForceParams& params,
                      KindMask clearance_kinds, double seconds) {
  SocialForceModel model(params, 5);
  const int index = model.AddPedestrian(&scene, spec);
  SocialRun run;
  for (int i = 0; i < static_cast<int>(seconds / 0.01); ++i) {
    model.Step(&scene, 0.01);
    const auto& a = model.agent(index);
    BodyDisc disc{a.position_m, spec.radius_m, 0.0, spec.height_m, a.body_id};
    run.min_clearance_m = std::min(run.min_clearance_m, Clearance(scene, disc, clearance_kinds).clearance_m);
    run.max_abs_y_m = std::max(run.max_abs_y_m, std::abs(a.position_m.y));
  }
  run.arrived = model.agent(index).arrived;
  return run;
}

TEST(SocialForce, AvoidsAWallAlongsideAndAStandingPerson) {
  // A passer-by walks along +x 0.45 m from a wall at y = −0.7 (surface gap 0.2 m): pushed away.
  Scene walls;
  walls.AddWall({-5, -0.7}, {15, -0.7}, 2.5);
  PedestrianSpec spec;
  spec.start_m = {0, -0.25};
  spec.waypoints_m = {{8, -0.25}};
  const SocialForceParams params;
  SocialRun run = RunPasserBy(walls, spec, params, kAllKinds, 12.0);
  EXPECT_GT(run.min_clearance_m, 0.15);
  EXPECT_TRUE(run.arrived);
  // Head-on towards a standing person on the straight line (only the fluctuation breaks symmetry).
  Scene room;
  room.AddCylinder(BodyKind::kPerson, {4, 0}, 0.25, 1.7);
  spec.start_m = {0, 0};
  spec.waypoints_m = {{8, 0}};
  run = RunPasserBy(room, spec, params, kAllKinds, 15.0);
  EXPECT_GT(run.min_clearance_m, 0.05);
  EXPECT_GT(run.max_abs_y_m, 0.3);  // steered around
  EXPECT_TRUE(run.arrived);
}

TEST(SocialForce, InattentiveIgnoresRobots) {
  Scene scene;
  const int robot = scene.AddCylinder(BodyKind::kRobot, {4, 0.05}, 0.2, 0.4);
  PedestrianSpec spec;
  spec.start_m = {0, 0};
  spec.waypoints_m = {{8, 0}};
  SocialForceParams params;
  params.fluctuation_mps2 = 0.0;
  const SocialRun attentive = RunPasserBy(scene, spec, params, MaskOf(BodyKind::kRobot), 12.0);
  EXPECT_GT(attentive.min_clearance_m, 0.05);
  spec.inattentive = true;
  const SocialRun inattentive = RunPasserBy(scene, spec, params, MaskOf(BodyKind::kRobot), 12.0);
  EXPECT_LT(inattentive.min_clearance_m, -0.3);  // walks straight into the robot
  EXPECT_EQ(inattentive.max_abs_y_m, 0.0);
  EXPECT_TRUE(inattentive.arrived);
  (void)robot;
}

TEST(SocialForce, DeterministicForASeed) {
  Scene base(PaperHomeDescription());
  PedestrianSpec spec;
  spec.start_m = {1, 1};
  spec.waypoints_m = {{8, 5}, {1, 5}};
  auto run = [&](std::uint64_t seed) {
    Scene scene = base;
    SocialForceModel model(SocialForceParams{}, seed);
    model.AddPedestrian(&scene, spec);
    for (int i = 0; i < 2000; ++i) model.Step(&scene, 0.01);
    return model.agent(0).position_m;
  };
  const Vec2 a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, c.x);
}

// ---- Sensors -----------------------------------------------------------------------------------

TEST(Proximity, RangesLimitsAndNoise) {
  // Corridor: walls at y = ±0.6, a wall ahead at x = 1.0. Robot at the origin facing +x with the
  // paper layout (L = 0.15): side sensors 0.6 − 0.15 = 0.45 away, front sensors 1.0 − 0.15 = 0.85
  // (beyond the 0.8 m range: no echo).
  Scene scene;
  scene.AddWall({-2, -0.6}, {3, -0.6}, 2.5);
  scene.AddWall({-2, 0.6}, {3, 0.6}, 2.5);
  scene.AddWall({1.0, -1}, {1.0, 1}, 2.5);
  const int self = scene.AddCylinder(BodyKind::kRobot, {0, 0}, 0.2, 0.4);
  ProximitySensors sensors(ProximityModel{}, 11);
  ProximityReadings r = sensors.ReadNoiseless(scene, {0, 0, 0}, self);
  EXPECT_NEAR(r[0].range_m, 0.45, 1e-12);
  EXPECT_NEAR(r[3].range_m, 0.45, 1e-12);
  EXPECT_TRUE(r[0].valid);
  EXPECT_EQ(r[1].status, ProximityReading::Status::kNoEcho);
  EXPECT_FALSE(r[1].valid);
  EXPECT_EQ(r[1].range_m, 0.8);
  // Closer: 0.5 m to the wall ahead.
  r = sensors.ReadNoiseless(scene, {0.35, 0, 0}, self);
  EXPECT_NEAR(r[1].range_m, 0.5, 1e-12);
  EXPECT_NEAR(r[2].range_m, 0.5, 1e-12);
  // Too close: 0.05 m.
  r = sensors.ReadNoiseless(scene, {0.8, 0, 0}, self);
  EXPECT_EQ(r[1].status, ProximityReading::Status::kTooClose);
  EXPECT_EQ(r[1].range_m, 0.10);
  EXPECT_TRUE(r[1].valid);
  // Buried: the robot has run into a table leg (bodies overlap in simulation) so that the front-left
  // mount is inside it: both sensors there read too close (the front one's ray, from behind the
  // leg's faces, would see the wall beyond); the front-right one still sees the wall. A table top
  // above the mount height does not count, and a person's disc does.
  Scene with_leg = scene;
  BoxSpec leg;
  leg.centre_m = {0.52, 0.15};  // the front-left sensor is at (0.5, 0.15)
  leg.length_m = leg.width_m = 0.05;
  leg.z_max_m = 0.7;
  with_leg.AddBox(leg, BodyKind::kTable);
  r = sensors.ReadNoiseless(with_leg, {0.35, 0, 0}, self);
  EXPECT_EQ(r[2].status, ProximityReading::Status::kTooClose);
  EXPECT_TRUE(r[2].valid);
  EXPECT_EQ(r[2].range_m, 0.10);
  EXPECT_EQ(r[3].status, ProximityReading::Status::kTooClose);
  EXPECT_EQ(r[1].status, ProximityReading::Status::kOk);
  EXPECT_NEAR(r[1].range_m, 0.5, 1e-12);
  Scene with_top = scene;
  BoxSpec top;
  top.centre_m = {0.52, 0.15};
  top.z_min_m = 0.7;
  top.z_max_m = 0.75;
  with_top.AddBox(top, BodyKind::kTable);
  r = sensors.ReadNoiseless(with_top, {0.35, 0, 0}, self);
  EXPECT_EQ(r[2].status, ProximityReading::Status::kOk);  // the wall beyond, under the top
  EXPECT_NEAR(r[2].range_m, 0.5, 1e-12);
  Scene with_person = scene;
  with_person.AddCylinder(BodyKind::kPerson, {0.6, 0.1}, 0.25, 1.7);
  EXPECT_EQ(sensors.ReadNoiseless(with_person, {0.35, 0, 0}, self)[2].status, ProximityReading::Status::kTooClose);
  // Noise: σ = 3 % of 0.5 m.
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double e = sensors.Read(scene, {0.35, 0, 0}, self)[1].range_m - 0.5;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, 0.015, 0.015 * 0.03);
  EXPECT_NEAR(mean, 0.0, 5 * 0.015 / std::sqrt(double(n)));
}

TEST(Rfid, FloorFixQuantisedRateLimitedWithMisses) {
  RfidModel model;
  RfidSensor sensor(model, 3);
  int due = 0, ok = 0, neighbour = 0;
  const Vec2 truth{1.37, 2.52};  // nearest tag (1.25, 2.5); 5 mm from the x boundary at 1.375
  for (int tick = 0; tick < 20000; ++tick) {
    const RfidReading r = sensor.ReadFloorTag(truth, tick * 0.01);
    if (r.status == RfidReading::Status::kNotDue) continue;
    ++due;
    if (r.status != RfidReading::Status::kOk) continue;
    ++ok;
    // On the grid.
    EXPECT_NEAR(r.position_m.x / 0.25, std::round(r.position_m.x / 0.25), 1e-9);
    EXPECT_NEAR(r.position_m.y / 0.25, std::round(r.position_m.y / 0.25), 1e-9);
    EXPECT_LE(std::abs(r.position_m.x - truth.x), 0.25 + 0.125);
    if (r.position_m.x != 1.25 || r.position_m.y != 2.5) ++neighbour;
  }
  EXPECT_EQ(due, 2000);  // 10 Hz over 200 s of 10 ms ticks
  const double miss = 1.0 - double(ok) / due;
  EXPECT_NEAR(miss, 0.05, 5 * std::sqrt(0.05 * 0.95 / due));
  // With 3 cm jitter, P(read crosses the x boundary 5 mm away) = 1 − Φ(0.005/0.03) ≈ 0.43, the y
  // boundaries ≥ 0.105 m away almost never: a neighbour is read ≈ 43 % of the time.
  EXPECT_NEAR(double(neighbour) / ok, 0.434, 0.05);
  // No jitter: exactly the nearest tag.
  model.read_jitter_m = 0.0;
  model.miss_probability = 0.0;
  RfidSensor exact(model, 3);
  const RfidReading r = exact.ReadFloorTag(truth, 0.0);
  EXPECT_EQ(r.position_m.x, 1.25);
  EXPECT_EQ(r.position_m.y, 2.5);
}

TEST(Rfid, PersonTagNoiseAndDropouts) {
  RfidSensor sensor(RfidModel{}, 4);
  double sx = 0, sx2 = 0;
  int ok = 0, due = 0;
  for (int tick = 0; tick < 100000; ++tick) {
    const RfidReading r = sensor.ReadPersonTag({3, 2}, tick * 0.01);
    if (r.status == RfidReading::Status::kNotDue) continue;
    ++due;
    if (r.status != RfidReading::Status::kOk) continue;
    ++ok;
    const double e = r.position_m.x - 3;
    sx += e;
    sx2 += e * e;
  }
  EXPECT_EQ(due, 10000);
  const double sd = std::sqrt(sx2 / ok - (sx / ok) * (sx / ok));
  EXPECT_NEAR(sd, 0.05, 0.05 * 0.04);
  EXPECT_NEAR(1.0 - double(ok) / due, 0.02, 5 * std::sqrt(0.02 * 0.98 / due));
}

TEST(Encoders, ExactWithoutNoiseNoisyAndSlipping) {
  EncoderModel none;
  none.sigma_radps = 0.0;
  none.slip_start_probability = 0.0;
  WheelEncoders exact(none, 1);
  // v = 0.5 m/s, ω = 0.4 rad/s, L = 0.15, R = 0.05: θ̇_r = (v + Lω)/R = 11.2, θ̇_l = 8.8 rad/s.
  const EncoderReading r = exact.Read(8.8, 11.2, 0.01);
  EXPECT_DOUBLE_EQ(r.left_radps, 8.8);
  EXPECT_DOUBLE_EQ(r.right_radps, 11.2);
  EXPECT_EQ(r.stamp_s, 0.01);

  WheelEncoders noisy(EncoderModel{}, 2);
  double sum = 0, sum2 = 0;
  int n = 0, slipping = 0;
  for (int i = 0; i < 50000; ++i) {
    const EncoderReading e = noisy.Read(10.0, 10.0, i * 0.01);
    if (e.left_slipping) {
      ++slipping;
      EXPECT_GE(e.left_radps, 10.0 - 5 * 0.045);
      continue;
    }
    sum += e.left_radps - 10.0;
    sum2 += (e.left_radps - 10.0) * (e.left_radps - 10.0);
    ++n;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, 0.045, 0.045 * 0.03);
  EXPECT_NEAR(mean, 0.0, 5 * 0.045 / std::sqrt(double(n)));
  // A slip starts with p = 0.002 per tick and lasts 0.2 s (20 ticks): ≈ 20·0.002/(1 + 19·0.002)
  // ≈ 3.9 % of the ticks.
  EXPECT_NEAR(double(slipping) / 50000, 0.0385, 0.012);

  EncoderModel always = none;
  always.slip_start_probability = 1.0;
  always.max_slip_ratio = 0.2;
  WheelEncoders slip(always, 3);
  for (int i = 0; i < 100; ++i) {
    const EncoderReading e = slip.Read(10.0, -10.0, i * 0.01);
    EXPECT_TRUE(e.left_slipping);
    EXPECT_GE(e.left_radps, 10.0);
    EXPECT_LE(e.left_radps, 12.0);
    EXPECT_LE(e.right_radps, -10.0);
  }
}

// ---- Contacts -----------------------------------------------------------------------------------

TEST(Contacts, ExactClearancesAndHeights) {
  Scene scene;
  const int wall = scene.AddWall({0, 0}, {10, 0}, 2.5);
  const int table = scene.AddTable(DiningTable({5, 3}));  // legs at x = 5 ± 0.525, y = 3 ± 0.225
  const int low = scene.AddTable(LowTable({8, 3}));
  const int person = scene.AddCylinder(BodyKind::kPerson, {2, 3}, 0.25, 1.7);

  // Robot (r 0.2, 0.4 tall) 0.5 m above the wall, away from everything else.
  ClearanceResult c = Clearance(scene, {{1, 0.5}, 0.2, 0.0, 0.4});
  EXPECT_NEAR(c.clearance_m, 0.3, 1e-12);
  EXPECT_EQ(c.body_id, wall);
  EXPECT_FALSE(c.collision);
  // Near the person: centre distance 0.7 → clearance 0.25.
  c = Clearance(scene, {{2.7, 3}, 0.2, 0.0, 0.4});
  EXPECT_NEAR(c.clearance_m, 0.25, 1e-12);
  EXPECT_EQ(c.body_id, person);
  c = Clearance(scene, {{2.7, 3}, 0.2, 0.0, 0.4}, MaskOf(BodyKind::kWall));
  EXPECT_NEAR(c.clearance_m, 2.8, 1e-12);
  // Under the table, centred: the top (0.70–0.75) does not count for a 0.4 m robot; the nearest
  // leg corner is (4.5, 2.8), at hypot(0.5, 0.2) from the centre.
  c = Clearance(scene, {{5, 3}, 0.2, 0.0, 0.4});
  EXPECT_EQ(c.body_id, table);
  EXPECT_NEAR(c.clearance_m, std::hypot(0.5, 0.2) - 0.2, 1e-12);
  EXPECT_FALSE(c.collision);
  // Beside the leg [4.45, 4.5] × [2.75, 2.8]: 0.22 from its face, then 0.18 (a 2 cm overlap).
  c = Clearance(scene, {{4.72, 2.775}, 0.2, 0.0, 0.4});
  EXPECT_NEAR(c.clearance_m, 0.02, 1e-12);
  EXPECT_FALSE(c.collision);
  c = Clearance(scene, {{4.68, 2.775}, 0.2, 0.0, 0.4});
  EXPECT_NEAR(c.clearance_m, -0.02, 1e-12);
  EXPECT_TRUE(c.collision);
  // A 0.8 m tall body there collides with the top: its centre is inside the top's footprint, 0.3
  // from the long edge → clearance −0.3 − 0.2.
  c = Clearance(scene, {{5, 3}, 0.2, 0.0, 0.8});
  EXPECT_NEAR(c.clearance_m, -0.5, 1e-12);
  // The low table (0.3 m): a 0.4 m robot 0.1 m beyond its short end collides.
  c = Clearance(scene, {{8.7, 3}, 0.2, 0.0, 0.4});
  EXPECT_EQ(c.body_id, low);
  EXPECT_NEAR(c.clearance_m, -0.1, 1e-12);
  EXPECT_TRUE(InCollision(scene, {{8.7, 3}, 0.2, 0.0, 0.4}));
  // Self is skipped.
  c = Clearance(scene, {{2, 3}, 0.25, 0.0, 1.7, person}, kPeopleKinds);
  EXPECT_EQ(c.body_id, -1);
}

}  // namespace
}  // namespace swarmcare::world
