// Perception on scenes rendered by swarmcare::world's Kinect model (noise σ = 1.5 mm·(z/1 m)²,
// 1 % speckle dropouts), with known answers (issue 3, "Tests"). Perception itself does not
// depend on world; only this test links both.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "same_answers.h"

#include "swarmcare/fusion/sector_fusion.h"
#include "swarmcare/perception/depth_processor.h"
#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/example_scenes.h"
#include "swarmcare/world/scene.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::perception {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSensorX = 0.15;  // PaperProximityLayout(0.15): sensors 1, 2 at x = 0.15

// Kinect on a 0.8 m mast 0.1 m ahead of the axle, 15° down.
CameraMount RobotKinect() { return CameraMount{0.1, 0.0, 0.8, 0.0, 15.0 * kPi / 180.0}; }

double KinectSigma(double range_m) { return 0.0015 * range_m * range_m; }

world::Scene WallScene(double wall_x_m) {
  world::Scene scene;
  scene.AddWall({wall_x_m, -4.0}, {wall_x_m, 4.0}, 2.5);
  return scene;
}

// World proximity readings → fusion input: "no echo" is a valid "nothing in range" there.
fusion::ProximityRanges ToFusion(const world::ProximityReadings& readings, double stamp_s) {
  fusion::ProximityRanges out;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const bool no_echo = readings[i].status == world::ProximityReading::Status::kNoEcho;
    out[i] = {no_echo ? std::numeric_limits<double>::infinity() : readings[i].range_m,
              no_echo || readings[i].valid, stamp_s};
  }
  return out;
}

// A wall 2 m ahead reads 2.0 m within the noise bound in both front sectors; the floor alone
// reads as no obstacle — at 640×480 and at 320×240.
TEST(PerceptionOnRenderedScenes, WallTwoMetresAheadAndFloorAtBothResolutions) {
  for (const world::KinectModel& model : {world::KinectModel{}, world::KinectQvgaModel()}) {
    world::DepthRenderer renderer(model, 42);
    DepthSectorProcessor processor;
    DepthFrame frame;
    renderer.Render(WallScene(kSensorX + 2.0), {}, RobotKinect(), 0.0, &frame);
    PerceptionResult result = processor.Process(frame, RobotKinect());
    ASSERT_TRUE(result.ok()) << ToString(result.error);
    for (int i : {1, 2}) {
      const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
      ASSERT_EQ(sector.status, SectorStatus::kObstacle) << model.width;
      EXPECT_NEAR(sector.range_m, 2.0, 3.0 * KinectSigma(2.0)) << model.width << " sensor " << i;
    }
    renderer.Render(world::Scene{}, {}, RobotKinect(), 1.0, &frame);
    cv::Mat labels;
    processor.Process(frame, RobotKinect(), {}, &result, &labels);
    ASSERT_TRUE(result.ok());
    EXPECT_EQ(result.stats.obstacle_pixels, 0) << model.width;
    EXPECT_GT(result.stats.floor_pixels, result.stats.grid_pixels / 2) << model.width;
    for (int i : {1, 2}) {
      EXPECT_EQ(result.proximity_sectors[static_cast<std::size_t>(i)].status, SectorStatus::kClear);
    }
    for (const SectorReading& sector : result.fine_sectors) EXPECT_EQ(sector.status, SectorStatus::kClear);
  }
}

