// The perception service core over the in-process bus: rendered Kinect frames in, scans out.
#include "swarmcare/perception_service/perception_service_core.h"

#include <gtest/gtest.h>

#include "swarmcare/perception_service/settings.h"
#include "swarmcare/services/lockstep.h"
#include "swarmcare/transport/in_process_bus.h"
#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/example_scenes.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::perception_service {
namespace {

using transport::Partition;

ServiceSettings Settings(bool lockstep) {
  ServiceSettings s;
  s.team_id = 2;
  s.robot_id = 5;
  s.mount = world::PaperKinectMount();
  s.perception.proximity_layout = PaperProximityLayout(0.14);
  s.body = {10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5};
  s.lockstep = lockstep;
  return s;
}

msgs::DepthFrame ToMsg(const DepthFrame& f, std::uint64_t tick) {
  msgs::DepthFrame m;
  m.team_id = 2;
  m.robot_id = 5;
  m.stamp_ns = services::TickTimeNs(tick);
  m.sim_tick = tick;
  m.width = static_cast<std::uint32_t>(f.width);
  m.height = static_cast<std::uint32_t>(f.height);
  m.fx_px = f.intrinsics.fx_px;
  m.fy_px = f.intrinsics.fy_px;
  m.cx_px = f.intrinsics.cx_px;
  m.cy_px = f.intrinsics.cy_px;
  m.metres_per_unit = f.metres_per_unit;
  m.data = f.data;
  return m;
}

struct Rig {
  static transport::WriterOptions FrameWriter(bool lockstep) {
    transport::WriterOptions o;  // lockstep: reliable frames, as the simulator offers them
    if (lockstep) o.reliability = transport::Reliability::kReliable;
    return o;
  }
  explicit Rig(bool lockstep)
      : core(bus, Settings(lockstep)),
        frames(bus.CreateWriter<msgs::DepthFrame>(Partition::Robot(2, 5), FrameWriter(lockstep))),
        encoders(bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(2, 5))),
        scans(bus.CreateReader<msgs::ObstacleScan>(Partition::Robot(2, 5))) {}
  transport::InProcessBus bus;
  PerceptionServiceCore core;
  std::unique_ptr<transport::Writer<msgs::DepthFrame>> frames;
  std::unique_ptr<transport::Writer<msgs::WheelEncoders>> encoders;
  std::unique_ptr<transport::Reader<msgs::ObstacleScan>> scans;
};

DepthFrame WallFrame(double wall_x_m) {
  world::SceneDescription d;
  d.walls.push_back({{wall_x_m, -5.0}, {wall_x_m, 5.0}});
  const world::Scene scene(d);
  world::DepthRenderer renderer(world::KinectModel{}, 1);
  DepthFrame frame;
  renderer.Render(scene, {0, 0, 0}, world::PaperKinectMount(), 0.0, &frame);
  return frame;
}

TEST(PerceptionService, AWallTwoMetresAheadIsReportedInBothFrontSectors) {
  Rig rig(false);
  rig.frames->Write(ToMsg(WallFrame(2.0), 1));
  EXPECT_EQ(rig.core.Poll(), 1);
  const auto scans = rig.scans->Take();
  ASSERT_EQ(scans.size(), 1u);
  const msgs::ObstacleScan& s = scans[0].data;
  EXPECT_EQ(s.robot_id, 5u);
  EXPECT_EQ(s.sim_tick, 1u);
  for (int i : {1, 2}) {
    ASSERT_EQ(s.eq8_status[i], msgs::SectorStatus::kObstacle) << i;
    EXPECT_NEAR(s.eq8_range_m[i], 2.0 - 0.14, 0.02) << "sector " << i;  // from the sensor mount
  }
  EXPECT_EQ(s.eq8_status[0], msgs::SectorStatus::kOutsideFieldOfView);
  EXPECT_EQ(s.status.size(), s.range_m.size());
  EXPECT_FALSE(s.status.empty());
}

TEST(PerceptionService, ABadFrameGivesANoDataScanAndIsCounted) {
  Rig rig(false);
  msgs::DepthFrame bad = ToMsg(WallFrame(2.0), 1);
  bad.data.resize(100);  // wrong size for 640×480
  rig.frames->Write(bad);
  EXPECT_EQ(rig.core.Poll(), 1);
  const auto scans = rig.scans->Take();
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].data.eq8_status[1], msgs::SectorStatus::kNoData);
  EXPECT_EQ(rig.core.counters().rejected_by_error[static_cast<std::size_t>(perception::FrameError::kBadSize)], 1u);
}

TEST(PerceptionService, LockstepFrameWaitsForTheEncoderSampleOfItsTick) {
  Rig rig(true);
  rig.frames->Write(ToMsg(WallFrame(2.0), 4));
  EXPECT_EQ(rig.core.Poll(), 0);
  EXPECT_FALSE(rig.core.Answered(4));
  EXPECT_TRUE(rig.core.HasWaitingFrames());
  rig.encoders->Write({2, 5, services::TickTimeNs(4), 4, 0, 0, 10.0, 10.0});  // 0.5 m/s forward
  EXPECT_EQ(rig.core.Poll(), 1);
  EXPECT_TRUE(rig.core.Answered(4));
}

TEST(PerceptionService, OtherRobotsFramesAreIgnored) {
  Rig rig(false);
  msgs::DepthFrame other = ToMsg(WallFrame(2.0), 1);
  other.robot_id = 6;
  rig.frames->Write(other);
  EXPECT_EQ(rig.core.Poll(), 0);
  EXPECT_TRUE(rig.scans->Take().empty());
}

// The configuration file's perception fields reach the processor's settings; the fine sectors'
// rate against the previous frame is off unless asked for.
TEST(PerceptionServiceSettings, TheConfigurationsPerceptionFieldsReachTheProcessor) {
  const config::RobotConfig robot = config::LoadRobotConfig(config::DefaultRobotConfigPath());
  config::PerceptionServiceConfig c;
  c.set_team_id(1);
  c.set_robot_id(2);
  EXPECT_FALSE(MakeServiceSettings(c, robot, "test").perception.fine_rate_against_previous_frame);
  c.set_fine_rate_against_previous_frame(true);
  c.set_processing_width_px(160);
  const ServiceSettings s = MakeServiceSettings(c, robot, "test");
  EXPECT_TRUE(s.perception.fine_rate_against_previous_frame);
  EXPECT_EQ(s.perception.processing_width_px, 160);
  EXPECT_EQ(s.robot_id, 2u);
}

}  // namespace
}  // namespace swarmcare::perception_service
