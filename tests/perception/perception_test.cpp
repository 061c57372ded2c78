// Tests of swarmcare::perception on analytically built frames (analytic_scene.h) and on the real
// depth data in shared/data/real-depth (TUM fr1 Kinect frame, Redwood living-room sequence).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "analytic_scene.h"
#include "same_answers.h"
#include "swarmcare/perception/depth_processor.h"
#include "swarmcare/perception/recorded.h"

namespace swarmcare::perception {
namespace {

using test::AnalyticCamera;
using test::AnalyticScene;
using test::Box;
using test::RenderAnalytic;

constexpr double kPi = std::numbers::pi;
const std::string kRealDepthDir = SWARMCARE_REAL_DEPTH_DIR;

// Camera 0.8 m up on a mast 0.1 m ahead of the axle, tilted 15° down (Kinect on a service robot).
CameraMount RobotKinect() { return CameraMount{0.1, 0.0, 0.8, 0.0, 15.0 * kPi / 180.0}; }

// Sensors 1 and 2 sit at x = 0.15 (PaperProximityLayout(0.15)); a wall `range` ahead of them.
Box WallAhead(double range_from_sensors_m) {
  const double x = 0.15 + range_from_sensors_m;
  return Box{x, x + 0.2, -3.0, 3.0, 0.0, 2.5};
}

double KinectSigma(double range_m) { return 0.0015 * range_m * range_m; }

TEST(PerceptionSettings, DefaultsValidAndBadFieldNamed) {
  PerceptionSettings settings;
  EXPECT_FALSE(settings.Validate().has_value());
  settings.robot_height_m = -1.0;
  ASSERT_TRUE(settings.Validate().has_value());
  EXPECT_NE(settings.Validate()->find("robot_height_m"), std::string::npos) << *settings.Validate();
  EXPECT_THROW(DepthSectorProcessor{settings}, std::invalid_argument);
  settings = {};
  settings.rate.time_constant_s = 0.0;
  ASSERT_TRUE(settings.Validate().has_value());
  EXPECT_NE(settings.Validate()->find("rate.time_constant_s"), std::string::npos);
  settings = {};
  settings.fine_sector_count = 100;
  EXPECT_NE(settings.Validate().value_or("").find("fine_sector_count"), std::string::npos);
}

// Side view:  camera (0.1, 0.8) tilted 15° down; wall at x = 2.15 (2.0 m ahead of sensors 1, 2).
TEST(DepthSectorProcessor, NoiselessWallAheadReadsTwoMetresInFrontSectors) {
  AnalyticScene scene;
  scene.boxes.push_back(WallAhead(2.0));
  DepthSectorProcessor processor;
  const PerceptionResult result = processor.Process(RenderAnalytic(scene, {}, RobotKinect(), 0.0), RobotKinect());
  ASSERT_TRUE(result.ok()) << ToString(result.error);
  for (int i : {1, 2}) {
    const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_EQ(sector.status, SectorStatus::kObstacle) << "sensor " << i;
    EXPECT_NEAR(sector.range_m, 2.0, 0.01) << "sensor " << i;
  }
  // The side sensors look at ±90°: outside the camera's 57° field of view.
  EXPECT_EQ(result.proximity_sectors[0].status, SectorStatus::kOutsideFieldOfView);
  EXPECT_EQ(result.proximity_sectors[3].status, SectorStatus::kOutsideFieldOfView);
  ASSERT_EQ(result.fine_sectors.size(), 8u);
  for (const SectorReading& sector : result.fine_sectors) {
    ASSERT_EQ(sector.status, SectorStatus::kObstacle);
    // Fine sectors measure from the camera (x = 0.1): the wall is 2.05 m ahead of it, farther
    // off-axis by 1/cos of the sector's nearest bearing.
    const double nearest_bearing = std::max(0.0, std::abs(sector.centre_bearing_rad) - sector.half_angle_rad);
    // Tolerance: the cluster band (3σ + half a bin ≈ 2.6 cm at 2.2 m) over which the estimate
    // averages, on a wall whose range grows steeply across an outer sector.
    EXPECT_NEAR(sector.range_m, 2.05 / std::cos(nearest_bearing), 0.025);
  }
  EXPECT_LT(result.fine_sectors.front().centre_bearing_rad, 0.0);  // right to left
  EXPECT_GT(result.fine_sectors.back().centre_bearing_rad, 0.0);
}

// A camera turned to the right (yaw −90°) covers sensor 0's sector instead of 1 and 2: sector
// visibility follows the mount, nothing is hard-wired to "front".
TEST(DepthSectorProcessor, CameraTurnedRightCoversTheRightSensorSector) {
  CameraMount right = RobotKinect();
  right.yaw_rad = -kPi / 2.0;
  AnalyticScene scene;
  scene.boxes.push_back(Box{-3.0, 3.0, -0.15 - 1.0 - 0.2, -0.15 - 1.0, 0.0, 2.5});  // 1 m right of sensor 0
  DepthSectorProcessor processor;
  const PerceptionResult result = processor.Process(RenderAnalytic(scene, {}, right, 0.0), right);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result.proximity_sectors[0].status, SectorStatus::kObstacle);
  EXPECT_NEAR(result.proximity_sectors[0].range_m, 1.0, 0.01);
  for (int i : {1, 2, 3}) {
    EXPECT_EQ(result.proximity_sectors[static_cast<std::size_t>(i)].status, SectorStatus::kOutsideFieldOfView) << i;
  }
  EXPECT_NEAR(result.fine_sectors[4].centre_bearing_rad, -kPi / 2.0, 0.1);
}

TEST(DepthSectorProcessor, NoisyWallWithinNoiseBoundAndFloorIsNoObstacle) {
  AnalyticCamera camera;
  camera.noise_at_1m_m = 0.0015;
  camera.dropout_probability = 0.01;
  for (int width : {640, 320}) {
    camera.width = width;
    camera.height = width * 3 / 4;
    DepthSectorProcessor processor;
    AnalyticScene scene;
    scene.boxes.push_back(WallAhead(2.0));
    PerceptionResult result = processor.Process(RenderAnalytic(scene, camera, RobotKinect(), 0.0, 7), RobotKinect());
    ASSERT_TRUE(result.ok());
    for (int i : {1, 2}) {
      const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
      ASSERT_EQ(sector.status, SectorStatus::kObstacle) << width;
      EXPECT_NEAR(sector.range_m, 2.0, 3.0 * KinectSigma(2.0)) << width << " sensor " << i;
    }
    // Only the floor: every sector sees enough floor and reports "no obstacle", not "no data".
    AnalyticScene floor_only;
    cv::Mat labels;
    processor.Process(RenderAnalytic(floor_only, camera, RobotKinect(), 1.0, 8), RobotKinect(), {}, &result, &labels);
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(result.stats.obstacle_pixels, 0) << width;
    EXPECT_GT(result.stats.floor_pixels, result.stats.grid_pixels / 3) << width;
    EXPECT_EQ(cv::countNonZero(labels == static_cast<int>(PixelLabel::kObstacle)), 0);
    for (int i : {1, 2}) {
      EXPECT_EQ(result.proximity_sectors[static_cast<std::size_t>(i)].status, SectorStatus::kClear) << width;
    }
    for (const SectorReading& sector : result.fine_sectors) EXPECT_EQ(sector.status, SectorStatus::kClear);
  }
}

TEST(DepthSectorProcessor, NoValidDataIsDistinctFromNoObstacle) {
  // No floor and a single 2 cm post: the outer sectors get no valid pixel at all ("no data"),
  // which must not read as "clear".
  AnalyticScene scene;
  scene.floor = false;
  scene.boxes.push_back(Box{1.0, 1.2, -0.01, 0.01, 0.0, 0.5});  // a 2 cm post: a few valid pixels
  DepthSectorProcessor processor;
  const PerceptionResult result = processor.Process(RenderAnalytic(scene, {}, RobotKinect(), 0.0), RobotKinect());
  ASSERT_TRUE(result.ok());
  for (const SectorReading& sector : result.fine_sectors) {
    EXPECT_TRUE(sector.status == SectorStatus::kNoData || sector.status == SectorStatus::kObstacle);
  }
  EXPECT_EQ(result.fine_sectors.front().status, SectorStatus::kNoData);
  EXPECT_TRUE(std::isnan(result.fine_sectors.front().range_m));
}

// A dining table top (0.70–0.75 m) 1.5 m ahead of the sensors is an obstacle with the default
// robot height (0.9 m incl. the Kinect mast) and is ignored for a robot declared 0.6 m tall.
TEST(DepthSectorProcessor, TableTopBelowRobotHeightIsAnObstacle) {
  AnalyticScene scene;
  scene.boxes.push_back(Box{1.65, 2.85, -0.6, 0.6, 0.70, 0.75});
  DepthSectorProcessor processor;
  const PerceptionResult result = processor.Process(RenderAnalytic(scene, {}, RobotKinect(), 0.0), RobotKinect());
  for (int i : {1, 2}) {
    const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_EQ(sector.status, SectorStatus::kObstacle);
    EXPECT_NEAR(sector.range_m, 1.5, 0.015);
  }
  PerceptionSettings low_robot;
  low_robot.robot_height_m = 0.6;
  DepthSectorProcessor low_processor(low_robot);
  const PerceptionResult low = low_processor.Process(RenderAnalytic(scene, {}, RobotKinect(), 0.0), RobotKinect());
  for (int i : {1, 2}) EXPECT_EQ(low.proximity_sectors[static_cast<std::size_t>(i)].status, SectorStatus::kClear);
}

// Flying pixels: a 2-pixel streak of mixed depths at the edge between a box at 1 m and the wall
// at 3 m; speckle: isolated pixels at 0.8 m scattered over the wall. Neither may set a range.
TEST(DepthSectorProcessor, FlyingPixelsAndSpeckleDoNotCreateObstacles) {
  AnalyticScene scene;
  scene.boxes.push_back(WallAhead(3.0));
  DepthFrame frame = RenderAnalytic(scene, {}, RobotKinect(), 0.0);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> col(2, 637), row(2, 237);  // upper half: the wall
  for (int n = 0; n < 300; ++n) frame.data[static_cast<std::size_t>(row(rng) * 640 + col(rng))] = 800;
  for (int v = 10; v < 230; ++v) {  // vertical streak of mixed pixels (no foreground beside it)
    frame.data[static_cast<std::size_t>(v * 640 + 320)] = 1700;
    frame.data[static_cast<std::size_t>(v * 640 + 321)] = 2300;
  }
  DepthSectorProcessor processor;
  const PerceptionResult result = processor.Process(frame, RobotKinect());
  ASSERT_TRUE(result.ok());
  EXPECT_GT(result.stats.flying_pixels, 0);
  for (int i : {1, 2}) {
    EXPECT_NEAR(result.proximity_sectors[static_cast<std::size_t>(i)].range_m, 3.0, 0.02) << i;
  }
  for (const SectorReading& sector : result.fine_sectors) EXPECT_GT(sector.range_m, 2.9);

  // The same frame with both defences switched off reads the artefacts: the test can fail.
  PerceptionSettings naive;
  naive.min_obstacle_pixels = 1;
  naive.reject_flying_pixels = false;
  naive.processing_width_px = 640;
  DepthSectorProcessor naive_processor(naive);
  const PerceptionResult fooled = naive_processor.Process(frame, RobotKinect());
  double nearest_m = 10.0;
  for (const SectorReading& sector : fooled.fine_sectors) nearest_m = std::min(nearest_m, sector.range_m);
  EXPECT_LT(nearest_m, 2.5);
}

TEST(DepthSectorProcessor, BadFramesGiveTypedErrors) {
  AnalyticScene scene;
  scene.boxes.push_back(WallAhead(2.0));
  const DepthFrame good = RenderAnalytic(scene, {}, RobotKinect(), 1.0);
  auto expect_error = [&](DepthFrame frame, FrameError error, CameraMount mount = RobotKinect()) {
    DepthSectorProcessor processor;
    const PerceptionResult result = processor.Process(frame, mount);
    EXPECT_EQ(result.error, error) << ToString(result.error);
    for (const SectorReading& s : result.proximity_sectors) EXPECT_EQ(s.status, SectorStatus::kNoData);
    for (const SectorReading& s : result.fine_sectors) {
      EXPECT_EQ(s.status, SectorStatus::kNoData);
      EXPECT_TRUE(std::isnan(s.range_m));
    }
  };
  DepthFrame f = good;
  f.data.pop_back();
  expect_error(f, FrameError::kBadSize);
  f = good;
  f.width = -640;
  expect_error(f, FrameError::kBadSize);
  f = good;
  f.height = 0;
  expect_error(f, FrameError::kBadSize);
  f = good;
  f.intrinsics.fx_px = std::nan("");
  expect_error(f, FrameError::kBadIntrinsics);
  f = good;
  f.intrinsics.fy_px = -500.0;
  expect_error(f, FrameError::kBadIntrinsics);
  f = good;
  f.intrinsics.cx_px = std::numeric_limits<double>::infinity();
  expect_error(f, FrameError::kBadIntrinsics);
  f = good;
  f.metres_per_unit = 0.0;
  expect_error(f, FrameError::kBadScale);
  f = good;
  f.stamp_s = std::nan("");
  expect_error(f, FrameError::kBadTimestamp);
  f = good;
  std::fill(f.data.begin(), f.data.end(), 0);
  expect_error(f, FrameError::kAllInvalid);
  CameraMount bad_mount = RobotKinect();
  bad_mount.pitch_down_rad = std::nan("");
  expect_error(good, FrameError::kBadMount, bad_mount);

  // Finite but beyond any camera (found by fuzzing; they used to crash the processor or give
  // infinite points): a focal length and unit that the float arithmetic overflows and underflows,
  // a camera 2.2e7 m off the robot, an upside-down camera.
  f = good;
  f.intrinsics.fx_px = f.intrinsics.fy_px = 1e-37;
  f.metres_per_unit = 1e-50;
  expect_error(f, FrameError::kBadIntrinsics);
  f = good;
  f.intrinsics.fx_px = 5e-324;
  expect_error(f, FrameError::kBadIntrinsics);
  f = good;
  f.intrinsics.cx_px = 1e300;
  expect_error(f, FrameError::kBadIntrinsics);
  f = good;
  f.metres_per_unit = 1e-50;
  expect_error(f, FrameError::kBadScale);
  f = good;
  f.metres_per_unit = 1e6;
  expect_error(f, FrameError::kBadScale);
  for (const CameraMount mount : {CameraMount{2.2e7, 0.0, 0.8, std::numbers::pi, 0.0},
                                  CameraMount{0.1, 1e38, 0.8, 0.0, 0.2}, CameraMount{0.1, 0.0, -1e3, 0.0, 0.2},
                                  CameraMount{0.1, 0.0, 0.8, 0.0, std::numbers::pi}}) {
    expect_error(good, FrameError::kBadMount, mount);
  }

  // Non-monotonic stamps: rejected, and the rate history is not reused afterwards.
  DepthSectorProcessor processor;
  EgoMotion still{0.0, 0.0, true};
  EXPECT_TRUE(processor.Process(good, RobotKinect(), still).ok());
  DepthFrame later = good;
  later.stamp_s = 1.033;
  EXPECT_TRUE(processor.Process(later, RobotKinect(), still).proximity_sectors[1].rate_valid);
  DepthFrame earlier = good;
  earlier.stamp_s = 0.5;
  EXPECT_EQ(processor.Process(earlier, RobotKinect(), still).error, FrameError::kNonMonotonicTimestamp);
  DepthFrame same = later;
  EXPECT_EQ(processor.Process(same, RobotKinect(), still).error, FrameError::kNonMonotonicTimestamp);
  DepthFrame next = good;
  next.stamp_s = 1.066;
  const PerceptionResult after = processor.Process(next, RobotKinect(), still);
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(after.proximity_sectors[1].status, SectorStatus::kObstacle);
  EXPECT_FALSE(after.proximity_sectors[1].rate_valid);  // restarted, no stale rate
}

// A wall approaching at 1 m/s (a person-sized moving obstacle is in the rendered-scene tests):
// ḋ ≈ −1 m/s within 0.1 m/s after 0.3 s of 30 Hz frames; robot still, so raw = compensated.
// A compensated sample measured by other means (the fine sectors' comparison with the previous
// frame) goes through the same low-pass and clip as one formed from ḋ_ego; the raw rate still
// comes from the ranges; a NaN sample leaves the compensated twin invalid, the raw one not.
TEST(ApproachRateFilter, TakesACompensatedSampleMeasuredElsewhere) {
  RateFilterSettings settings;
  ApproachRateFilter by_sample(settings), by_ego(settings);
  EXPECT_FALSE(by_sample.UpdateWithCompensatedSample(0.0, 2.0, -0.4).rate_valid);  // no interval yet
  by_ego.Update(0.0, 2.0, 0.0, true);
  const double ranges[] = {1.98, 1.95, 1.93, 1.90};
  const double samples[] = {-0.4, -0.5, 5.0, -0.3};  // 5 m/s is clipped to 2
  double previous = 2.0;
  for (int k = 0; k < 4; ++k) {
    const double t = (k + 1) / 30.0;
    const ApproachRateFilter::Output a = by_sample.UpdateWithCompensatedSample(t, ranges[k], samples[k]);
    const double ego = (ranges[k] - previous) * 30.0 - samples[k];
    const ApproachRateFilter::Output b = by_ego.Update(t, ranges[k], ego, true);
    previous = ranges[k];
    ASSERT_TRUE(a.rate_valid && a.compensated_valid);
    EXPECT_NEAR(a.raw_mps, b.raw_mps, 1e-12);
    EXPECT_NEAR(a.compensated_mps, b.compensated_mps, 1e-9) << k;
  }
  const ApproachRateFilter::Output none = by_sample.UpdateWithCompensatedSample(5.0 / 30.0, 1.88, std::nan(""));
  EXPECT_TRUE(none.rate_valid);
  EXPECT_FALSE(none.compensated_valid);
}

TEST(DepthSectorProcessor, ApproachRateOfMovingObstacle) {
  AnalyticCamera camera;
  camera.noise_at_1m_m = 0.0015;
  camera.dropout_probability = 0.01;
  DepthSectorProcessor processor;
  const EgoMotion still{0.0, 0.0, true};
  PerceptionResult result;
  for (int k = 0; k <= 9; ++k) {
    const double t = k / 30.0;
    AnalyticScene scene;
    scene.boxes.push_back(Box{0.15 + 2.5 - t, 0.15 + 2.5 - t + 0.4, -0.25, 0.25, 0.0, 1.7});
    processor.Process(RenderAnalytic(scene, camera, RobotKinect(), t, 100 + static_cast<std::uint64_t>(k)), RobotKinect(), still, &result);
  }
  for (int i : {1, 2}) {
    const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_TRUE(sector.rate_valid);
    EXPECT_NEAR(sector.approach_rate_raw_mps, -1.0, 0.1);
    ASSERT_TRUE(sector.compensated_rate_valid);
    EXPECT_NEAR(sector.approach_rate_compensated_mps, -1.0, 0.1);
  }
}

// Static wall, robot driving at 0.5 m/s: raw ḋ ≈ −0.5 m/s, ego-compensated ≈ 0.
TEST(DepthSectorProcessor, EgoCompensationCancelsStaticWallWhileDriving) {
  AnalyticCamera camera;
  camera.noise_at_1m_m = 0.0015;
  camera.dropout_probability = 0.01;
  DepthSectorProcessor processor;
  const EgoMotion driving{0.5, 0.0, true};
  PerceptionResult result;
  for (int k = 0; k <= 9; ++k) {
    const double t = k / 30.0;
    AnalyticScene scene;
    scene.boxes.push_back(WallAhead(2.5 - 0.5 * t));
    processor.Process(RenderAnalytic(scene, camera, RobotKinect(), t, 200 + static_cast<std::uint64_t>(k)), RobotKinect(), driving, &result);
  }
  for (int i : {1, 2}) {
    const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_TRUE(sector.rate_valid && sector.compensated_rate_valid);
    EXPECT_NEAR(sector.approach_rate_raw_mps, -0.5, 0.05);
    EXPECT_NEAR(sector.approach_rate_compensated_mps, 0.0, 0.05);
  }
  // The central fine sectors look at the wall head-on too.
  for (std::size_t k : {3u, 4u}) {
    EXPECT_NEAR(result.fine_sectors[k].approach_rate_raw_mps, -0.5, 0.06);
    EXPECT_NEAR(result.fine_sectors[k].approach_rate_compensated_mps, 0.0, 0.06);
  }
}

// An object stepping into the sector in front of the wall is a new object: no rate spike.
TEST(DepthSectorProcessor, RangeJumpRestartsRateInsteadOfSpiking) {
  DepthSectorProcessor processor;
  const EgoMotion still{0.0, 0.0, true};
  AnalyticScene wall;
  wall.boxes.push_back(WallAhead(3.0));
  PerceptionResult result;
  processor.Process(RenderAnalytic(wall, {}, RobotKinect(), 0.0), RobotKinect(), still, &result);
  processor.Process(RenderAnalytic(wall, {}, RobotKinect(), 1.0 / 30), RobotKinect(), still, &result);
  ASSERT_TRUE(result.proximity_sectors[1].rate_valid);
  EXPECT_NEAR(result.proximity_sectors[1].approach_rate_raw_mps, 0.0, 0.01);
  AnalyticScene person = wall;
  person.boxes.push_back(Box{1.65, 1.95, -0.6, 0.6, 0.0, 1.7});
  processor.Process(RenderAnalytic(person, {}, RobotKinect(), 2.0 / 30), RobotKinect(), still, &result);
  EXPECT_NEAR(result.proximity_sectors[1].range_m, 1.5, 0.015);
  EXPECT_FALSE(result.proximity_sectors[1].rate_valid);
  processor.Process(RenderAnalytic(person, {}, RobotKinect(), 3.0 / 30), RobotKinect(), still, &result);
  ASSERT_TRUE(result.proximity_sectors[1].rate_valid);
  EXPECT_NEAR(result.proximity_sectors[1].approach_rate_raw_mps, 0.0, 0.01);
}

// The default processing grid (every 8th pixel of 640×480) keeps the answers of stride 1.
TEST(DepthSectorProcessor, SubsampledGridMatchesFullResolution) {
  AnalyticCamera camera;
  camera.noise_at_1m_m = 0.0015;
  camera.dropout_probability = 0.01;
  AnalyticScene scene;
  scene.boxes.push_back(WallAhead(3.0));
  scene.boxes.push_back(Box{1.6, 1.65, 0.3, 0.35, 0.0, 0.7});    // a 5 cm table leg
  scene.boxes.push_back(Box{2.0, 2.3, -0.9, -0.6, 0.0, 1.7});     // a person-sized box
  const DepthFrame frame = RenderAnalytic(scene, camera, RobotKinect(), 0.0, 11);
  PerceptionSettings full;
  full.processing_width_px = 640;
  full.min_obstacle_pixels = 3 * 64;  // the same physical support at 64× the pixel count
  full.min_valid_pixels = 10 * 64;
  DepthSectorProcessor full_processor(full), grid_processor;
  const PerceptionResult a = full_processor.Process(frame, RobotKinect());
  const PerceptionResult b = grid_processor.Process(frame, RobotKinect());
  EXPECT_EQ(a.stats.stride_px, 1);
  EXPECT_EQ(b.stats.stride_px, 8);
  for (std::size_t k = 0; k < a.fine_sectors.size(); ++k) {
    ASSERT_EQ(a.fine_sectors[k].status, b.fine_sectors[k].status) << k;
    if (a.fine_sectors[k].status == SectorStatus::kObstacle) {
      EXPECT_NEAR(a.fine_sectors[k].range_m, b.fine_sectors[k].range_m, 0.02) << k;
    }
  }
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_EQ(a.proximity_sectors[i].status, b.proximity_sectors[i].status) << i;
    if (a.proximity_sectors[i].status == SectorStatus::kObstacle) {
      EXPECT_NEAR(a.proximity_sectors[i].range_m, b.proximity_sectors[i].range_m, 0.02) << i;
    }
  }
}

