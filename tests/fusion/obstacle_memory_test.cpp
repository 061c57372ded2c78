// Tests of swarmcare::fusion::ObstacleMemory: dead reckoning of remembered points, what is and
// is not remembered, forgetting (lifetime, contradiction), and the dining-table approach through
// the real perception path, where the camera loses the table's top and the memory keeps it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "../perception/analytic_scene.h"
#include "swarmcare/fusion/obstacle_memory.h"
#include "swarmcare/fusion/sector_fusion.h"
#include "swarmcare/perception/depth_processor.h"

namespace swarmcare::fusion {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;

FineSectorView Sector(double bearing_rad, double range_m, double rate_mps = 0.0) {
  FineSectorView s;
  s.centre_bearing_rad = bearing_rad;
  s.half_width_rad = 3.5 * kDeg;
  s.has_data = true;
  s.obstacle = std::isfinite(range_m);
  s.range_m = range_m;
  s.compensated_rate_mps = rate_mps;
  return s;
}

const ProximityMount kAhead{0.15, 0.0, 0.0};

TEST(ObstacleMemory, RejectsSettingsOutOfRange) {
  ObstacleMemorySettings s;
  s.lifetime_s = 0.0;
  EXPECT_THROW(ObstacleMemory{s}, std::invalid_argument);
  s = {};
  s.cell_m = -1.0;
  EXPECT_THROW(ObstacleMemory{s}, std::invalid_argument);
  s = {};
  s.max_points = 0;
  EXPECT_THROW(ObstacleMemory{s}, std::invalid_argument);
}

// A point 1.2 m ahead, then the robot drives 0.5 m forward and turns 90° left in place: the
// point is 0.7 m ahead of where the robot was, i.e. now 0.7 m to its right.
TEST(ObstacleMemory, RemembersAStaticPointWhereTheRobotMovedTo) {
  ObstacleMemory memory({});
  memory.Observe(0.0, 0.0, {Sector(0.0, 1.2)});
  ASSERT_EQ(memory.size(), 1u);
  EXPECT_NEAR(memory.NearestInWedge(kAhead, 15.0 * kDeg), 1.05, 1e-9);
  for (int i = 0; i < 100; ++i) memory.AdvanceBy(0.005, 0.0);  // 0.5 m ahead
  EXPECT_NEAR(memory.NearestInWedge(kAhead, 15.0 * kDeg), 0.55, 1e-9);
  for (int i = 0; i < 100; ++i) memory.AdvanceBy(0.0, 0.005 * std::numbers::pi);  // 90° left
  const auto points = memory.PointsInRobotFrame();
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x, 0.0, 1e-9);
  EXPECT_NEAR(points[0].y, -0.7, 1e-9);
  EXPECT_EQ(memory.NearestInWedge(kAhead, 15.0 * kDeg), kInf) << "nothing ahead any more";
  const ProximityMount right{0.15, -0.15, -0.5 * std::numbers::pi};
  EXPECT_NEAR(memory.NearestInWedge(right, 20.0 * kDeg), std::hypot(0.15, 0.55), 1e-9)
      << "15.3 deg off the right sensor's beam";
}

// Driving and turning together: a quarter circle of radius 1 m to the left. The circle's centre,
// seen 1 m to the left at the start, stays 1 m to the left all the way round.
TEST(ObstacleMemory, DeadReckoningOnAnArcKeepsThePointsWhereTheyAre) {
  ObstacleMemory memory({});
  memory.Observe(0.0, 0.0, {Sector(0.5 * std::numbers::pi, 1.0)});
  const int steps = 200;
  const double turn = 0.5 * std::numbers::pi / steps;
  for (int i = 0; i < steps; ++i) memory.AdvanceBy(2.0 * std::sin(0.5 * turn), turn);  // chord of each step
  const auto points = memory.PointsInRobotFrame();
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].x, 0.0, 1e-9);
  EXPECT_NEAR(points[0].y, 1.0, 1e-9);
}