// A dining table (top 0.70–0.75 m on four legs) across the path, 1.5 m ahead: the proximity rays
// at 0.1 m pass between the legs, the Kinect sees the top, and the fusion reports the table.
TEST(PerceptionOnRenderedScenes, DiningTableFoundByKinectMissedByProximity) {
  world::Scene scene;
  // Long side (1.2 m) across the path: yaw 90°, so its 0.6 m width runs along x.
  scene.AddTable(world::DiningTable({kSensorX + 1.5 + 0.3, 0.0}, kPi / 2.0));
  // The proximity rays at 0.1 m see nothing up to 5 m: they pass between the legs.
  for (const ProximityMount& m : PaperProximityLayout(0.15)) {
    if (m.heading_rad != 0.0) continue;
    EXPECT_FALSE(scene.CastRay({m.x_m, m.y_m}, {1.0, 0.0}, 0.1, 5.0).hit) << "ray at y = " << m.y_m;
  }
  world::ProximitySensors proximity(world::ProximityModel{}, 5);
  const world::ProximityReadings readings = proximity.Read(scene, {}, -1);
  EXPECT_EQ(readings[1].status, world::ProximityReading::Status::kNoEcho);
  EXPECT_EQ(readings[2].status, world::ProximityReading::Status::kNoEcho);

  world::DepthRenderer renderer(world::KinectModel{}, 7);
  DepthFrame frame;
  renderer.Render(scene, {}, RobotKinect(), 1.0, &frame);
  DepthSectorProcessor processor;
  const PerceptionResult kinect = processor.Process(frame, RobotKinect());
  ASSERT_TRUE(kinect.ok());
  for (int i : {1, 2}) {
    const SectorReading& sector = kinect.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_EQ(sector.status, SectorStatus::kObstacle);
    EXPECT_NEAR(sector.range_m, 1.5, 0.02);
  }
  fusion::SectorFusion fusion;
  const fusion::FusedRanges fused = fusion.Fuse(1.01, ToFusion(readings, 1.0), &kinect, {});
  for (int i : {1, 2}) {
    const fusion::FusedRange& f = fused[static_cast<std::size_t>(i)];
    ASSERT_TRUE(f.valid);
    EXPECT_EQ(f.source, fusion::RangeSource::kKinect);
    EXPECT_NEAR(f.range_m, 1.5, 0.02);
  }
  // Without the Kinect the fusion would have seen a free path.
  const fusion::FusedRanges proximity_only = fusion::SectorFusion{}.Fuse(1.01, ToFusion(readings, 1.0), nullptr, {});
  EXPECT_TRUE(std::isinf(proximity_only[1].range_m));
}

// A table leg (5 cm square, 0.7 m tall) 0.25 m ahead of the camera, nearer than it ranges: its
// grid columns read 0 from top to bottom while the floor beside it is valid, so the fine sectors
// it fills read kTooClose (and no others); 1 m ahead it is an obstacle at its range; with the
// rule off it is not seen at all; a frame with nothing valid is rejected, not "too close".
TEST(PerceptionOnRenderedScenes, ALegNearerThanTheCameraRangesReadsTooCloseInItsFineSectors) {
  const CameraMount mount = world::PaperKinectMount();
  auto leg_at = [&](double ahead_of_camera_m, PerceptionSettings settings) {
    world::Scene scene;
    world::BoxSpec leg;
    leg.centre_m = {mount.x_m + ahead_of_camera_m, 0.0};
    leg.length_m = leg.width_m = 0.05;
    leg.z_max_m = 0.7;
    scene.AddBox(leg);
    world::DepthRenderer renderer(world::KinectModel{}, 11);
    DepthFrame frame;
    renderer.Render(scene, {}, mount, 0.0, &frame);
    DepthSectorProcessor processor(settings);
    return processor.Process(frame, mount);
  };
  const PerceptionResult near = leg_at(0.25, {});
  ASSERT_TRUE(near.ok()) << ToString(near.error);
  int too_close = 0;
  for (const SectorReading& sector : near.fine_sectors) {
    if (sector.status != SectorStatus::kTooClose) continue;
    ++too_close;
    EXPECT_LT(std::abs(sector.centre_bearing_rad), 0.15) << "only the sectors round the leg's bearing";
    EXPECT_TRUE(std::isnan(sector.range_m));
    EXPECT_FALSE(sector.rate_valid);
  }
  EXPECT_GE(too_close, 1);
  EXPECT_LE(too_close, 2);  // the leg subtends ±5.7°, a sector 7.1°

  const PerceptionResult far = leg_at(1.0, {});
  ASSERT_TRUE(far.ok());
  double nearest_m = INFINITY;
  for (const SectorReading& sector : far.fine_sectors) {
    EXPECT_NE(sector.status, SectorStatus::kTooClose);
    if (sector.status == SectorStatus::kObstacle) nearest_m = std::min(nearest_m, sector.range_m);
  }
  EXPECT_NEAR(nearest_m, 0.975, 0.03);  // its near face, from the camera's floor projection

  PerceptionSettings off;
  off.near_blank_sector_share = 0.0;
  for (const SectorReading& sector : leg_at(0.25, off).fine_sectors) EXPECT_NE(sector.status, SectorStatus::kTooClose);

  // A wall 0.3 m ahead fills the whole view: every pixel 0, the frame is rejected as a dead camera.
  world::DepthRenderer renderer(world::KinectModel{}, 12);
  DepthFrame frame;
  renderer.Render(WallScene(mount.x_m + 0.3), {}, mount, 0.0, &frame);
  DepthSectorProcessor processor;
  const PerceptionResult wall = processor.Process(frame, mount);
  EXPECT_EQ(wall.error, FrameError::kAllInvalid);
  for (const SectorReading& sector : wall.fine_sectors) EXPECT_NE(sector.status, SectorStatus::kTooClose);
}