// ---- Real data -----------------------------------------------------------------------------

const CameraIntrinsics kTumIntrinsics{517.3, 516.5, 318.6, 255.3};
const CameraIntrinsics kRedwoodIntrinsics{525.0, 525.0, 319.5, 239.5};

std::string SequenceFrame(int k) {
  return kRealDepthDir + "/sequence/depth_0000" + std::to_string(k) + ".png";
}

TEST(RecordedInput, LoadsRealFramesAndReportsClearErrors) {
  const DepthLoadResult tum = LoadDepthPng(kRealDepthDir + "/tum_fr1_depth.png", kTumIntrinsics, 1.0 / 5000.0, 0.0, 640, 480);
  ASSERT_TRUE(tum.ok()) << tum.message;
  EXPECT_EQ(tum.frame.width, 640);
  EXPECT_EQ(tum.frame.height, 480);
  const double valid = static_cast<double>(std::count_if(tum.frame.data.begin(), tum.frame.data.end(), [](std::uint16_t d) { return d != 0; }));
  EXPECT_NEAR(valid / (640.0 * 480.0), 0.81, 0.05);  // README: about 81 % valid

  EXPECT_EQ(LoadDepthPng(kRealDepthDir + "/missing.png", kTumIntrinsics, 0.0002, 0.0).status, LoadStatus::kFileMissing);
  EXPECT_EQ(LoadDepthPng(SequenceFrame(0), kRedwoodIntrinsics, 0.001, 0.0, 320, 240).status, LoadStatus::kWrongSize);
  EXPECT_EQ(LoadDepthPng(SequenceFrame(0), kRedwoodIntrinsics, -1.0, 0.0).status, LoadStatus::kBadArgument);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "swarmcare_perception_test";
  std::filesystem::create_directories(dir);
  const std::string eight_bit = (dir / "eight_bit.png").string();
  cv::imwrite(eight_bit, cv::Mat(48, 64, CV_8UC1, cv::Scalar(100)));
  const DepthLoadResult bad = LoadDepthPng(eight_bit, kRedwoodIntrinsics, 0.001, 0.0);
  EXPECT_EQ(bad.status, LoadStatus::kNot16Bit);
  EXPECT_NE(bad.message.find("16-bit"), std::string::npos);
  const std::string garbage = (dir / "garbage.png").string();
  std::ofstream(garbage) << "not a png";
  EXPECT_EQ(LoadDepthPng(garbage, kRedwoodIntrinsics, 0.001, 0.0).status, LoadStatus::kUnreadable);

  const TrajectoryLoadResult trajectory = LoadTrajectoryLog(kRealDepthDir + "/sequence/trajectory.log");
  ASSERT_TRUE(trajectory.ok()) << trajectory.message;
  ASSERT_EQ(trajectory.camera_to_world.size(), 5u);
  for (const Eigen::Matrix4d& pose : trajectory.camera_to_world) {
    EXPECT_NEAR((pose.topLeftCorner<3, 3>().transpose() * pose.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-6);
    EXPECT_EQ(pose(3, 3), 1.0);
  }
  const std::string truncated = (dir / "trajectory.log").string();
  std::ofstream(truncated) << "0 0 1\n1 0 0 0\n0 1 0 0\n";
  EXPECT_EQ(LoadTrajectoryLog(truncated).status, LoadStatus::kParseError);
}

TEST(RealDepth, TumKinectFrameGivesValidSectorsDespiteHoles) {
  const DepthLoadResult tum = LoadDepthPng(kRealDepthDir + "/tum_fr1_depth.png", kTumIntrinsics, 1.0 / 5000.0, 0.0);
  ASSERT_TRUE(tum.ok()) << tum.message;
  // Hand-held camera over a desk; mount roughly 1.2 m up, level (the office has a desk ahead).
  const CameraMount mount{0.0, 0.0, 1.2, 0.0, 0.0};
  PerceptionSettings settings;
  settings.robot_height_m = 1.5;
  DepthSectorProcessor processor(settings);
  const PerceptionResult result = processor.Process(tum.frame, mount);
  ASSERT_TRUE(result.ok()) << ToString(result.error);
  EXPECT_GT(result.stats.flying_pixels, 0);  // real edges have mixed pixels
  EXPECT_LT(result.stats.flying_pixels, result.stats.valid_pixels / 5);
  int obstacles = 0;
  for (const SectorReading& sector : result.fine_sectors) {
    EXPECT_NE(sector.status, SectorStatus::kNoData);
    // Real holes (dark and shiny surfaces, edges, the left band) do not read as a near object.
    EXPECT_NE(sector.status, SectorStatus::kTooClose);
    if (sector.status == SectorStatus::kObstacle) {
      ++obstacles;
      EXPECT_GT(sector.range_m, 0.4);
      EXPECT_LT(sector.range_m, 4.5);
    }
  }
  EXPECT_GE(obstacles, 4);
  // Same answers at full resolution (stride 1) as on the default grid.
  PerceptionSettings full = settings;
  full.processing_width_px = 640;
  full.min_obstacle_pixels *= 64;
  full.min_valid_pixels *= 64;
  DepthSectorProcessor full_processor(full);
  const PerceptionResult reference = full_processor.Process(tum.frame, mount);
  for (std::size_t k = 0; k < result.fine_sectors.size(); ++k) {
    ASSERT_EQ(reference.fine_sectors[k].status, result.fine_sectors[k].status) << k;
    if (result.fine_sectors[k].status == SectorStatus::kObstacle) {
      EXPECT_NEAR(reference.fine_sectors[k].range_m, result.fine_sectors[k].range_m, 0.03) << k;
    }
  }
}

// Floor plane of a real frame: RANSAC + least squares on back-projected points of the lower image.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();  // unit, camera optical frame, pointing from the floor to the camera
  double offset = 0.0;     // normal·p + offset = 0; = camera height above the floor
};

