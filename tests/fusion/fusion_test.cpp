// Tests of swarmcare::fusion::SectorFusion: nearest fresh source wins, staleness per source,
// rates from the winning source, and the dining-table case through the real perception path.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../perception/analytic_scene.h"
#include "swarmcare/fusion/sector_fusion.h"
#include "swarmcare/perception/depth_processor.h"

namespace swarmcare::fusion {
namespace {

using perception::PerceptionResult;
using perception::SectorStatus;

constexpr double kInf = std::numeric_limits<double>::infinity();

ProximityRanges AllProximity(double range_m, double stamp_s) {
  ProximityRanges ranges;
  for (ProximityRange& r : ranges) r = {range_m, true, stamp_s};
  return ranges;
}

// A Kinect result with sectors 1 and 2 at the given status and range (0 and 3 out of view).
PerceptionResult KinectResult(double stamp_s, SectorStatus status, double range_m) {
  PerceptionResult result;
  result.stamp_s = stamp_s;
  for (int i = 0; i < 4; ++i) {
    perception::SectorReading& s = result.proximity_sectors[static_cast<std::size_t>(i)];
    s.status = (i == 1 || i == 2) ? status : SectorStatus::kOutsideFieldOfView;
    if (s.status == SectorStatus::kObstacle) {
      s.range_m = range_m;
      s.rate_valid = s.compensated_rate_valid = true;
      s.approach_rate_raw_mps = -0.7;
      s.approach_rate_compensated_mps = -0.2;
    }
  }
  return result;
}

TEST(SectorFusionSettings, BadFieldNamed) {
  SectorFusionSettings settings;
  EXPECT_FALSE(settings.Validate().has_value());
  settings.kinect_max_age_s = 0.0;
  ASSERT_TRUE(settings.Validate().has_value());
  EXPECT_NE(settings.Validate()->find("kinect_max_age_s"), std::string::npos);
  EXPECT_THROW(SectorFusion{settings}, std::invalid_argument);
  settings = {};
  settings.proximity_rate.clip_mps = -1.0;
  EXPECT_NE(settings.Validate().value_or("").find("proximity_rate.clip_mps"), std::string::npos);
}

TEST(SectorFusion, NearerFreshSourceWinsAndReportsItsRate) {
  SectorFusion fusion;
  const perception::EgoMotion ego{0.5, 0.0, true};
  PerceptionResult kinect = KinectResult(0.99, SectorStatus::kObstacle, 0.8);
  FusedRanges out = fusion.Fuse(1.0, AllProximity(1.0, 0.995), &kinect, ego);
  for (int i : {1, 2}) {
    const FusedRange& f = out[static_cast<std::size_t>(i)];
    ASSERT_TRUE(f.valid);
    EXPECT_EQ(f.source, RangeSource::kKinect);
    EXPECT_DOUBLE_EQ(f.range_m, 0.8);
    EXPECT_DOUBLE_EQ(f.stamp_s, 0.99);
    ASSERT_TRUE(f.rate_valid);
    EXPECT_DOUBLE_EQ(f.approach_rate_mps, -0.2);  // compensated by default
    EXPECT_DOUBLE_EQ(f.approach_rate_raw_mps, -0.7);
  }
  // Side sensors: the Kinect cannot see them, proximity only.
  EXPECT_EQ(out[0].source, RangeSource::kProximity);
  EXPECT_FALSE(out[0].kinect_fresh);
  EXPECT_DOUBLE_EQ(out[0].range_m, 1.0);

  // Proximity nearer: it wins (first sample: no rate yet, reported as such).
  SectorFusion fusion2;
  out = fusion2.Fuse(1.0, AllProximity(0.5, 0.995), &kinect, ego);
  EXPECT_EQ(out[1].source, RangeSource::kProximity);
  EXPECT_DOUBLE_EQ(out[1].range_m, 0.5);
  EXPECT_FALSE(out[1].rate_valid);
  EXPECT_EQ(out[1].approach_rate_mps, 0.0);

  SectorFusionSettings raw_settings;
  raw_settings.use_compensated_rate = false;
  SectorFusion raw_fusion(raw_settings);
  out = raw_fusion.Fuse(1.0, AllProximity(1.0, 0.995), &kinect, ego);
  EXPECT_DOUBLE_EQ(out[1].approach_rate_mps, -0.7);
}

TEST(SectorFusion, StaleOrBadSourcesAreDroppedAndNoneMeansInvalid) {
  SectorFusion fusion;
  const perception::EgoMotion ego;
  PerceptionResult kinect = KinectResult(0.8, SectorStatus::kObstacle, 0.8);  // 0.2 s old: stale
  FusedRanges out = fusion.Fuse(1.0, AllProximity(1.2, 0.99), &kinect, ego);
  EXPECT_FALSE(out[1].kinect_fresh);
  EXPECT_EQ(out[1].source, RangeSource::kProximity);
  EXPECT_DOUBLE_EQ(out[1].range_m, 1.2);

  // Both stale: invalid, never the old value.
  out = fusion.Fuse(2.0, AllProximity(1.2, 0.99), &kinect, ego);
  for (const FusedRange& f : out) {
    EXPECT_FALSE(f.valid);
    EXPECT_EQ(f.source, RangeSource::kNone);
    EXPECT_TRUE(std::isinf(f.range_m));
  }
  // A rejected Kinect frame is not a source even when recent.
  PerceptionResult rejected = KinectResult(1.99, SectorStatus::kObstacle, 0.8);
  rejected.error = perception::FrameError::kAllInvalid;
  out = fusion.Fuse(2.0, AllProximity(1.2, 1.0), &rejected, ego);
  EXPECT_FALSE(out[1].valid);
  // Kinect "no data" is not a source either.
  PerceptionResult no_data = KinectResult(1.99, SectorStatus::kNoData, 0.0);
  out = fusion.Fuse(2.0, AllProximity(1.2, 1.0), &no_data, ego);
  EXPECT_FALSE(out[1].valid);
  // Invalid, NaN or future proximity samples are not fresh.
  ProximityRanges bad = AllProximity(1.0, 2.0);
  bad[0].valid = false;
  bad[1].range_m = std::nan("");
  bad[2].stamp_s = 2.5;  // 0.5 s in the future
  bad[3].stamp_s = std::nan("");
  out = fusion.Fuse(2.0, bad, nullptr, ego);
  for (const FusedRange& f : out) EXPECT_FALSE(f.valid);
}

TEST(SectorFusion, AnObstacleTooCloseForTheKinectIsCoveredByTheProximitySensor) {
  SectorFusion fusion;  // kinect_min_range_m 0.6
  const perception::EgoMotion ego{0.0, 0.0, true};
  const PerceptionResult blind = KinectResult(0.99, SectorStatus::kNoData, 0.0);
  // A wall 0.3 m ahead: no valid pixel, the proximity sensors see it.
  FusedRanges out = fusion.Fuse(1.0, AllProximity(0.3, 0.995), &blind, ego);
  for (int i : {1, 2}) {
    const FusedRange& r = out[static_cast<std::size_t>(i)];
    EXPECT_FALSE(r.kinect_fresh) << i;
    EXPECT_TRUE(r.kinect_covered) << i;
    EXPECT_TRUE(r.valid) << i;
    EXPECT_EQ(r.source, RangeSource::kProximity) << i;
    EXPECT_DOUBLE_EQ(r.range_m, 0.3) << i;
  }
  // Nothing near the proximity sensors: a blind Kinect is not covered (a failed camera, or a
  // view it cannot resolve).
  SectorFusion fresh;
  out = fresh.Fuse(1.0, AllProximity(kInf, 0.995), &blind, ego);
  EXPECT_FALSE(out[1].kinect_covered);
  out = fresh.Fuse(1.0, AllProximity(0.7, 0.995), &blind, ego);
  EXPECT_FALSE(out[1].kinect_covered);
  // A fresh Kinect view is covered as it is.
  const PerceptionResult seeing = KinectResult(0.99, SectorStatus::kObstacle, 1.2);
  out = fresh.Fuse(1.0, AllProximity(kInf, 0.995), &seeing, ego);
  EXPECT_TRUE(out[2].kinect_covered);
}

TEST(SectorFusion, NothingInRangeIsValidAndClear) {
  SectorFusion fusion;
  PerceptionResult kinect = KinectResult(0.99, SectorStatus::kClear, 0.0);
  SectorFusionSettings settings;
  settings.proximity_clear_range_m = 2.0;
  SectorFusion clipped(settings);
  const FusedRanges out = clipped.Fuse(1.0, AllProximity(2.0, 0.995), &kinect, {});  // 2.0 = "no echo"
  for (const FusedRange& f : out) {
    ASSERT_TRUE(f.valid);
    EXPECT_TRUE(std::isinf(f.range_m));
    EXPECT_TRUE(f.rate_valid);
    EXPECT_EQ(f.approach_rate_mps, 0.0);
  }
  const FusedRanges kinect_only = fusion.Fuse(1.0, AllProximity(1.0, 0.5), &kinect, {});
  EXPECT_TRUE(kinect_only[1].valid);
  EXPECT_EQ(kinect_only[1].source, RangeSource::kKinect);
  EXPECT_TRUE(std::isinf(kinect_only[1].range_m));
  EXPECT_FALSE(kinect_only[0].valid);  // side sensor stale, Kinect cannot see it
}

// Proximity ḋ: 20 ms low-pass of the finite difference at 50 Hz; a static wall while driving at
// 0.5 m/s reads −0.5 m/s raw and ≈ 0 compensated.
TEST(SectorFusion, ProximityRateIsFilteredAndEgoCompensated) {
  SectorFusion fusion;
  const perception::EgoMotion ego{0.5, 0.0, true};
  FusedRanges out;
  for (int k = 0; k <= 15; ++k) {
    const double t = k * 0.02;
    out = fusion.Fuse(t, AllProximity(1.5 - 0.5 * t, t), nullptr, ego);
  }
  for (int i : {1, 2}) {
    const FusedRange& f = out[static_cast<std::size_t>(i)];
    ASSERT_TRUE(f.rate_valid);
    EXPECT_NEAR(f.approach_rate_raw_mps, -0.5, 1e-6);
    EXPECT_NEAR(f.approach_rate_compensated_mps, 0.0, 1e-6);
  }
  // The side sensors look sideways: driving ahead causes no range change there (ego term 0), so
  // the same −0.5 m/s that these samples show is a real approach and stays after compensation.
  EXPECT_NEAR(out[0].approach_rate_raw_mps, -0.5, 1e-6);
  EXPECT_NEAR(out[0].approach_rate_compensated_mps, -0.5, 1e-6);
  // The same sample fed twice does not count as a new derivative sample.
  const FusedRanges again = fusion.Fuse(0.31, AllProximity(1.5 - 0.5 * 0.3, 0.3), nullptr, ego);
  EXPECT_DOUBLE_EQ(again[1].approach_rate_raw_mps, out[1].approach_rate_raw_mps);
}

// A dining table 1.5 m ahead: the proximity rays (0.1 m above the floor) pass between its legs
// and see nothing; the Kinect sees the top; the fusion reports the table from the Kinect.
TEST(SectorFusion, TableSeenOnlyByKinectIsReported) {
  test::AnalyticScene scene;
  scene.boxes.push_back(test::Box{1.65, 2.85, -0.6, 0.6, 0.70, 0.75});  // top
  for (double x : {1.65, 2.80}) {
    for (double y : {-0.6, 0.55}) scene.boxes.push_back(test::Box{x, x + 0.05, y, y + 0.05, 0.0, 0.70});
  }
  const CameraMount mount{0.1, 0.0, 0.8, 0.0, 15.0 * std::numbers::pi / 180.0};
  test::AnalyticCamera camera;
  camera.noise_at_1m_m = 0.0015;
  camera.dropout_probability = 0.01;
  perception::DepthSectorProcessor processor;
  const PerceptionResult kinect = processor.Process(test::RenderAnalytic(scene, camera, mount, 1.0, 4), mount);
  ASSERT_TRUE(kinect.ok());
  // Proximity rays from (0.15, ±0.15) straight ahead at y = ±0.15 miss the legs at y ≈ ±0.6.
  for (double y : {-0.15, 0.15}) {
    for (const test::Box& box : scene.boxes) {
      const bool blocks = box.z_min <= 0.1 && box.z_max >= 0.1 && box.y_min <= y && box.y_max >= y;
      EXPECT_FALSE(blocks) << "a leg blocks the ray at y = " << y;
    }
  }
  SectorFusion fusion;
  const FusedRanges out = fusion.Fuse(1.01, AllProximity(kInf, 1.0), &kinect, {});
  for (int i : {1, 2}) {
    const FusedRange& f = out[static_cast<std::size_t>(i)];
    ASSERT_TRUE(f.valid);
    EXPECT_EQ(f.source, RangeSource::kKinect);
    EXPECT_NEAR(f.range_m, 1.5, 0.02);
  }
}

}  // namespace
}  // namespace swarmcare::fusion