// A person walking at 1 m/s towards the robot: ḋ ≈ −1 m/s within 0.1 m/s after 0.3 s of frames.
TEST(PerceptionOnRenderedScenes, PersonWalkingTowardsRobotGivesMinusOneMetrePerSecond) {
  world::Scene scene;
  const double radius_m = 0.25;
  const int person = scene.AddCylinder(world::BodyKind::kPasserBy, {3.2, 0.0}, radius_m, 1.7);
  world::DepthRenderer renderer(world::KinectModel{}, 11);
  DepthSectorProcessor processor;
  const EgoMotion still{0.0, 0.0, true};
  DepthFrame frame;
  PerceptionResult result;
  for (int k = 0; k <= 9; ++k) {  // 10 frames at 30 Hz = 0.3 s
    const double t = k / 30.0;
    scene.SetCylinderState(person, {3.2 - 1.0 * t, 0.0}, {-1.0, 0.0});
    renderer.Render(scene, {}, RobotKinect(), t, &frame);
    processor.Process(frame, RobotKinect(), still, &result);
    ASSERT_TRUE(result.ok());
  }
  for (int i : {1, 2}) {
    const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_EQ(sector.status, SectorStatus::kObstacle);
    // Nearest surface point from the sensor at (0.15, ±0.15): |centre − mount| − r.
    const double centre_x = 3.2 - 0.3;
    EXPECT_NEAR(sector.range_m, std::hypot(centre_x - kSensorX, 0.15) - radius_m, 0.03);
    ASSERT_TRUE(sector.rate_valid && sector.compensated_rate_valid);
    EXPECT_NEAR(sector.approach_rate_raw_mps, -1.0, 0.1) << "sensor " << i;
    EXPECT_NEAR(sector.approach_rate_compensated_mps, -1.0, 0.1) << "sensor " << i;
  }
}

// A static wall seen from a robot driving at 0.5 m/s: ≈ −0.5 m/s raw, ≈ 0 ego-compensated.
TEST(PerceptionOnRenderedScenes, StaticWallWhileDrivingRawVersusCompensated) {
  const world::Scene scene = WallScene(3.0);
  world::DepthRenderer renderer(world::KinectModel{}, 13);
  DepthSectorProcessor processor;
  const EgoMotion driving{0.5, 0.0, true};
  DepthFrame frame;
  PerceptionResult result;
  for (int k = 0; k <= 9; ++k) {
    const double t = k / 30.0;
    renderer.Render(scene, Pose2D{0.5 * t, 0.0, 0.0}, RobotKinect(), t, &frame);
    processor.Process(frame, RobotKinect(), driving, &result);
    ASSERT_TRUE(result.ok());
  }
  for (int i : {1, 2}) {
    const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_TRUE(sector.rate_valid && sector.compensated_rate_valid);
    EXPECT_NEAR(sector.approach_rate_raw_mps, -0.5, 0.05) << "sensor " << i;
    EXPECT_NEAR(sector.approach_rate_compensated_mps, 0.0, 0.05) << "sensor " << i;
  }
}