std::vector<Eigen::Vector3d> BackProject(const DepthFrame& frame, int first_row) {
  std::vector<Eigen::Vector3d> points;
  for (int v = first_row; v < frame.height; v += 2) {
    for (int u = 0; u < frame.width; u += 2) {
      const std::uint16_t d = frame.data[static_cast<std::size_t>(v * frame.width + u)];
      if (d == 0) continue;
      const double z = d * frame.metres_per_unit;
      points.emplace_back((u - frame.intrinsics.cx_px) / frame.intrinsics.fx_px * z,
                          (v - frame.intrinsics.cy_px) / frame.intrinsics.fy_px * z, z);
    }
  }
  return points;
}

Plane FitFloor(const std::vector<Eigen::Vector3d>& points, double inlier_m) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  Plane best;
  std::size_t best_inliers = 0;
  for (int iteration = 0; iteration < 300; ++iteration) {
    const Eigen::Vector3d a = points[pick(rng)], b = points[pick(rng)], c = points[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.y() > 0.0) n = -n;             // image y points down: the floor normal points to −y
    if (n.y() > -0.8) continue;          // the floor is roughly horizontal
    const double offset = -n.dot(a);
    std::size_t inliers = 0;
    for (const auto& p : points) inliers += std::abs(n.dot(p) + offset) < inlier_m;
    if (inliers > best_inliers) best_inliers = inliers, best = {n, offset};
  }
  // Least-squares refinement on the inliers.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : points) if (std::abs(best.normal.dot(p) + best.offset) < inlier_m) inliers.push_back(p);
  for (const auto& p : inliers) centroid += p;
  centroid /= static_cast<double>(inliers.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : inliers) scatter += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d n = solver.eigenvectors().col(0);
  if (n.y() > 0.0) n = -n;
  return {n, -n.dot(centroid)};
}