// An edge right in the robot's path, between the two front corner sensors: 0.3 m ahead of them
// it lies outside both ±15° wedges, but in the path each front sensor answers for.
TEST(ObstacleMemory, APointInThePathBetweenTheFrontSensorsCountsForThem) {
  ObstacleMemory memory({});
  memory.Observe(0.0, 0.0, {Sector(0.0, 0.45)});  // (0.45, 0): 0.3 m ahead of mounts at x = 0.15
  const ProximityLayout layout = PaperProximityLayout(0.15);
  for (std::size_t i : {std::size_t{1}, std::size_t{2}}) {
    EXPECT_EQ(memory.NearestInWedge(layout[i], 15.0 * kDeg), kInf) << i;
    EXPECT_NEAR(memory.NearestForSensor(layout[i], 15.0 * kDeg, 0.25), std::hypot(0.3, 0.15), 1e-9) << i;
  }
  // Not for the side sensors, and not beyond the path's width.
  EXPECT_EQ(memory.NearestForSensor(layout[0], 15.0 * kDeg, 0.25), kInf);
  memory.Clear();
  memory.Observe(0.0, 0.0, {Sector(std::atan2(0.3, 0.45), std::hypot(0.3, 0.45))});  // (0.45, 0.3)
  EXPECT_EQ(memory.NearestForSensor(layout[2], 15.0 * kDeg, 0.25), kInf);
}

TEST(ObstacleMemory, KeepsAtMostMaxPointsDroppingTheLeastRecentlySeen) {
  ObstacleMemorySettings s;
  s.max_points = 3;
  ObstacleMemory memory(s);
  for (int i = 0; i < 5; ++i) memory.Observe(0.1 * i, 0.0, {Sector(0.0, 0.5 + 0.2 * i)});
  const auto points = memory.PointsInRobotFrame();
  ASSERT_EQ(points.size(), 3u);
  EXPECT_NEAR(points[0].x, 0.9, 1e-9) << "the two oldest (0.5 and 0.7 m) were dropped";
}

TEST(ObstacleMemory, DoesNotRememberMovingFarOrExcludedBodies) {
  ObstacleMemory memory({});
  memory.Observe(0.0, 0.1,
                 {Sector(0.0, 1.0, -0.8),    // someone walking in
                  Sector(0.2, 2.5),          // beyond 1.6 m
                  Sector(-0.2, kInf),        // clear
                  Sector(0.3, 1.0, NAN)},    // no rate yet
                 std::nullopt);
  EXPECT_EQ(memory.size(), 0u);
  // The person the robot follows, 1 m ahead of the camera: left out; a table edge beside it is not.
  memory.Observe(0.0, 0.1, {Sector(0.0, 1.0), Sector(0.6, 1.0)}, Vec2{1.1, 0.0}, 0.45);
  ASSERT_EQ(memory.size(), 1u);
  EXPECT_NEAR(memory.PointsInRobotFrame()[0].y, std::sin(0.6), 1e-9);
}

TEST(ObstacleMemory, ForgetsAfterItsLifetimeAndWhatTheCameraSeesGone) {
  ObstacleMemorySettings s;
  s.lifetime_s = 2.0;
  ObstacleMemory memory(s);
  memory.Observe(0.0, 0.0, {Sector(0.0, 1.5)});
  memory.Expire(1.9);
  EXPECT_EQ(memory.size(), 1u);
  memory.Expire(2.1);
  EXPECT_EQ(memory.size(), 0u);
  // Seen again later: refreshed, one point per 5 cm cell.
  memory.Observe(3.0, 0.0, {Sector(0.0, 1.52)});
  memory.Observe(3.1, 0.0, {Sector(0.0, 1.53)});
  EXPECT_EQ(memory.size(), 1u);
  // Something nearer in front of it: both kept (the camera cannot see through the nearer one).
  memory.Observe(3.15, 0.0, {Sector(0.0, 1.35)});
  EXPECT_EQ(memory.size(), 2u);
  // Only something more than 0.15 m beyond both: gone.
  memory.Observe(3.18, 0.0, {Sector(0.0, 1.8)});
  EXPECT_EQ(memory.size(), 0u);
  memory.Observe(3.19, 0.0, {Sector(0.0, 1.52)});
  // The camera looks at it from 1.5 m (beyond 1.3 m, where a table top is still in view) and
  // sees it clear: it has gone (a person who stood there walked off).
  memory.Observe(3.2, 0.0, {Sector(0.0, kInf)});
  EXPECT_EQ(memory.size(), 0u);
  // Nearer than 1.3 m the camera may simply not see it (above or below its view): kept.
  memory.Observe(4.0, 0.0, {Sector(0.0, 1.0)});
  memory.Observe(4.1, 0.0, {Sector(0.0, kInf)});
  EXPECT_EQ(memory.size(), 1u);
}