// Turning on the spot (ω = 0.5 rad/s) in front of a wall: the off-centre sensors swing towards
// (sensor 1, right) or away from (sensor 2, left) the wall, ḋ_raw = ∓L·ω·(cos φ ∓ sin φ) ≈ ∓0.07
// m/s, and the yaw term of ḋ_ego cancels it.
TEST(PerceptionOnRenderedScenes, TurningInPlaceYawTermCancelsMountSwing) {
  const world::Scene scene = WallScene(2.5);
  world::DepthRenderer renderer(world::KinectModel{}, 19);
  DepthSectorProcessor processor;
  const double yaw_rate_radps = 0.5;
  const EgoMotion turning{0.0, yaw_rate_radps, true};
  DepthFrame frame;
  PerceptionResult result;
  double heading_rad = 0.0;
  for (int k = 0; k <= 9; ++k) {
    const double t = k / 30.0;
    heading_rad = yaw_rate_radps * t;
    renderer.Render(scene, Pose2D{0.0, 0.0, heading_rad}, RobotKinect(), t, &frame);
    processor.Process(frame, RobotKinect(), turning, &result);
    ASSERT_TRUE(result.ok());
  }
  // Sensor mount (0.15, ∓0.15) in the world: x = 0.15·cos φ ± 0.15·sin φ; range = 2.5 − x.
  const double swing_mps = 0.15 * yaw_rate_radps;
  const double expected_raw[2] = {-swing_mps * (std::cos(heading_rad) - std::sin(heading_rad)),
                                  swing_mps * (std::cos(heading_rad) + std::sin(heading_rad))};
  for (int i : {1, 2}) {
    const SectorReading& sector = result.proximity_sectors[static_cast<std::size_t>(i)];
    ASSERT_TRUE(sector.rate_valid && sector.compensated_rate_valid);
    EXPECT_NEAR(sector.approach_rate_raw_mps, expected_raw[i - 1], 0.03) << "sensor " << i;
    EXPECT_NEAR(sector.approach_rate_compensated_mps, 0.0, 0.03) << "sensor " << i;
  }
}

TEST(PerceptionOnRenderedScenes, InvalidFramesRejectedWithTheRightError) {
  world::DepthRenderer renderer(world::KinectModel{}, 17);
  DepthFrame good;
  renderer.Render(WallScene(2.0), {}, RobotKinect(), 1.0, &good);
  {
    DepthSectorProcessor processor;
    DepthFrame f = good;
    f.data.resize(f.data.size() / 2);
    EXPECT_EQ(processor.Process(f, RobotKinect()).error, FrameError::kBadSize);
  }
  {
    DepthSectorProcessor processor;
    DepthFrame f = good;
    f.intrinsics.fx_px = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(processor.Process(f, RobotKinect()).error, FrameError::kBadIntrinsics);
  }
  {
    DepthSectorProcessor processor;
    EXPECT_TRUE(processor.Process(good, RobotKinect()).ok());
    DepthFrame older = good;
    older.stamp_s = 0.9;
    const PerceptionResult rejected = processor.Process(older, RobotKinect());
    EXPECT_EQ(rejected.error, FrameError::kNonMonotonicTimestamp);
    EXPECT_EQ(rejected.proximity_sectors[1].status, SectorStatus::kNoData);
  }
  {
    // Camera tilted up at an empty world: no floor, nothing within 4.5 m, every pixel 0.
    DepthSectorProcessor processor;
    DepthFrame sky;
    CameraMount up = RobotKinect();
    up.pitch_down_rad = -40.0 * kPi / 180.0;
    renderer.Render(world::Scene{}, {}, up, 2.0, &sky);
    EXPECT_EQ(processor.Process(sky, up).error, FrameError::kAllInvalid);
  }
}

// Determinism: the same seed renders identical frames and perception gives identical answers.
TEST(PerceptionOnRenderedScenes, SameSeedSameFramesSameAnswers) {
  world::Scene scene = WallScene(2.5);
  scene.AddTable(world::DiningTable({1.6, 0.8}, 0.0));
  world::DepthRenderer a(world::KinectModel{}, 99), b(world::KinectModel{}, 99);
  DepthFrame fa, fb;
  a.Render(scene, {}, RobotKinect(), 0.0, &fa);
  b.Render(scene, {}, RobotKinect(), 0.0, &fb);
  ASSERT_EQ(fa.data, fb.data);
  DepthSectorProcessor pa, pb;
  const PerceptionResult ra = pa.Process(fa, RobotKinect()), rb = pb.Process(fb, RobotKinect());
  for (std::size_t k = 0; k < ra.fine_sectors.size(); ++k) {
    EXPECT_EQ(ra.fine_sectors[k].status, rb.fine_sectors[k].status);
    if (ra.fine_sectors[k].status == SectorStatus::kObstacle) {
      EXPECT_EQ(ra.fine_sectors[k].range_m, rb.fine_sectors[k].range_m);
    }
  }
}