// Camera pitch-down from the trajectory (world y up; camera z axis is column 2).
double TrajectoryPitchDown(const Eigen::Matrix4d& camera_to_world) { return std::asin(-camera_to_world(1, 2)); }

TEST(RealDepth, SequenceFloorIsRejectedWithMountFromFloorFitAndPoses) {
  const TrajectoryLoadResult trajectory = LoadTrajectoryLog(kRealDepthDir + "/sequence/trajectory.log");
  ASSERT_TRUE(trajectory.ok());
  const DepthLoadResult first = LoadDepthPng(SequenceFrame(0), kRedwoodIntrinsics, 0.001, 0.0);
  ASSERT_TRUE(first.ok()) << first.message;
  const Plane floor = FitFloor(BackProject(first.frame, 300), 0.02);
  // No roll (the trajectory's camera x axis is horizontal): the normal has no x component.
  EXPECT_NEAR(floor.normal.x(), 0.0, 0.03);
  const double fit_pitch = std::atan2(-floor.normal.z(), -floor.normal.y());
  const double fit_height = floor.offset;
  EXPECT_NEAR(fit_pitch, TrajectoryPitchDown(trajectory.camera_to_world[0]), 1.0 * kPi / 180.0);
  EXPECT_GT(fit_height, 0.3);
  EXPECT_LT(fit_height, 2.0);
  const double floor_world_y = trajectory.camera_to_world[0](1, 3) - fit_height;

  for (int k = 0; k < 5; ++k) {
    const DepthLoadResult loaded = LoadDepthPng(SequenceFrame(k), kRedwoodIntrinsics, 0.001, k / 30.0, 640, 480);
    ASSERT_TRUE(loaded.ok());
    const Eigen::Matrix4d& pose = trajectory.camera_to_world[static_cast<std::size_t>(k)];
    const CameraMount mount{0.0, 0.0, pose(1, 3) - floor_world_y, 0.0, TrajectoryPitchDown(pose)};
    // Floor pixels by the fitted plane moved to frame k: height above the floor < 3 cm.
    DepthSectorProcessor processor;
    cv::Mat labels;
    PerceptionResult result;
    processor.Process(loaded.frame, mount, {}, &result, &labels);
    ASSERT_TRUE(result.ok());
    int floor_pixels = 0, floor_as_obstacle = 0;
    const int stride = result.stats.stride_px;
    const double ct = std::cos(mount.pitch_down_rad), st = std::sin(mount.pitch_down_rad);
    for (int r = 0; r < labels.rows; ++r) {
      for (int c = 0; c < labels.cols; ++c) {
        const int u = std::max(1, stride / 2) + c * stride, v = std::max(1, stride / 2) + r * stride;
        const std::uint16_t d = loaded.frame.data[static_cast<std::size_t>(v * 640 + u)];
        if (d == 0) continue;
        const double z = d * 0.001, y_img = (v - 239.5) / 525.0 * z;
        const double height = mount.z_m - ct * y_img - st * z;  // robot-frame z of the point
        if (std::abs(height) > 0.03) continue;
        ++floor_pixels;
        floor_as_obstacle += labels.at<std::uint8_t>(r, c) == static_cast<std::uint8_t>(PixelLabel::kObstacle);
      }
    }
    EXPECT_GT(floor_pixels, 500) << k;
    EXPECT_LT(floor_as_obstacle, floor_pixels / 200) << "frame " << k << ": " << floor_as_obstacle << " of " << floor_pixels;
    // With the floor rejection disabled the same pixels are obstacles: the check can fail.
    PerceptionSettings keep_floor;
    keep_floor.floor_margin_m = -0.5;
    DepthSectorProcessor naive(keep_floor);
    EXPECT_GT(naive.Process(loaded.frame, mount).stats.obstacle_pixels, result.stats.obstacle_pixels + floor_pixels / 2);
  }
}