// The robot (camera 0.45 m up, pitched 10° down: the paper mount of the simulator) drives at
// 0.5 m/s straight at a dining table whose top edge starts 2.0 m ahead of the camera. The Kinect's
// eq-8 sectors lose the table within ~1.2 m (its top leaves the view; the legs stand beside the
// sectors); with the memory the front sensors' remembered distance tracks the edge down to 0.3 m.
TEST(ObstacleMemory, KeepsADiningTableTopThatLeavesTheCamerasViewThroughRealPerception) {
  const CameraMount mount{0.1, 0.0, 0.45, 0.0, 10.0 * kDeg};
  test::AnalyticCamera camera;
  camera.width = 320;
  camera.height = 240;
  perception::DepthSectorProcessor processor;
  ObstacleMemory memory({});
  const double speed = 0.5, frame_s = 1.0 / 30.0;
  const double edge0 = 2.1;  // the top's near edge, robot frame x at t = 0
  double lost_at_m = kInf;
  for (int k = 0;; ++k) {
    const double t = k * frame_s;
    const double edge = edge0 - speed * t;  // robot frame
    if (edge - 0.15 < 0.3) break;           // 0.3 m ahead of the front sensors
    test::AnalyticScene scene;
    scene.boxes.push_back(test::Box{edge, edge + 0.6, -0.6, 0.6, 0.70, 0.75});
    for (double x : {edge + 0.05, edge + 0.5})
      for (double y : {-0.55, 0.5}) scene.boxes.push_back(test::Box{x, x + 0.05, y, y + 0.05, 0.0, 0.70});
    perception::EgoMotion ego{speed, 0.0, true};
    const perception::PerceptionResult r =
        processor.Process(test::RenderAnalytic(scene, camera, mount, t, static_cast<std::uint64_t>(k + 1)), mount, ego);
    ASSERT_TRUE(r.ok()) << k;
    // What the Kinect's own eq-8 sectors say now.
    const bool kinect_sees = r.proximity_sectors[1].status == perception::SectorStatus::kObstacle ||
                             r.proximity_sectors[2].status == perception::SectorStatus::kObstacle;
    if (!kinect_sees && !std::isfinite(lost_at_m) && edge < 1.6) lost_at_m = edge - 0.15;
    std::vector<FineSectorView> views;
    for (const perception::SectorReading& s : r.fine_sectors) {
      FineSectorView v;
      v.centre_bearing_rad = s.centre_bearing_rad;
      v.half_width_rad = s.half_angle_rad;
      v.obstacle = s.status == perception::SectorStatus::kObstacle;
      v.has_data = v.obstacle || s.status == perception::SectorStatus::kClear;
      v.range_m = v.obstacle ? s.range_m : kInf;
      v.compensated_rate_mps = s.compensated_rate_valid ? s.approach_rate_compensated_mps : NAN;
      views.push_back(v);
    }
    memory.Expire(t);
    memory.Observe(t, mount.x_m, views);
    if (edge - 0.15 < 1.0) {  // within 1 m of the front sensors: the memory has the edge
      for (const ProximityMount& m : PaperProximityLayout(0.15)) {
        if (m.heading_rad != 0.0) continue;  // the two front sensors
        EXPECT_NEAR(memory.NearestInWedge(m, 15.0 * kDeg), edge - m.x_m, 0.06) << "edge " << edge;
      }
    }
    for (int i = 0; i < 10; ++i) memory.AdvanceBy(speed * frame_s / 10, 0.0);
  }
  EXPECT_LT(lost_at_m, 1.3) << "the camera's eq-8 sectors lose the table within 1.3 m";
}

}  // namespace
}  // namespace swarmcare::fusion