// What the fine sectors read while the robot turns on the spot at `yaw_rate_radps` from
// `heading0_rad` for `frames` frames at 30 Hz (the simulator's Kinect mount), a person at
// `person` (a cylinder of the scene) walking at `person_velocity` if given.
struct TurningRun {
  int readings = 0;                   // obstacle readings nearer than 0.75 m with a compensated rate
  double fastest_approach_mps = 0.0;  // the most negative compensated rate among them
  double fastest_in_stop_band_mps = 0.0;  // of those nearer than 0.55 m (the moving-obstacle stop's)
};
TurningRun TurnBeside(world::Scene& scene, double heading0_rad, double yaw_rate_radps, int frames,
                      bool against_previous_frame, int person = -1, Vec2 person_at = {},
                      Vec2 person_velocity = {}) {
  PerceptionSettings settings;
  settings.fine_rate_against_previous_frame = against_previous_frame;
  // (The rates are what is measured here. With the near-object rule the sectors the parked robot
  // fills nearer than the camera ranges read kTooClose, without a rate, which removes the
  // artefact as well: ALegNearerThanTheCameraRangesReadsTooCloseInItsFineSectors.)
  settings.near_blank_sector_share = 0.0;
  DepthSectorProcessor processor(settings);
  world::DepthRenderer renderer(world::KinectModel{}, 23);
  const CameraMount mount = world::PaperKinectMount();
  const EgoMotion turning{0.0, yaw_rate_radps, true};
  DepthFrame frame;
  PerceptionResult result;
  TurningRun run;
  for (int k = 0; k < frames; ++k) {
    const double t = k / 30.0;
    if (person >= 0) scene.SetCylinderState(person, person_at + t * person_velocity, person_velocity);
    renderer.Render(scene, Pose2D{0.0, 0.0, heading0_rad + yaw_rate_radps * t}, mount, t, &frame);
    processor.Process(frame, mount, turning, &result);
    EXPECT_TRUE(result.ok());
    if (k < 3) continue;  // the rate filter settles
    for (const SectorReading& sector : result.fine_sectors) {
      if (sector.status != SectorStatus::kObstacle || !sector.compensated_rate_valid || sector.range_m > 0.75)
        continue;
      ++run.readings;
      run.fastest_approach_mps = std::min(run.fastest_approach_mps, sector.approach_rate_compensated_mps);
      if (sector.range_m < 0.55)
        run.fastest_in_stop_band_mps = std::min(run.fastest_in_stop_band_mps, sector.approach_rate_compensated_mps);
    }
  }
  return run;
}

// Turning on the spot at 1.5 rad/s beside a parked robot (a 0.2 m disc, 0.3 m from the body): its
// round side sweeps across the fine sectors at the camera's near limit. The point formula of the
// ego term reads that as an approach of 1.1 m/s; the robot node's moving-obstacle stop fires at
// 0.25 m/s within 0.55 m of the camera, and a new leader stood 9 s beside the killed one so.
// Against the previous frame it reads static there (renderer seeds 1–10: the worst frame within
// 0.55 m −0.03 to −0.27 m/s, −0.24 or faster in 3 of 10; 0.75 m away, on the parked robot's top,
// −0.22 to −0.28), at the price of fewer readings with a rate (46 of 84 at this seed): rays that
// see the parked robot in one frame only have none.
TEST(PerceptionOnRenderedScenes, TurningBesideAParkedRobotReadsStaticAgainstThePreviousFrame) {
  world::Scene parked;
  parked.AddCylinder(world::BodyKind::kRobot, {0.7, 0.0}, 0.2, 0.4);
  const TurningRun point = TurnBeside(parked, -0.5, 1.5, 21, false);
  const TurningRun against = TurnBeside(parked, -0.5, 1.5, 21, true);
  std::printf("turning at 1.5 rad/s beside a parked robot, the fastest approach read within 0.55 / 0.75 m: "
              "%.3f / %.3f m/s (point formula, %d readings), %.3f / %.3f m/s (against the previous frame, "
              "%d readings)\n",
              point.fastest_in_stop_band_mps, point.fastest_approach_mps, point.readings,
              against.fastest_in_stop_band_mps, against.fastest_approach_mps, against.readings);
  EXPECT_LT(point.fastest_in_stop_band_mps, -0.5);  // the artefact, without the comparison
  ASSERT_GE(against.readings, 30);
  EXPECT_GT(against.fastest_in_stop_band_mps, -0.25);
  EXPECT_GT(against.fastest_approach_mps, -0.3);
}