// The moving camera sees a static room: once its own motion (from trajectory.log, as a robot's
// odometry would give it) is compensated, every sector's ḋ ≈ 0. The hand-held camera also rises
// 2.4 cm and pitches 0.7° per frame, which a robot does not; the mount follows it per frame.
TEST(RealDepth, SequenceStaticSceneHasZeroCompensatedApproachRate) {
  const TrajectoryLoadResult trajectory = LoadTrajectoryLog(kRealDepthDir + "/sequence/trajectory.log");
  ASSERT_TRUE(trajectory.ok());
  const DepthLoadResult first = LoadDepthPng(SequenceFrame(0), kRedwoodIntrinsics, 0.001, 0.0);
  ASSERT_TRUE(first.ok());
  const double floor_world_y = trajectory.camera_to_world[0](1, 3) - FitFloor(BackProject(first.frame, 300), 0.02).offset;
  constexpr double kFrameRateHz = 30.0;  // ICL-NUIM/Redwood sequences are 30 Hz
  // Robot frame k: origin below the camera, x along the camera's horizontal forward direction.
  auto planar_pose = [&](int k) {
    const Eigen::Matrix4d& pose = trajectory.camera_to_world[static_cast<std::size_t>(k)];
    // World (x, z) plane is horizontal; use world x as plane x and −z as plane y (right-handed, y up).
    const Eigen::Vector3d forward = pose.block<3, 1>(0, 2);
    return Pose2D{pose(0, 3), -pose(2, 3), std::atan2(-forward.z(), forward.x())};
  };
  // Both ego terms of the fine sectors (PerceptionSettings::fine_rate_against_previous_frame).
  double rms_mps[2] = {0.0, 0.0};
  for (const bool against_previous : {false, true}) {
    PerceptionSettings settings;
    settings.rate.time_constant_s = 0.05;
    settings.fine_rate_against_previous_frame = against_previous;
    DepthSectorProcessor processor(settings);
    PerceptionResult result;
    int checked = 0, checked_all = 0;
    double sum_squares = 0.0;
    for (int k = 0; k < 5; ++k) {
      const DepthLoadResult loaded = LoadDepthPng(SequenceFrame(k), kRedwoodIntrinsics, 0.001, k / kFrameRateHz);
      ASSERT_TRUE(loaded.ok());
      const Eigen::Matrix4d& pose = trajectory.camera_to_world[static_cast<std::size_t>(k)];
      const CameraMount mount{0.0, 0.0, pose(1, 3) - floor_world_y, 0.0, TrajectoryPitchDown(pose)};
      EgoMotion ego;
      if (k > 0) {
        const Pose2D before = planar_pose(k - 1), now = planar_pose(k);
        const Vec2 moved = WorldToRobot(before, {now.x_m, now.y_m});
        ego = {moved.x * kFrameRateHz, WrapAngle(now.heading_rad - before.heading_rad) * kFrameRateHz, true};
      }
      processor.Process(loaded.frame, mount, ego, &result);
      ASSERT_TRUE(result.ok());
      for (const SectorReading& sector : result.fine_sectors)
        EXPECT_NE(sector.status, SectorStatus::kTooClose) << "frame " << k << ": nothing is that near";
      if (k < 2) continue;
      for (const SectorReading& sector : result.fine_sectors) {
        if (!sector.compensated_rate_valid) continue;
        // Interior nearest points: the material-point model holds; 0.12 m/s allows for the camera
        // rising 0.7 m/s (which no planar odometry describes) past furniture that is not vertical.
        // Edge ones keep the documented sweep residual ω·∂r/∂θ (the camera turns ≈ 0.1 rad/s).
        const double tolerance_mps = sector.nearest_on_edge ? 0.3 : 0.12;
        checked += !sector.nearest_on_edge;
        ++checked_all;
        sum_squares += sector.approach_rate_compensated_mps * sector.approach_rate_compensated_mps;
        EXPECT_NEAR(sector.approach_rate_compensated_mps, 0.0, tolerance_mps)
            << "frame " << k << " bearing " << sector.centre_bearing_rad << " against the previous frame "
            << against_previous;
      }
    }
    EXPECT_GE(checked, 5);       // interior nearest points, of 24 sector readings (frames 2–4)
    EXPECT_GE(checked_all, 20);  // readings with a compensated rate
    rms_mps[against_previous] = std::sqrt(sum_squares / std::max(checked_all, 1));
  }
  // Against the previous frame the sweep residual of the edge readings goes: 0.101 → 0.060 m/s
  // RMS when written (the camera's rise remains).
  std::printf("static scene, RMS of the fine sectors' compensated rates: %.3f m/s (point formula), "
              "%.3f m/s (against the previous frame)\n", rms_mps[0], rms_mps[1]);
  EXPECT_LT(rms_mps[1], 0.8 * rms_mps[0]);
}