// What does move is still seen: a person walking at 1 m/s at a robot that turns at 1 rad/s, and
// one walking into a standing robot's stop band (0.5-0.55 m from the camera, where the camera's
// near limit cuts her off), read at about her speed against the previous frame.
TEST(PerceptionOnRenderedScenes, APersonWalkingInReadsHerSpeedAgainstThePreviousFrame) {
  world::Scene walking;
  const int person = walking.AddCylinder(world::BodyKind::kPasserBy, {1.6, 0.0}, 0.25, 1.7);
  const TurningRun meeting = TurnBeside(walking, -0.3, 1.0, 21, true, person, {1.6, 0.0}, {-1.0, 0.0});
  std::printf("turning at 1.0 rad/s while a person walks in at 1 m/s: fastest approach read %.3f m/s\n",
              meeting.fastest_approach_mps);
  EXPECT_LT(meeting.fastest_approach_mps, -0.8);

  world::Scene in;
  const int her = in.AddCylinder(world::BodyKind::kPasserBy, {1.6, 0.05}, 0.25, 1.7);
  PerceptionSettings settings;
  settings.fine_rate_against_previous_frame = true;
  DepthSectorProcessor processor(settings);
  world::DepthRenderer renderer(world::KinectModel{}, 29);
  const CameraMount mount = world::PaperKinectMount();
  DepthFrame frame;
  PerceptionResult result;
  std::vector<double> fastest_per_frame;  // of the frames with a sector nearer than 0.55 m
  for (int k = 0; k < 40; ++k) {
    const double t = k / 30.0;
    in.SetCylinderState(her, Vec2{1.6 - 1.0 * t, 0.05}, Vec2{-1.0, 0.0});
    renderer.Render(in, Pose2D{}, mount, t, &frame);
    processor.Process(frame, mount, EgoMotion{0.0, 0.0, true}, &result);
    double fastest = 0.0;
    bool in_band = false;
    for (const SectorReading& sector : result.fine_sectors) {
      if (sector.status != SectorStatus::kObstacle || sector.range_m >= 0.55) continue;
      in_band = true;
      if (sector.compensated_rate_valid) fastest = std::min(fastest, sector.approach_rate_compensated_mps);
    }
    if (in_band) fastest_per_frame.push_back(fastest);
  }
  // She enters the band at her speed: the stop fires on the first frames (it then holds 0.5 s).
  // Once she is nearer than the camera sees, the last frames may have no rate left.
  ASSERT_GE(fastest_per_frame.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(fastest_per_frame[i], -0.8) << "band frame " << i;
}

// The kernel sets on the simulator's frames: setup h seen from the follower and from random
// viewpoints (people, robots, tables, walls; 640×480 and 320×240), as a sequence so that the rates
// are compared too, with and without the fine sectors' comparison with the previous frame.
TEST(PerceptionOnRenderedScenes, EveryKernelSetGivesTheSameAnswersToTheBit) {
  world::SetupHSnapshot h = world::BuildSetupHSnapshot();
  int compared = 0;
  for (const world::KinectModel& model : {world::KinectModel{}, world::KinectQvgaModel()}) {
    test::ForEachKernelPair([&](DepthSectorProcessor& baseline, DepthSectorProcessor& wide, const std::string& what) {
      world::DepthRenderer renderer(model, 7);
      std::mt19937_64 rng(20261215);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const CameraMount mount = world::PaperKinectMount();
      for (int i = 0; i < 12; ++i) {
        // Half the frames a robot driving on from the follower's pose, half random viewpoints.
        Pose2D pose = h.follower_pose;
        pose.x_m += 0.02 * i * std::cos(pose.heading_rad);
        pose.y_m += 0.02 * i * std::sin(pose.heading_rad);
        pose.heading_rad += 0.03 * i;
        if (i >= 6) pose = {0.3 + 9.4 * unit(rng), 0.3 + 5.4 * unit(rng), -kPi + 2 * kPi * unit(rng)};
        DepthFrame frame;
        renderer.Render(h.scene, pose, mount, i / 30.0, &frame);
        const EgoMotion ego{0.6, 0.9, true};
        PerceptionResult a, b;
        cv::Mat labels_a, labels_b;
        wide.Process(frame, mount, ego, &a, &labels_a);
        baseline.Process(frame, mount, ego, &b, &labels_b);
        EXPECT_TRUE(test::SameAnswers(a, b, labels_a, labels_b))
            << what << ", " << frame.width << " px wide, frame " << i;
        compared += a.ok();  // (a viewpoint against a wall sees nothing valid)
      }
    });
  }
  std::printf("%d rendered frames with valid pixels compared with the baseline kernels\n", compared);
  EXPECT_GE(compared, 8 * static_cast<int>(test::WiderKernelSetsHere().size()) * 2 * 2);
}

}  // namespace
}  // namespace swarmcare::perception