// The per-pixel classification runs in the widest instruction set the CPU has; every set must
// give the same answers to the bit (lockstep runs are then the same on every machine), on the
// real frames and the analytic ones, with the labels and the column points of
// fine_rate_against_previous_frame, over a sequence (so the rates too).
// A camera facing backwards (yaw π): its fine sectors span the rear, across the ±π cut (their
// width used to come out negative, and no pixel found a sector).
TEST(DepthSectorProcessor, ARearFacingCameraSeesTheWallBehind) {
  AnalyticScene scene;
  scene.boxes.push_back(WallAhead(2.0));
  CameraMount forward = RobotKinect();
  const DepthFrame frame = RenderAnalytic(scene, {}, forward, 1.0);
  for (const double yaw : {std::numbers::pi, -2.8, 2.8}) {
    CameraMount mount = forward;
    mount.yaw_rad = yaw;
    DepthSectorProcessor processor;
    const PerceptionResult result = processor.Process(frame, mount);
    ASSERT_TRUE(result.ok()) << ToString(result.error);
    int obstacles = 0;
    for (const SectorReading& sector : result.fine_sectors) {
      EXPECT_GT(sector.half_angle_rad, 0.0) << "yaw " << yaw;
      obstacles += sector.status == SectorStatus::kObstacle;
    }
    EXPECT_EQ(obstacles, static_cast<int>(result.fine_sectors.size())) << "yaw " << yaw << ": the wall fills the view";
    // The sectors run right to left round the camera's heading.
    const double centre = result.fine_sectors[result.fine_sectors.size() / 2].centre_bearing_rad;
    EXPECT_LT(std::abs(std::remainder(centre - yaw, 2.0 * std::numbers::pi)), 0.1) << "yaw " << yaw;
  }
}

// The processor reads only its footprint: a frame whose other pixels are garbage gives the same
// answers to the bit, on the real TUM frame, a real sequence frame and an analytic room, with every
// kernel set (what lets an in-process run render only those pixels, launcher::InProcessOptions).
TEST(DepthSectorProcessor, ReadsNoPixelOutsideItsFootprint) {
  std::vector<std::pair<DepthFrame, CameraMount>> frames;
  const DepthLoadResult tum = LoadDepthPng(kRealDepthDir + "/tum_fr1_depth.png", kTumIntrinsics, 1.0 / 5000.0, 0.0);
  ASSERT_TRUE(tum.ok()) << tum.message;
  frames.push_back({tum.frame, CameraMount{0.0, 0.0, 1.2, 0.0, 0.0}});
  const DepthLoadResult redwood = LoadDepthPng(SequenceFrame(3), kRedwoodIntrinsics, 0.001, 0.0);
  ASSERT_TRUE(redwood.ok()) << redwood.message;
  frames.push_back({redwood.frame, CameraMount{0.0, 0.0, 1.0, 0.0, 0.3}});
  AnalyticScene scene;
  scene.boxes.push_back(WallAhead(1.5));
  frames.push_back({RenderAnalytic(scene, {}, RobotKinect(), 1.0), RobotKinect()});
  std::mt19937 rng(15);
  for (const auto& [frame, mount] : frames) {
    for (const DepthSectorProcessor::Kernels kernels :
         {DepthSectorProcessor::Kernels::kBaseline, DepthSectorProcessor::Kernels::kAvx2,
          DepthSectorProcessor::Kernels::kAvx512}) {
      PerceptionSettings settings;
      settings.robot_height_m = 1.5;
      DepthSectorProcessor full(settings), part(settings);
      full.set_kernels(kernels);
      part.set_kernels(kernels);
      const DepthSectorProcessor::GridFootprint footprint = part.FootprintFor(frame.width, frame.height);
      ASSERT_FALSE(footprint.rows.empty());
      ASSERT_FALSE(footprint.columns.empty());
      ASSERT_FALSE(footprint.thin_rows.empty());
      ASSERT_FALSE(footprint.thin_columns.empty());
      std::vector<std::uint8_t> read(frame.data.size());
      auto mark = [&](const std::vector<int>& rows, const std::vector<int>& columns) {
        for (const int v : rows)
          for (const int u : columns) read[static_cast<std::size_t>(v * frame.width + u)] = 1;
      };
      mark(footprint.rows, footprint.columns);
      mark(footprint.thin_rows, footprint.thin_columns);
      // The grid pixels and their four neighbours: 5 of every 64 at the default grid (stride 8).
      const auto read_count = static_cast<std::size_t>(std::count(read.begin(), read.end(), 1));
      EXPECT_LT(read_count * 10, frame.data.size()) << read_count << " pixels read";
      DepthFrame garbled = frame;
      for (std::size_t k = 0; k < read.size(); ++k)
        if (!read[k]) garbled.data[k] = static_cast<std::uint16_t>(rng());
      ASSERT_NE(garbled.data, frame.data);
      const EgoMotion ego{0.2, 0.1, true};
      for (int k = 0; k < 2; ++k) {  // twice: the rates too
        DepthFrame a = frame, b = garbled;
        a.stamp_s = b.stamp_s = 1.0 + 0.033 * k;
        const PerceptionResult ra = full.Process(a, mount, ego), rb = part.Process(b, mount, ego);
        ASSERT_TRUE(ra.ok()) << ToString(ra.error);
        EXPECT_TRUE(test::SameAnswers(ra, rb, cv::Mat(), cv::Mat())) << "kernels " << static_cast<int>(kernels);
      }
    }
  }
}

TEST(DepthSectorProcessor, EveryKernelSetGivesTheSameAnswersToTheBit) {
  struct Input {
    DepthFrame frame;
    CameraMount mount;
    EgoMotion ego;
  };
  std::vector<Input> inputs;
  const DepthLoadResult tum = LoadDepthPng(kRealDepthDir + "/tum_fr1_depth.png", kTumIntrinsics, 1.0 / 5000.0, 0.0, 640, 480);
  ASSERT_TRUE(tum.ok());
  inputs.push_back({tum.frame, RobotKinect(), {0.3, 0.2, true}});
  const TrajectoryLoadResult trajectory = LoadTrajectoryLog(kRealDepthDir + "/sequence/trajectory.log");
  ASSERT_TRUE(trajectory.ok());
  for (int k = 0; k < 5; ++k) {
    const DepthLoadResult loaded = LoadDepthPng(SequenceFrame(k), kRedwoodIntrinsics, 0.001, 0.0, 640, 480);
    ASSERT_TRUE(loaded.ok());
    const Eigen::Matrix4d& pose = trajectory.camera_to_world[static_cast<std::size_t>(k)];
    inputs.push_back({loaded.frame, CameraMount{0.0, 0.0, 1.2, 0.0, TrajectoryPitchDown(pose)}, {0.4, -0.3, true}});
  }
  AnalyticScene room;
  room.boxes.push_back({2.2, 2.4, -3.0, 3.0, 0.0, 2.5});    // wall
  room.boxes.push_back({1.5, 2.1, -0.6, 0.6, 0.70, 0.75});  // table top
  room.boxes.push_back({0.7, 1.0, 0.2, 0.5, 0.0, 1.7});     // person-sized box, near
  AnalyticCamera noisy;
  noisy.noise_at_1m_m = 0.0015;
  noisy.dropout_probability = 0.01;
  for (int k = 0; k < 4; ++k) inputs.push_back({RenderAnalytic(room, noisy, RobotKinect(), 0.0, 10 + k), RobotKinect(), {0.2, 0.5, true}});
  AnalyticCamera qvga = noisy;  // another grid stride
  qvga.width = 320;
  qvga.height = 240;
  inputs.push_back({RenderAnalytic(room, qvga, RobotKinect(), 0.0, 20), RobotKinect(), {0.2, 0.5, true}});

  int compared = 0;
  test::ForEachKernelPair([&](DepthSectorProcessor& baseline, DepthSectorProcessor& wide, const std::string& what) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      DepthFrame frame = inputs[i].frame;
      frame.stamp_s = static_cast<double>(i) / 30.0;
      PerceptionResult a, b;
      cv::Mat labels_a, labels_b;
      const bool with_labels = i % 2 == 0;  // both instances of the per-pixel loop
      wide.Process(frame, inputs[i].mount, inputs[i].ego, &a, with_labels ? &labels_a : nullptr);
      baseline.Process(frame, inputs[i].mount, inputs[i].ego, &b, with_labels ? &labels_b : nullptr);
      ASSERT_TRUE(a.ok()) << i;
      EXPECT_TRUE(test::SameAnswers(a, b, labels_a, labels_b)) << what << ", input " << i;
      ++compared;
    }
  });
  std::printf("%d frames compared with the baseline kernels\n", compared);
}

}  // namespace
}  // namespace swarmcare::perception
