// The robot node core over the in-process bus, in lockstep: the test plays the simulator (a
// plant of eq 1-4 integrated at 1 kHz, sensors of an empty room) and checks following, the
// protective stop, the person stop, dropped garbage and the lockstep readiness rule.
#include "swarmcare/robot_node/robot_node_core.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <random>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/config/text_config.h"
#include "swarmcare/control/wheel_pi.h"
#include "swarmcare/dynamics/plant.h"
#include "swarmcare/formation/slots.h"
#include "swarmcare/services/lockstep.h"
#include "swarmcare/transport/in_process_bus.h"
#include "swarmcare/world/scene.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::robot_node {
namespace {

using services::IsDue;
using services::LockstepInput;
using services::TickTimeNs;
using transport::Partition;

NodeSettings Settings(Role role = Role::kLeader) {
  NodeSettings s;
  s.team_id = 3;
  s.robot_id = role == Role::kLeader ? 1 : 2;
  s.role = role;
  s.leader_robot_id = 1;
  s.lockstep = true;
  s.controller.body = {10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5};
  s.controller.proximity = PaperProximityLayout(0.14);
  s.pose_filter.wheel_radius_m = 0.05;
  s.pose_filter.half_track_m = 0.14;
  s.pose_filter.tag_pitch_m = 0.0;
  return s;
}

// Plays the simulator for one robot: publishes the due samples of each tick, integrates the plant
// with the node's command.
struct Simulator {
  Simulator(transport::Bus& bus, const NodeSettings& s, Pose2D start)
      : settings(s),
        encoders(bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(s.team_id, s.robot_id), WriterQos(s))),
        rfid(bus.CreateWriter<msgs::RfidFix>(Partition::Team(s.team_id), WriterQos(s))),
        proximity(bus.CreateWriter<msgs::ProximityRanges>(Partition::Robot(s.team_id, s.robot_id), WriterQos(s))),
        scans(bus.CreateWriter<msgs::ObstacleScan>(Partition::Robot(s.team_id, s.robot_id), WriterQos(s))),
        commands(bus.CreateReader<msgs::WheelCommand>(Partition::Team(s.team_id), ReaderQos(s))) {
    plant.x_m = start.x_m;
    plant.y_m = start.y_m;
    plant.heading_rad = start.heading_rad;
  }
  // Lockstep endpoints ask for no wall-clock deadline or lease; real-time ones use the table's.
  static transport::WriterOptions WriterQos(const NodeSettings& s) {
    return s.lockstep ? Lockstep() : transport::WriterOptions{};
  }
  static transport::ReaderOptions ReaderQos(const NodeSettings& s) {
    return s.lockstep ? LockstepReader() : transport::ReaderOptions{};
  }
  static transport::WriterOptions Lockstep() {
    transport::WriterOptions o;
    o.deadline = o.liveliness_lease = transport::kInfinite;
    return o;
  }
  static transport::ReaderOptions LockstepReader() {
    transport::ReaderOptions o;
    o.deadline = o.liveliness_lease = transport::kInfinite;
    return o;
  }

  // Publishes tick k's samples (after integrating up to t_k with the last command).
  void PublishTick(std::uint64_t k) {
    if (driven && k > 1) {
      Drive(*driven, 0.01);
    } else {
      for (int i = 0; i < 10 && k > 1; ++i) plant = dynamics::StepPlant(plant, volts, settings.controller.body, 0.001);
    }
    const std::int64_t t = TickTimeNs(k);
    const std::uint32_t team = settings.team_id, id = settings.robot_id;
    encoders->Write({team, id, t, k, plant.wheel_angle_left_rad, plant.wheel_angle_right_rad,
                     plant.wheel_rate_left_radps, plant.wheel_rate_right_radps});
    if (IsDue(LockstepInput::kProximity, k)) {
      msgs::ProximityRanges r{team, id, t, k, {0, 0, 0, 0}, {false, false, false, false}, 0.8};
      for (int i = 0; i < 4; ++i)
        if (std::isfinite(proximity_range_m[i])) {
          r.range_m[i] = proximity_range_m[i];
          r.valid[i] = true;
        }
      proximity->Write(r);
    }
    if (IsDue(LockstepInput::kRfid, k)) {
      rfid->Write({team, id, msgs::RfidFixKind::kRobotSelf, t, k, plant.x_m, plant.y_m, 0.05, true});
      const Vec2 p = person(t);
      rfid->Write({team, id, msgs::RfidFixKind::kPersonTag, t, k, p.x, p.y, 0.05, true});
    }
    if (IsDue(LockstepInput::kDepthFrame, k) && publish_scans) {
      msgs::ObstacleScan s;
      s.team_id = team;
      s.robot_id = id;
      s.stamp_ns = t;
      s.sim_tick = k;
      s.eq8_status = {msgs::SectorStatus::kOutsideFieldOfView, msgs::SectorStatus::kClear,
                      msgs::SectorStatus::kClear, msgs::SectorStatus::kOutsideFieldOfView};
      s.max_range_m = 4.5;
      s.first_sector_start_rad = scan_sector_start_rad;
      s.sector_width_rad = 0.1;
      s.range_m = {scan_range_m};
      s.approach_rate_raw_mps = {scan_rate_mps};
      s.approach_rate_compensated_mps = {scan_rate_mps};
      s.status = {std::isfinite(scan_range_m) ? msgs::SectorStatus::kObstacle : msgs::SectorStatus::kClear};
      if (front_left_blind) s.eq8_status[2] = msgs::SectorStatus::kNoData;
      if (camera_dark) {
        s.eq8_status[1] = s.eq8_status[2] = msgs::SectorStatus::kNoData;
        s.status = {msgs::SectorStatus::kNoData};
      }
      scans->Write(s);
    }
  }
  void TakeCommand(std::uint64_t k) {
    for (const auto& c : commands->Take())
      if (c.data.robot_id == settings.robot_id && c.data.sim_tick == k) {
        volts = {c.data.right_voltage_v, c.data.left_voltage_v};
        braking = c.data.braking;
        got_command = true;
      }
  }
  // Moves the robot as if it drove at `v` for dt_s whatever it commands (the wheels and the pose
  // exactly; the node reads the encoders as usual).
  void Drive(const dynamics::BodyVelocity& v, double dt_s) {
    const Vec2 d = dynamics::DisplacementAlongArc(v, dt_s);
    const Vec2 p = RobotToWorld({plant.x_m, plant.y_m, plant.heading_rad}, d);
    plant.x_m = p.x;
    plant.y_m = p.y;
    plant.heading_rad = WrapAngle(plant.heading_rad + v.turn_rate_radps * dt_s);
    const control::WheelRates rates =
        control::WheelReferences(v.speed_mps, v.turn_rate_radps, settings.controller.body);
    plant.wheel_rate_right_radps = rates.right_radps;
    plant.wheel_rate_left_radps = rates.left_radps;
    plant.wheel_angle_right_rad += plant.wheel_rate_right_radps * dt_s;
    plant.wheel_angle_left_rad += plant.wheel_rate_left_radps * dt_s;
  }
  double Speed() const {
    return dynamics::BodyVelocityFromWheels(plant.wheel_rate_right_radps, plant.wheel_rate_left_radps,
                                            settings.controller.body).speed_mps;
  }

  NodeSettings settings;
  dynamics::PlantState plant;
  dynamics::WheelVoltages volts;
  bool braking = false, got_command = false, publish_scans = true;
  std::optional<dynamics::BodyVelocity> driven;  // set: the robot moves so, not by its commands
  bool front_left_blind = false;  // the front-left Kinect sector without a valid pixel
  bool camera_dark = false;       // no valid pixel anywhere
  std::array<double, 4> proximity_range_m{INFINITY, INFINITY, INFINITY, INFINITY};
  double scan_range_m = INFINITY, scan_rate_mps = 0.0;
  double scan_sector_start_rad = 0.0;  // the one fine sector spans this + [0, 0.1] rad
  std::function<Vec2(std::int64_t)> person = [](std::int64_t t) {
    return Vec2{2.0 + 0.5 * static_cast<double>(t) * 1e-9, 1.0};
  };
  std::unique_ptr<transport::Writer<msgs::WheelEncoders>> encoders;
  std::unique_ptr<transport::Writer<msgs::RfidFix>> rfid;
  std::unique_ptr<transport::Writer<msgs::ProximityRanges>> proximity;
  std::unique_ptr<transport::Writer<msgs::ObstacleScan>> scans;
  std::unique_ptr<transport::Reader<msgs::WheelCommand>> commands;
};

// Runs ticks [first, last] through the node.
void RunTicks(Simulator& sim, RobotNodeCore& node, std::uint64_t first, std::uint64_t last) {
  for (std::uint64_t k = first; k <= last; ++k) {
    sim.PublishTick(k);
    ASSERT_TRUE(node.InputsReady(k)) << "tick " << k;
    node.Step(TickTimeNs(k), k);
    sim.got_command = false;
    sim.TakeCommand(k);
    ASSERT_TRUE(sim.got_command) << "no command for tick " << k;
  }
}

// A leader's node configuration with `field: value` appended breaks exactly one field rule, and
// the problem names the field.
void ExpectOneProblemNaming(const std::string& field_and_value) {
  config::RobotNodeConfig broken;
  config::ParseText("team_id: 3 robot_id: 1 role: LEADER " + field_and_value, "broken.pbtxt", &broken);
  const std::vector<std::string> problems = config::CheckFieldRules(broken, "broken.pbtxt");
  ASSERT_EQ(problems.size(), 1u) << field_and_value;
  EXPECT_NE(problems[0].find(field_and_value.substr(0, field_and_value.find(':'))), std::string::npos) << problems[0];
}

TEST(RobotNode, LeaderFollowsTheWalkingPersonAtItsFollowingDistance) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 3000));  // 30 s
  const Vec2 person = sim.person(TickTimeNs(3000));
  const double distance = std::hypot(person.x - sim.plant.x_m, person.y - sim.plant.y_m);
  EXPECT_NEAR(distance, 1.0, 0.1);
  EXPECT_NEAR(sim.Speed(), 0.5, 0.1);
  EXPECT_NEAR(sim.plant.y_m, 1.0, 0.1);
  // The RFID-derived pose tracks the truth.
  EXPECT_NEAR(node.pose_estimate().pose.x_m, sim.plant.x_m, 0.05);
  EXPECT_EQ(node.status().mode, msgs::RobotMode::kFollowing);
  EXPECT_EQ(node.status().dropped, msgs::DroppedInputCounters{});
}

TEST(RobotNode, LosingTheKinectBrakesWithin150msAndStopsWithin500ms) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 1500));
  ASSERT_GT(sim.Speed(), 0.3);
  ASSERT_FALSE(sim.braking);
  // The perception service dies: no more scans. (Readiness no longer waits for them.)
  sim.publish_scans = false;
  const std::uint64_t last_scan_tick = 1498;  // ticks 1, 4, ..., 1498 had frames
  int braking_tick = -1, standstill_tick = -1;
  for (std::uint64_t k = 1501; k <= 1700; ++k) {
    sim.PublishTick(k);
    node.Step(TickTimeNs(k), k);
    sim.TakeCommand(k);
    if (sim.braking && braking_tick < 0) braking_tick = static_cast<int>(k);
    if (braking_tick >= 0 && standstill_tick < 0 && std::abs(sim.Speed()) < 0.01) standstill_tick = static_cast<int>(k);
  }
  ASSERT_GE(braking_tick, 0);
  ASSERT_GE(standstill_tick, 0);
  const double brake_after_s = (braking_tick - static_cast<int>(last_scan_tick)) * 0.01;
  const double stop_after_s = (standstill_tick - static_cast<int>(last_scan_tick)) * 0.01;
  EXPECT_LE(brake_after_s, 0.15);
  EXPECT_LE(stop_after_s, 0.5);
  EXPECT_EQ(node.status().mode, msgs::RobotMode::kProtectiveStop);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kObstacleDataStale);
}

TEST(RobotNode, StopsWhileAPasserByApproachesInsideTheAllowedDistance) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 1000));
  ASSERT_GT(sim.Speed(), 0.3);
  sim.scan_range_m = 0.45;  // 0.25 m from the body edge, approaching at 1 m/s on its own
  sim.scan_rate_mps = -1.0;
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1001, 1060));
  EXPECT_EQ(node.status().mode, msgs::RobotMode::kStopped);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kPersonTooClose);
  // A fine Kinect sector saw it (the test's scan has the approach in its fine sectors only).
  EXPECT_EQ(node.status().stop_cause, msgs::StopCause::kKinectSector);
  EXPECT_LT(std::abs(sim.Speed()), 0.01);
  // Gone again: after the hold time the robot moves on.
  sim.scan_range_m = INFINITY;
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1061, 1300));
  EXPECT_NE(node.status().mode, msgs::RobotMode::kStopped);
  EXPECT_EQ(node.status().stop_cause, msgs::StopCause::kNone);
  EXPECT_GT(sim.Speed(), 0.2);
}

// A passer-by's allowed distance is its own setting (moving_obstacle_distance_m), not the
// rehabilitee's: the scenarios' reaction criterion counts a passer-by within 0.5 m of the body
// edge (scenario.proto passer_by_allowed_distance_m). One moving in 0.45 m from the edge stops the
// robot when the setting is 0.5 m, and not when it is 0.35 m (the rehabilitee's).
TEST(RobotNode, APasserByStopsTheRobotAtItsOwnAllowedDistanceNotTheRehabilitees) {
  auto speed_after_passer_by_at = [](double distance_setting_m) {
    transport::InProcessBus bus;
    NodeSettings s = Settings();
    s.moving_obstacle_distance_m = distance_setting_m;
    Simulator sim(bus, s, {0.0, 1.0, 0.0});
    RobotNodeCore node(bus, s);
    RunTicks(sim, node, 1, 1000);
    EXPECT_GT(sim.Speed(), 0.3);
    // From the camera on the centre line: 0.45 m from the body edge, 0.75 rad to the left (not
    // on the rehabilitee, who walks ahead: what lies on her counts at her own distance).
    sim.scan_range_m = 0.65;
    sim.scan_rate_mps = -1.0;
    sim.scan_sector_start_rad = 0.7;
    RunTicks(sim, node, 1001, 1060);
    return std::pair{std::abs(sim.Speed()), node.status().stop_reason};
  };
  const auto [speed_at_05, reason_at_05] = speed_after_passer_by_at(0.5);
  EXPECT_LT(speed_at_05, 0.01);
  EXPECT_EQ(reason_at_05, msgs::StopReason::kPersonTooClose);
  const auto [speed_at_035, reason_at_035] = speed_after_passer_by_at(0.35);
  EXPECT_GT(speed_at_035, 0.3);
  EXPECT_EQ(reason_at_035, msgs::StopReason::kNone);
}

TEST(RobotNode, ThePasserByDistanceIsConfiguredAndCheckedAtStartUp) {
  config::RobotNodeConfig node;
  config::ParseText("team_id: 3 robot_id: 1 role: LEADER", "node.pbtxt", &node);
  const config::RobotConfig robot = config::LoadRobotConfig(config::DefaultRobotConfigPath());
  // The schema's default is the settings' default (0.35 m; the scenarios' criterion counts 0.5 m).
  EXPECT_DOUBLE_EQ(MakeNodeSettings(node, robot, "node.pbtxt").moving_obstacle_distance_m,
                   NodeSettings{}.moving_obstacle_distance_m);
  config::ParseText("team_id: 3 robot_id: 1 role: LEADER moving_obstacle_distance_m: 0.4", "node.pbtxt", &node);
  EXPECT_TRUE(config::CheckFieldRules(node, "node.pbtxt").empty());
  EXPECT_DOUBLE_EQ(MakeNodeSettings(node, robot, "node.pbtxt").moving_obstacle_distance_m, 0.4);
  ExpectOneProblemNaming("moving_obstacle_distance_m: -0.1");
}

// A front sector the camera cannot see into, its beam without an echo (f_family seed 35: a table
// leg at the leader's front shoulder; it stood 43 s): a protective stop, in which the standing
// robot may turn on the spot by the law towards its target, its forward speed held at 0, when
// configured so (robot.proto BlindFront, off by default). With the camera dark (and the beams
// silent, so nothing covers the front), or the switch off, it stands still.
TEST(RobotNode, ABlindFrontSectorStopsTheRobotButLetsItTurnOnTheSpot) {
  auto run = [](bool camera_dark, double* turned_rad, double* fastest_mps, bool switched_on = true) {
    transport::InProcessBus bus;
    NodeSettings s = Settings();
    s.turn_on_the_spot_when_front_blind = switched_on;
    Simulator sim(bus, s, {0.0, 1.0, 0.0});
    RobotNodeCore node(bus, s);
    RunTicks(sim, node, 1, 600);  // following at ~0.5 m/s
    sim.front_left_blind = !camera_dark;
    sim.camera_dark = camera_dark;
    RunTicks(sim, node, 601, 800);  // braked to a stand
    EXPECT_EQ(node.status().mode, msgs::RobotMode::kProtectiveStop);
    EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kObstacleDataStale);
    const Vec2 here{sim.plant.x_m, sim.plant.y_m};
    const double heading = sim.plant.heading_rad;
    sim.person = [here](std::int64_t) { return Vec2{here.x - 0.5, here.y + 2.0}; };  // to its left
    *fastest_mps = 0.0;
    for (std::uint64_t k = 801; k <= 1100; ++k) {
      RunTicks(sim, node, k, k);
      *fastest_mps = std::max(*fastest_mps, std::abs(sim.Speed()));
      EXPECT_EQ(node.status().mode, msgs::RobotMode::kProtectiveStop) << "tick " << k;
    }
    *turned_rad = WrapAngle(sim.plant.heading_rad - heading);
  };
  double turned_rad = 0.0, fastest_mps = 0.0;
  run(false, &turned_rad, &fastest_mps);
  EXPECT_GT(turned_rad, 0.5) << "turned towards her on the spot";
  EXPECT_LT(fastest_mps, 0.03);
  run(true, &turned_rad, &fastest_mps);
  EXPECT_LT(std::abs(turned_rad), 0.01) << "the camera dark: it stands";
  EXPECT_LT(fastest_mps, 0.01);
  run(false, &turned_rad, &fastest_mps, false);
  EXPECT_LT(std::abs(turned_rad), 0.01) << "switched off (the default): it stands";
  EXPECT_LT(fastest_mps, 0.01);
}

// The leader follows her at ~0.5 m/s; then a wall 0.37 m ahead of its front beams fills the
// camera's view (no valid pixel in any sector). Both beams see it inside the camera's blind zone,
// so the node is not in a protective stop: it brakes to a stand and may turn on the spot, but does
// not drive forward while the view stays dark (it might be a person standing close). Once a beam
// loses its echo with the camera still dark, the front is not covered: a protective stop.
TEST(RobotNode, AWallNearerThanTheCameraRangesIsNoStaleData) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  RunTicks(sim, node, 1, 600);
  ASSERT_EQ(node.status().stop_reason, msgs::StopReason::kNone);
  sim.camera_dark = true;
  sim.proximity_range_m = {INFINITY, 0.37, 0.37, INFINITY};
  double fastest_after_1_s = 0.0;
  for (std::uint64_t k = 601; k <= 900; ++k) {
    RunTicks(sim, node, k, k);
    EXPECT_NE(node.status().stop_reason, msgs::StopReason::kObstacleDataStale) << "tick " << k;
    if (k > 700) fastest_after_1_s = std::max(fastest_after_1_s, sim.Speed());
  }
  EXPECT_LT(fastest_after_1_s, 0.01) << "braked to a stand, and no forward drive while the view is dark";
  EXPECT_EQ(node.status().mode, msgs::RobotMode::kAvoiding);
  sim.proximity_range_m = {INFINITY, INFINITY, 0.37, INFINITY};
  RunTicks(sim, node, 901, 920);
  EXPECT_EQ(node.status().mode, msgs::RobotMode::kProtectiveStop);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kObstacleDataStale);
}

// The rehabilitee stands 0.25 m in front of the stopped leader (inside the allowed 0.35 m): she
// waits for it, it for her. After make_room_after_s it turns away on the spot and drives off,
// never closing in on her, then follows again from outside the allowed distance.
double GapToStandingPerson(const Simulator& sim, Vec2 person) {
  return std::hypot(person.x - sim.plant.x_m, person.y - sim.plant.y_m) - 0.2 - 0.25;
}

TEST(RobotNode, LeaderMakesRoomForTheRehabiliteeStandingInItsWay) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  const Vec2 person{0.7, 1.0};
  sim.person = [&](std::int64_t) { return person; };
  RobotNodeCore node(bus, s);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 100));
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kPersonTooClose);
  EXPECT_EQ(node.status().stop_cause, msgs::StopCause::kRehabilitee);
  const double start_gap = GapToStandingPerson(sim, person);
  ASSERT_LT(start_gap, s.allowed_person_distance_m);
  double min_gap = start_gap;
  int first_move_tick = -1;
  for (std::uint64_t k = 101; k <= 1500; ++k) {
    ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, k, k));
    min_gap = std::min(min_gap, GapToStandingPerson(sim, person));
    if (first_move_tick < 0 && node.status().make_room_manoeuvres > 0) first_move_tick = static_cast<int>(k);
  }
  EXPECT_EQ(node.status().make_room_manoeuvres, 1u);
  // It waited make_room_after_s (from its first stopped step) before moving.
  EXPECT_NEAR(first_move_tick * 0.01, s.make_room_after_s, 0.1);
  EXPECT_GE(min_gap, start_gap - 0.01);  // turning on the spot and driving away: never closer
  // Then it followed again: at its following distance (1 m on the line of sight), outside the
  // allowed distance, no longer stopped.
  const double gap = GapToStandingPerson(sim, person);
  EXPECT_GT(gap, s.allowed_person_distance_m + 0.1);
  EXPECT_NEAR(gap + 0.45, s.controller.following.following_distance_m, 0.15);
  EXPECT_NE(node.status().mode, msgs::RobotMode::kStopped);
}

// The four rangers' readings (the paper's 0.04-0.8 m, noiseless) of a scene from the plant's pose.
std::array<double, 4> RangerReadings(const world::Scene& scene, const dynamics::PlantState& plant,
                                     const ProximityLayout& layout) {
  world::ProximityModel model;
  model.layout = layout;
  model.min_range_m = 0.04;
  model.max_range_m = 0.8;
  model.relative_sigma = 0.0;
  const world::ProximityReadings r =
      world::ProximitySensors(model, 1).ReadNoiseless(scene, {plant.x_m, plant.y_m, plant.heading_rad}, -1);
  std::array<double, 4> ranges{INFINITY, INFINITY, INFINITY, INFINITY};
  for (std::size_t i = 0; i < ranges.size(); ++i)
    if (r[i].valid) ranges[i] = r[i].range_m;
  return ranges;
}

// h_family seed 105: she stands 0.25 m from a stopped follower, beside its front-left corner,
// where its front-left ranger sees her. Making room, the goal lies behind the robot, and with her
// on a front sensor the local-minimum escape counted the robot as blocked: its detour turned the
// robot back towards her, the Figure-6 stop interrupted it again and again, and it dithered for
// 11 s, creeping 2 cm closer to her. Making room runs the printed law: turn on the spot, drive off.
TEST(RobotNode, MakingRoomWithHerOnAFrontSensorTurnsAwayWithoutADetour) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.controller.escape.method = control::EscapeMethod::kBoundaryFollowing;
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  const Vec2 person{0.7 * std::cos(0.78), 1.0 + 0.7 * std::sin(0.78)};  // 45° left, gap 0.25 m
  sim.person = [&](std::int64_t) { return person; };
  world::Scene scene;
  scene.AddCylinder(world::BodyKind::kPerson, person, s.person_radius_m, 1.7);
  RobotNodeCore node(bus, s);
  const double start_gap = GapToStandingPerson(sim, person);
  ASSERT_LT(start_gap, s.allowed_person_distance_m);
  double min_gap = start_gap;
  bool seen = false, detoured = false;
  std::uint64_t room_tick = 0;
  for (std::uint64_t k = 1; k <= 1000; ++k) {
    sim.proximity_range_m = RangerReadings(scene, sim.plant, s.controller.proximity);
    seen = seen || std::isfinite(sim.proximity_range_m[2]);
    ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, k, k));
    min_gap = std::min(min_gap, GapToStandingPerson(sim, person));
    detoured = detoured || node.last_control().escape.detouring();
    if (room_tick == 0 && GapToStandingPerson(sim, person) > s.allowed_person_distance_m + 0.1) room_tick = k;
  }
  EXPECT_TRUE(seen) << "the front-left ranger never saw her: the test lost its point";
  EXPECT_EQ(node.status().make_room_manoeuvres, 1u);
  EXPECT_FALSE(detoured);
  EXPECT_GE(min_gap, start_gap - 0.01);
  ASSERT_GT(room_tick, 0u) << "still " << GapToStandingPerson(sim, person) << " m from her after 10 s";
  EXPECT_LT(static_cast<double>(room_tick) * 0.01, s.make_room_after_s + 3.0);
}

TEST(RobotNode, WithoutMakingRoomTheLeaderStaysStoppedForTheStandingRehabilitee) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.make_room_after_s = 0.0;
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  const Vec2 person{0.7, 1.0};
  sim.person = [&](std::int64_t) { return person; };
  RobotNodeCore node(bus, s);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 1500));
  EXPECT_EQ(node.status().make_room_manoeuvres, 0u);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kPersonTooClose);
  EXPECT_NEAR(sim.plant.x_m, 0.0, 0.01);
}

TEST(RobotNode, GarbageIsDroppedAndCountedWhileTheRobotKeepsWorking) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  auto garbage_encoders = bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(3, 1), Simulator::Lockstep());
  auto garbage_proximity = bus.CreateWriter<msgs::ProximityRanges>(Partition::Robot(3, 1), Simulator::Lockstep());
  auto garbage_scan = bus.CreateWriter<msgs::ObstacleScan>(Partition::Robot(3, 1), Simulator::Lockstep());
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 500));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::uint64_t k = 501; k <= 1500; ++k) {
    if (k % 50 == 0) {
      // A rogue participant on the robot's own keys. (Published before the genuine samples of the
      // tick and taken by the node first: with keep-last-1 a later sample displaces an earlier one.)
      garbage_encoders->Write({3, 1, TickTimeNs(k) + 1, k, nan, 0, 0, 0});
      garbage_proximity->Write({3, 1, TickTimeNs(k) + 2, k, {-1.0, 0, 0, 0}, {true, false, false, false}, 0.8});
      msgs::ObstacleScan bad;
      bad.team_id = 3;
      bad.robot_id = 1;
      bad.stamp_ns = TickTimeNs(k) + 3;
      bad.sim_tick = k;
      bad.range_m = {1.0, 2.0};
      bad.status = {msgs::SectorStatus::kObstacle};
      garbage_scan->Write(bad);
      EXPECT_FALSE(node.InputsReady(k));
      garbage_encoders->Write({3, 1, TickTimeNs(k - 20), k - 20, 0, 0, 0, 0});  // old
      EXPECT_FALSE(node.InputsReady(k));
    }
    sim.PublishTick(k);
    ASSERT_TRUE(node.InputsReady(k));
    node.Step(TickTimeNs(k), k);
    sim.TakeCommand(k);
  }
  const auto& d = node.status().dropped;
  EXPECT_EQ(d.non_finite, 20u);
  EXPECT_EQ(d.out_of_range, 20u);
  EXPECT_EQ(d.wrong_size, 20u);
  EXPECT_EQ(d.out_of_order, 20u);
  EXPECT_GT(sim.Speed(), 0.3);  // still following
  EXPECT_NE(node.status().mode, msgs::RobotMode::kProtectiveStop);
}

TEST(RobotNode, LockstepWaitsForEveryDueInput) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  EXPECT_FALSE(node.InputsReady(1));  // nothing yet
  sim.publish_scans = false;
  sim.PublishTick(1);
  EXPECT_FALSE(node.InputsReady(1));  // tick 1 has a depth frame: the scan is due
  sim.publish_scans = true;
  sim.PublishTick(1);
  EXPECT_TRUE(node.InputsReady(1));
}

// Tick k of a follower (robot 2) behind leader robot 1, which drives straight along y = 1 at
// 0.5 m/s from x = leader_start_x_m; the leader's pose of tick k-1 is what counts.
void FollowerTick(Simulator& sim, RobotNodeCore& node, transport::Writer<msgs::RobotPose>& leader,
                  std::uint64_t k, double leader_start_x_m) {
  const double t = static_cast<double>(k - 1) * 0.01;
  if (k >= 2) leader.Write({3, 1, TickTimeNs(k - 1), k - 1, leader_start_x_m + 0.5 * t, 1.0, 0.0, 0.5, 0.0, {}});
  sim.PublishTick(k);
  if (k >= 2) {
    ASSERT_TRUE(node.InputsReady(k)) << k;
  }
  node.Step(TickTimeNs(k), k);
  sim.TakeCommand(k);
}

TEST(RobotNode, FollowerTakesItsSlotBehindTheLeader) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings(Role::kFollower);
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  auto leader = bus.CreateWriter<msgs::RobotPose>(Partition::Team(3), Simulator::Lockstep());
  for (std::uint64_t k = 1; k <= 3000; ++k) ASSERT_NO_FATAL_FAILURE(FollowerTick(sim, node, *leader, k, 2.0));
  const double leader_x = 2.0 + 0.5 * 29.98;
  EXPECT_NEAR(sim.plant.x_m, leader_x - 1.0, 0.1);
  EXPECT_NEAR(sim.plant.y_m, 1.0, 0.05);
}

TEST(RobotNode, AFollowerStopsForTheRehabiliteeInItsWayToo) {
  // The leader drives off along y = 1; the rehabilitee stands on that line 1.75 m ahead of the
  // follower. The follower reads her tag as the leader does and stops for her.
  transport::InProcessBus bus;
  const NodeSettings s = Settings(Role::kFollower);
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  const Vec2 person{1.75, 1.0};
  sim.person = [&](std::int64_t) { return person; };
  RobotNodeCore node(bus, s);
  auto leader = bus.CreateWriter<msgs::RobotPose>(Partition::Team(3), Simulator::Lockstep());
  double min_gap = GapToStandingPerson(sim, person);
  bool stopped_for_her = false;
  for (std::uint64_t k = 1; k <= 1000; ++k) {
    ASSERT_NO_FATAL_FAILURE(FollowerTick(sim, node, *leader, k, 2.5));
    min_gap = std::min(min_gap, GapToStandingPerson(sim, person));
    stopped_for_her = stopped_for_her || node.status().stop_reason == msgs::StopReason::kPersonTooClose;
  }
  EXPECT_TRUE(stopped_for_her);
  // It stops at the allowed distance and brakes a little past it (0.334 m here).
  EXPECT_GT(min_gap, s.allowed_person_distance_m - 0.03);
}

// Setup h, 61-64 s: a follower stopped for her standing in its way, its slot beyond her. Her tag's
// noise lets the stop release now and then and the follower creeps at her at a few cm/s before it
// stops again. That creeping restarted the wait for making room (it asked for wheel speeds under
// 0.05 m/s), and the follower crept from 0.303 to 0.274 m of her instead. Here: she stands 1.75 m
// ahead of a follower whose leader drives off; her tag reads with 5 cm of noise per axis (the
// simulator's). Returns the tick of the first make-room manoeuvre (0: none in 10 s) and the
// smallest gap to her.
std::pair<std::uint64_t, double> FollowerStoppedByHerNoisyTag(std::uint64_t seed) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings(Role::kFollower);
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  const Vec2 person{1.75, 1.0};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> tag_noise(0.0, 0.05);
  sim.person = [&](std::int64_t) { return person + Vec2{tag_noise(rng), tag_noise(rng)}; };
  RobotNodeCore node(bus, s);
  auto leader = bus.CreateWriter<msgs::RobotPose>(Partition::Team(3), Simulator::Lockstep());
  double min_gap = INFINITY;
  std::uint64_t first = 0;
  for (std::uint64_t k = 1; k <= 1000; ++k) {
    FollowerTick(sim, node, *leader, k, 2.5);
    if (::testing::Test::HasFatalFailure()) break;
    min_gap = std::min(min_gap, GapToStandingPerson(sim, person));
    if (!first && node.status().make_room_manoeuvres) first = k;
  }
  return {first, min_gap};
}

TEST(RobotNode, CreepingAtHerDoesNotRestartTheWaitForMakingRoom) {
  // Ten noise seeds. With the 0.05 m/s rule 3 of them made no room within 10 s (seeds 2, 8, 9);
  // seed 9 still makes none: the tracked position of her wanders more than 0.15 m, which reads as
  // her walking on and restarts the wait too.
  int made_room = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto [first, min_gap] = FollowerStoppedByHerNoisyTag(seed);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    std::printf("tag noise seed %llu: first make-room manoeuvre at %.2f s, closest %.3f m\n",
                static_cast<unsigned long long>(seed), static_cast<double>(first) * 0.01, min_gap);
    if (first > 0) ++made_room;
    EXPECT_GT(min_gap, Settings().allowed_person_distance_m) << "seed " << seed;
  }
  EXPECT_GE(made_room, 9);
}

// The follower drives along y = 1 behind its leader while the rehabilitee walks towards it on
// that line at 0.5 m/s and stands still at x = 2.2. Returns the follower's speed at the first
// tick she is inside the allowed distance (ground truth), and the smallest gap.
struct MeetingHeadOn {
  double speed_when_inside_mps = NAN;
  double min_gap_m = INFINITY;
};
MeetingHeadOn FollowerMeetsTheRehabiliteeHeadOn(double person_lookahead_s) {
  transport::InProcessBus bus;
  NodeSettings s = Settings(Role::kFollower);
  s.person_lookahead_s = person_lookahead_s;
  s.person_approach_deceleration_mps2 = 0.0;  // the stop alone
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  sim.person = [](std::int64_t t) { return Vec2{std::max(4.0 - 0.5 * static_cast<double>(t) * 1e-9, 2.2), 1.0}; };
  RobotNodeCore node(bus, s);
  auto leader = bus.CreateWriter<msgs::RobotPose>(Partition::Team(3), Simulator::Lockstep());
  MeetingHeadOn out;
  for (std::uint64_t k = 1; k <= 600; ++k) {
    FollowerTick(sim, node, *leader, k, 2.0);
    if (::testing::Test::HasFatalFailure()) return out;
    const double gap = GapToStandingPerson(sim, sim.person(TickTimeNs(k)));
    out.min_gap_m = std::min(out.min_gap_m, gap);
    if (std::isnan(out.speed_when_inside_mps) && gap < s.allowed_person_distance_m) out.speed_when_inside_mps = sim.Speed();
  }
  return out;
}

TEST(RobotNode, TheStopForTheRehabiliteeLooksAheadWhenSheWalksTowardsTheRobot) {
  // Closing at ~1 m/s, the gap now alone stops the robot too late: it is still driving at her
  // when she is inside the allowed distance. Looking 0.3 s ahead it has stopped by then.
  const MeetingHeadOn now_only = FollowerMeetsTheRehabiliteeHeadOn(0.0);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  const MeetingHeadOn ahead = FollowerMeetsTheRehabiliteeHeadOn(NodeSettings{}.person_lookahead_s);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  ASSERT_FALSE(std::isnan(now_only.speed_when_inside_mps));
  ASSERT_FALSE(std::isnan(ahead.speed_when_inside_mps));
  EXPECT_GT(now_only.speed_when_inside_mps, 0.2) << "min gap " << now_only.min_gap_m;
  EXPECT_LT(std::abs(ahead.speed_when_inside_mps), 0.05) << "min gap " << ahead.min_gap_m;
  EXPECT_GT(ahead.min_gap_m, now_only.min_gap_m + 0.03);
}

// The leader is made to drive a left turn at 0.7 m/s and 1.5 rad/s (a radius of 0.47 m; setup g at
// 48.7 s: 0.6 m/s at 1.5 rad/s) from 1 s on, whatever it commands; the rehabilitee stands ahead
// on the inside of the turn. Returns the ground-truth gaps at the first step the node stops for
// her: now, and 0.3 s ahead with the robot driving straight on or along its arc.
struct TurningTowardsHer {
  double gap_now_m = NAN, straight_ahead_m = NAN, arc_ahead_m = NAN;
};
TurningTowardsHer LeaderTurnsTowardsHer() {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 0.0, 0.0});
  const dynamics::BodyVelocity turn{0.7, 1.5};
  const Vec2 her{0.066, 0.929};  // on the turn's circle, 3 rad round it from the start
  sim.person = [her](std::int64_t) { return her; };
  sim.driven = dynamics::BodyVelocity{0.0, 0.0};
  RobotNodeCore node(bus, s);
  TurningTowardsHer out;
  const double ahead_s = s.person_lookahead_s;
  const double radii = 0.2 + 0.25;
  for (std::uint64_t k = 1; k <= 300; ++k) {
    if (k == 101) sim.driven = turn;
    RunTicks(sim, node, k, k);
    if (::testing::Test::HasFatalFailure()) return out;
    if (node.status().stop_reason != msgs::StopReason::kPersonTooClose) continue;
    EXPECT_GT(k, 101u) << "stopped for her before it turned";
    const Pose2D me{sim.plant.x_m, sim.plant.y_m, sim.plant.heading_rad};
    out.gap_now_m = GapToStandingPerson(sim, her);
    out.straight_ahead_m = Norm(her - RobotToWorld(me, {turn.speed_mps * ahead_s, 0.0})) - radii;
    out.arc_ahead_m = Norm(her - RobotToWorld(me, dynamics::DisplacementAlongArc(turn, ahead_s))) - radii;
    return out;
  }
  ADD_FAILURE() << "never stopped for her";
  return out;
}

TEST(RobotNode, TheStopForTheRehabiliteeLooksAheadAlongTheTurnTheRobotDrives) {
  // Taken as driving straight on, the turning robot would stop only ~0.1 s later, 3 cm nearer to
  // her (the straight-on gap ahead falls below the allowed distance after the arc's).
  const TurningTowardsHer t = LeaderTurnsTowardsHer();
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  const double allowed = Settings().allowed_person_distance_m;
  std::printf("stopped with the gap now %.3f m, ahead straight on %.3f m, along the arc %.3f m\n", t.gap_now_m,
              t.straight_ahead_m, t.arc_ahead_m);
  EXPECT_GT(t.gap_now_m, allowed);
  EXPECT_GT(t.straight_ahead_m, allowed) << "a straight-on look-ahead would have stopped it by then";
  EXPECT_LT(t.arc_ahead_m, allowed + 0.01);
}

// The follower drives at 0.8 m/s towards its slot behind a leader far ahead; the rehabilitee walks
// ahead of it on its line at 0.5 m/s from 0.95 m ahead of its body and stops dead at 2.6 s (setup
// h, 61.6 s), her tag's fixes with 5 cm of noise (seeded). Returns the follower's speed when she
// stops and the smallest gap (ground truth).
struct CatchingUp {
  double speed_when_she_stops_mps = NAN;
  double min_gap_m = INFINITY;
};
CatchingUp FollowerCatchesUpWithHerAsSheStops(double person_approach_deceleration_mps2, std::uint64_t seed) {
  transport::InProcessBus bus;
  NodeSettings s = Settings(Role::kFollower);
  s.person_approach_deceleration_mps2 = person_approach_deceleration_mps2;
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  const double stop_s = 2.6;
  auto her = [stop_s](double t_s) { return Vec2{1.4 + 0.5 * std::min(t_s, stop_s), 1.0}; };
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> tag_noise(0.0, 0.05);
  sim.person = [&](std::int64_t t_ns) {
    return her(static_cast<double>(t_ns) * 1e-9) + Vec2{tag_noise(rng), tag_noise(rng)};
  };
  RobotNodeCore node(bus, s);
  auto leader = bus.CreateWriter<msgs::RobotPose>(Partition::Team(3), Simulator::Lockstep());
  CatchingUp out;
  for (std::uint64_t k = 1; k <= 600; ++k) {
    FollowerTick(sim, node, *leader, k, 6.0);
    if (::testing::Test::HasFatalFailure()) return out;
    const double t_s = static_cast<double>(k - 1) * 0.01;
    if (std::isnan(out.speed_when_she_stops_mps) && t_s >= stop_s) out.speed_when_she_stops_mps = sim.Speed();
    out.min_gap_m = std::min(out.min_gap_m, GapToStandingPerson(sim, her(t_s)));
  }
  return out;
}

TEST(RobotNode, CatchingUpWithHerTheRobotCanStopShouldSheStop) {
  // The stop alone fires once her track shows she stopped, and the track runs on after a dead
  // stop: a follower catching up at full speed is inside the allowed distance now and then before
  // it stands. Limited to the speed it can stop from short of the allowed distance (and the
  // margin) of where she is should she stop, it never is. It is slower when she stops (0.37-0.71
  // m/s over the seeds, against 0.8), closer to her than its following distance; at that distance
  // it keeps up with her (LeaderFollowsTheWalkingPersonAtItsFollowingDistance).
  double stop_only_closest = INFINITY;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const CatchingUp stop_only = FollowerCatchesUpWithHerAsSheStops(0.0, seed);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    const CatchingUp limited = FollowerCatchesUpWithHerAsSheStops(3.0, seed);  // the measured setting (deploy/scenarios/EXPERIMENTS.md)
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    std::printf("seed %llu: stop only %.2f m/s when she stops, closest %.3f m; limited %.2f m/s, closest %.3f m\n",
                static_cast<unsigned long long>(seed), stop_only.speed_when_she_stops_mps, stop_only.min_gap_m,
                limited.speed_when_she_stops_mps, limited.min_gap_m);
    stop_only_closest = std::min(stop_only_closest, stop_only.min_gap_m);
    EXPECT_GE(limited.min_gap_m, Settings().allowed_person_distance_m) << "seed " << seed;
    EXPECT_GT(limited.speed_when_she_stops_mps, 0.35) << "seed " << seed;
  }
  EXPECT_LT(stop_only_closest, Settings().allowed_person_distance_m);
}

// The leader stops for the rehabilitee standing 0.25 m ahead of it and starts making room after
// make_room_after_s; at 2.0 s, while it turns away, she steps 0.15 m towards it at 0.5 m/s.
// Returns whether it stopped for her during the manoeuvre.
bool StopsForHerWhileMakingRoom(double person_lookahead_s) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.person_lookahead_s = person_lookahead_s;
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  sim.person = [](std::int64_t t_ns) {
    const double t = static_cast<double>(t_ns) * 1e-9;
    return Vec2{0.7 - std::clamp(0.5 * (t - 2.0), 0.0, 0.15), 1.0};
  };
  RobotNodeCore node(bus, s);
  bool stopped_while_making_room = false;
  for (std::uint64_t k = 1; k <= 300; ++k) {
    RunTicks(sim, node, k, k);
    if (::testing::Test::HasFatalFailure()) return false;
    if (k > 160 && node.status().make_room_manoeuvres == 1 &&
        node.status().stop_reason == msgs::StopReason::kPersonTooClose)
      stopped_while_making_room = true;
  }
  EXPECT_EQ(node.status().make_room_manoeuvres, 1u);
  return stopped_while_making_room;
}

TEST(RobotNode, MakingRoomTheRobotStillStopsWhenSheStepsTowardsIt) {
  EXPECT_TRUE(StopsForHerWhileMakingRoom(NodeSettings{}.person_lookahead_s));
  // The gap now only (the paper's rule): she never counts while it makes room.
  EXPECT_FALSE(StopsForHerWhileMakingRoom(0.0));
}

TEST(RobotNode, ThePersonLookAheadIsConfiguredAndCheckedAtStartUp) {
  config::RobotNodeConfig node;
  config::ParseText("team_id: 3 robot_id: 1 role: LEADER", "node.pbtxt", &node);
  const config::RobotConfig robot = config::LoadRobotConfig(config::DefaultRobotConfigPath());
  // The schema's default is the settings' default.
  EXPECT_DOUBLE_EQ(MakeNodeSettings(node, robot, "node.pbtxt").person_lookahead_s, NodeSettings{}.person_lookahead_s);
  node.set_person_lookahead_s(0.0);  // the paper's Figure 6: the gap now only
  EXPECT_TRUE(config::CheckFieldRules(node, "node.pbtxt").empty());
  EXPECT_DOUBLE_EQ(MakeNodeSettings(node, robot, "node.pbtxt").person_lookahead_s, 0.0);
  ExpectOneProblemNaming("person_lookahead_s: 2.5");
}

TEST(RobotNode, TheApproachSpeedLimitIsOffByDefaultConfiguredAndCheckedAtStartUp) {
  config::RobotNodeConfig node;
  config::ParseText("team_id: 3 robot_id: 1 role: LEADER", "node.pbtxt", &node);
  const config::RobotConfig robot = config::LoadRobotConfig(config::DefaultRobotConfigPath());
  const NodeSettings defaults = MakeNodeSettings(node, robot, "node.pbtxt");
  // The schema's defaults are the settings' defaults: off, 8 cm margin.
  EXPECT_DOUBLE_EQ(defaults.person_approach_deceleration_mps2, NodeSettings{}.person_approach_deceleration_mps2);
  EXPECT_DOUBLE_EQ(defaults.person_approach_deceleration_mps2, 0.0);
  EXPECT_DOUBLE_EQ(defaults.person_approach_margin_m, NodeSettings{}.person_approach_margin_m);
  config::ParseText("team_id: 3 robot_id: 1 role: LEADER person_approach_deceleration_mps2: 3 person_approach_margin_m: 0.1",
                    "node.pbtxt", &node);
  EXPECT_TRUE(config::CheckFieldRules(node, "node.pbtxt").empty());
  EXPECT_DOUBLE_EQ(MakeNodeSettings(node, robot, "node.pbtxt").person_approach_deceleration_mps2, 3.0);
  EXPECT_DOUBLE_EQ(MakeNodeSettings(node, robot, "node.pbtxt").person_approach_margin_m, 0.1);
  ExpectOneProblemNaming("person_approach_deceleration_mps2: -1");
}

TEST(RobotNode, TheLocalisationSectionReachesThePoseFilter) {
  config::RobotNodeConfig node;
  config::ParseText("team_id: 3 robot_id: 1 role: LEADER rfid_tag_pitch_m: 0.3", "node.pbtxt", &node);
  config::RobotConfig robot = config::LoadRobotConfig(config::DefaultRobotConfigPath());
  const NodeSettings shipped = MakeNodeSettings(node, robot, "node.pbtxt");
  EXPECT_EQ(shipped.pose_filter.fix_model, estimation::FixModel::kInflatedGaussian);
  EXPECT_EQ(config::RobotConfig{}.localisation().fix_model(), config::Localisation::INFLATED_GAUSSIAN);
  EXPECT_DOUBLE_EQ(shipped.pose_filter.slip_fraction, config::RobotConfig{}.localisation().slip_fraction());
  EXPECT_DOUBLE_EQ(shipped.pose_filter.tag_pitch_m, 0.3);
  robot.mutable_localisation()->set_fix_model(config::Localisation::CELL);
  robot.mutable_localisation()->set_slip_fraction(0.2);
  const NodeSettings cells = MakeNodeSettings(node, robot, "node.pbtxt");
  EXPECT_EQ(cells.pose_filter.fix_model, estimation::FixModel::kCell);
  EXPECT_DOUBLE_EQ(cells.pose_filter.slip_fraction, 0.2);
  robot.mutable_localisation()->set_slip_fraction(0.0);
  const std::vector<std::string> problems = config::CheckFieldRules(robot, "robot.pbtxt");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("slip_fraction"), std::string::npos) << problems[0];
}

TEST(RobotNode, RealTimeStepIsDueOnlyForItsOwnEncoders) {
  // Encoders are robot-scoped: a teammate's, in its own partition, never reach this node. A sample
  // with another robot's key in this robot's partition (a misconfigured driver) wakes the
  // node's trigger reader but must not make a control step due.
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.lockstep = false;
  RobotNodeCore node(bus, s);
  auto teammate = bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(s.team_id, 2));
  auto encoders = bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(s.team_id, s.robot_id));
  const std::int64_t now_ns = 1'000'000'000'000;
  teammate->Write({s.team_id, 2, now_ns - 3'000'000, 0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_FALSE(node.trigger()->WaitForData(std::chrono::milliseconds(0)));
  encoders->Write({s.team_id, 2, now_ns - 2'000'000, 0, 0.0, 0.0, 0.0, 0.0});  // wrong key
  EXPECT_TRUE(node.trigger()->WaitForData(std::chrono::milliseconds(0)));
  EXPECT_FALSE(node.NewOwnEncoders(now_ns));
  encoders->Write({s.team_id, s.robot_id, now_ns - 1'000'000, 0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_TRUE(node.NewOwnEncoders(now_ns));
  EXPECT_TRUE(node.NewOwnEncoders(now_ns));  // still pending: no step has used it yet
  node.Step(now_ns, 0);
  EXPECT_FALSE(node.NewOwnEncoders(now_ns + 1'000'000));
  EXPECT_EQ(node.status().control_cycles, 1u);
}

TEST(RobotNode, StaleEncodersCutTheMotorsInsteadOfPushingAgainstAFrozenReading) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 1500));
  ASSERT_GT(sim.Speed(), 0.3);
  // The encoder feed dies; everything else keeps coming.
  auto silent = std::move(sim.encoders);
  sim.encoders = bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(99, 1), Simulator::Lockstep());
  double min_speed = 1.0;
  for (std::uint64_t k = 1501; k <= 1800; ++k) {
    sim.PublishTick(k);
    node.Step(TickTimeNs(k), k);
    sim.TakeCommand(k);
    min_speed = std::min(min_speed, sim.Speed());
    if (k > 1510) {
      EXPECT_EQ(sim.volts.left_v, 0.0) << k;
      EXPECT_EQ(sim.volts.right_v, 0.0) << k;
    }
  }
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kPoseStale);
  EXPECT_GE(min_speed, -0.01) << "the robot must never be driven backwards";
  EXPECT_LT(std::abs(sim.Speed()), 0.05);
}

TEST(RobotNode, ForgedFutureSamplesImplausibleRatesAndWheelJumpsAreDropped) {
  transport::InProcessBus bus;
  const NodeSettings s = Settings();
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  auto forger = bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(3, 1), Simulator::Lockstep());
  auto forged_scan = bus.CreateWriter<msgs::ObstacleScan>(Partition::Robot(3, 1), Simulator::Lockstep());
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 500));
  // Lockstep: a sample of a later tick is never legitimate while tick 501 is awaited.
  forger->Write({3, 1, TickTimeNs(510), 510, 0, 0, -20.0, -20.0});
  EXPECT_FALSE(node.InputsReady(501));
  EXPECT_EQ(node.status().dropped.out_of_range, 1u);
  // A wheel-angle jump of 1000 rad in 10 ms.
  forger->Write({3, 1, TickTimeNs(500) + 1, 500, 1000.0, 1000.0, 5.0, 5.0});
  EXPECT_FALSE(node.InputsReady(501));
  EXPECT_GE(node.status().dropped.out_of_range, 2u);
  // A scan whose approach rate is finite but absurd (F2 would be infinite).
  msgs::ObstacleScan bad;
  bad.team_id = 3;
  bad.robot_id = 1;
  bad.stamp_ns = TickTimeNs(500) + 2;
  bad.sim_tick = 500;
  bad.max_range_m = 4.5;
  bad.eq8_status = {msgs::SectorStatus::kOutsideFieldOfView, msgs::SectorStatus::kObstacle,
                    msgs::SectorStatus::kObstacle, msgs::SectorStatus::kOutsideFieldOfView};
  bad.eq8_range_m = {0, 1.0, 1.0, 0};
  bad.eq8_approach_rate_compensated_mps = {0, -1e308, -1e308, 0};
  forged_scan->Write(bad);
  EXPECT_FALSE(node.InputsReady(501));
  EXPECT_GE(node.status().dropped.out_of_range, 3u);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 501, 1000));
  EXPECT_TRUE(std::isfinite(sim.volts.left_v));
  EXPECT_GT(sim.Speed(), 0.3);
  EXPECT_NEAR(node.pose_estimate().pose.x_m, sim.plant.x_m, 0.1);
}

TEST(RobotNode, RealTimeCountsMissedControlDeadlines) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.lockstep = false;
  RobotNodeCore node(bus, s);
  std::int64_t t = 1'000'000'000'000;
  for (int i = 0; i < 10; ++i) node.Step(t += 10'000'000, 0);  // on time
  EXPECT_EQ(node.status().missed_control_deadlines, 0u);
  node.Step(t += 40'000'000, 0);  // 40 ms late
  node.Step(t += 10'000'000, 0);
  EXPECT_EQ(node.status().missed_control_deadlines, 1u);
  EXPECT_EQ(node.status().control_cycles, 12u);
}

// ---- supervised roles ----------------------------------------------------------------------

msgs::RoleAssignment Assignment(std::uint64_t epoch, std::uint32_t supervisor, std::int64_t stamp_ns,
                                std::vector<msgs::SlotAssignment> slots) {
  msgs::RoleAssignment a;
  a.team_id = 3;
  a.stamp_ns = stamp_ns;
  a.epoch = epoch;
  a.supervisor_id = supervisor;
  for (const auto& slot : slots)
    if (slot.role == msgs::RobotRole::kLeader) a.leader_robot_id = slot.robot_id;
  a.slots = std::move(slots);
  return a;
}
const msgs::SlotAssignment kRobot1Leads{1, msgs::RobotRole::kLeader, 0.0, 0.0};
const msgs::SlotAssignment kRobot2Leads{2, msgs::RobotRole::kLeader, 0.0, 0.0};
const msgs::SlotAssignment kRobot1Follows{1, msgs::RobotRole::kFollower, -1.0, 0.0};
const msgs::SlotAssignment kRobot2Follows{2, msgs::RobotRole::kFollower, -1.0, 0.0};

TEST(SupervisedNode, WaitsForAnAssignmentAndActsOnTheHighestEpochOnly) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.supervised = true;
  s.role = Role::kUnassigned;
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  auto roles = bus.CreateWriter<msgs::RoleAssignment>(Partition::Team(3), Simulator::Lockstep());
  EXPECT_FALSE(node.WaitForPeers(std::chrono::milliseconds(0)));  // lockstep start-up: no role yet
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 1, 200));
  EXPECT_EQ(node.status().mode, msgs::RobotMode::kStarting);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kNoRole);
  EXPECT_NEAR(sim.Speed(), 0.0, 1e-3) << "no movement before an assignment names the robot";

  roles->Write(Assignment(5, 1, 0, {kRobot1Leads, kRobot2Follows}));
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 201, 800));
  EXPECT_EQ(node.role(), Role::kLeader);
  EXPECT_EQ(node.status().role, msgs::RobotRole::kLeader);
  EXPECT_EQ(node.status().role_epoch, 5u);
  EXPECT_EQ(node.status().role_supervisor_id, 1u);
  EXPECT_GT(sim.Speed(), 0.2);

  // A stale supervisor's older epoch, and another supervisor reusing epoch 5: both fenced off.
  const auto dropped_before = node.status().dropped.out_of_order;
  roles->Write(Assignment(4, 2, 0, {kRobot2Leads, kRobot1Follows}));
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 801, 810));
  roles->Write(Assignment(5, 2, 0, {kRobot2Leads, kRobot1Follows}));
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 811, 820));
  EXPECT_EQ(node.status().dropped.out_of_order, dropped_before + 2);
  EXPECT_EQ(node.role(), Role::kLeader);
  EXPECT_EQ(node.status().role_epoch, 5u);

  // Garbage assignments are dropped and counted, never acted on.
  auto bad = Assignment(9, 1, 0, {kRobot2Leads, kRobot1Follows});
  bad.slots[1].slot_offset_x_m = NAN;
  roles->Write(bad);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 821, 830));
  bad = Assignment(9, 1, 0, {kRobot1Follows, kRobot2Follows});  // no leader
  roles->Write(bad);
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 831, 840));
  EXPECT_EQ(node.status().dropped.non_finite, 1u);
  EXPECT_EQ(node.status().dropped.out_of_range, 1u);
  EXPECT_EQ(node.status().role_epoch, 5u);

  // A newer epoch without this robot: it stops (no role) and says so.
  roles->Write(Assignment(6, 1, 0, {kRobot2Leads}));
  ASSERT_NO_FATAL_FAILURE(RunTicks(sim, node, 841, 1000));
  EXPECT_EQ(node.role(), Role::kUnassigned);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kNoRole);
  EXPECT_EQ(node.status().mode, msgs::RobotMode::kProtectiveStop);
  EXPECT_TRUE(sim.braking);
}

TEST(SupervisedNode, PromotedFollowerTakesTheLeadAndADemotedLeaderFollows) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.supervised = true;
  s.role = Role::kUnassigned;
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  auto roles = bus.CreateWriter<msgs::RoleAssignment>(Partition::Team(3), Simulator::Lockstep());
  auto other = bus.CreateWriter<msgs::RobotPose>(Partition::Team(3), Simulator::Lockstep());
  roles->Write(Assignment(1, 1, 0, {kRobot2Leads, kRobot1Follows}));
  for (std::uint64_t k = 1; k <= 1500; ++k) {
    if (k == 700) roles->Write(Assignment(2, 1, 0, {kRobot1Leads}));  // robot 2 died
    // Robot 2 drives ahead at 0.5 m/s until it dies at tick 700.
    const double t = static_cast<double>(k - 1) * 0.01;
    if (k >= 2 && k < 700) other->Write({3, 2, TickTimeNs(k - 1), k - 1, 2.0 + 0.5 * t, 1.0, 0.0, 0.5, 0.0, {}});
    sim.PublishTick(k);
    if (k >= 2 && k < 700) {
      ASSERT_TRUE(node.InputsReady(k)) << k;
    }
    node.Step(TickTimeNs(k), k);
    sim.TakeCommand(k);
    if (k == 650) {
      EXPECT_EQ(node.role(), Role::kFollower);
      EXPECT_EQ(node.leader_robot_id(), 2u);
      EXPECT_EQ(node.status().leader_robot_id, 2u);
    }
  }
  EXPECT_EQ(node.role(), Role::kLeader);
  // As leader it follows the person (1 m behind, eq 7's equilibrium).
  const Vec2 person = sim.person(TickTimeNs(1500));
  EXPECT_NEAR(std::hypot(person.x - sim.plant.x_m, person.y - sim.plant.y_m), 1.0, 0.15);
}

// Robot 1, the right inner follower of a wedge of four followers (spacing 0.6 m), behind a leader
// that drives along y = 1 and scouts a 1.2 m passage (narrower than the wedge's 1.8 m) from x = 4.5
// to 5: the team files; robot 1 takes its place in the column (1.2 m behind, on the trail) and
// spreads out again once it is past the passage.
TEST(SupervisedNode, AWedgeFollowerFilesThroughAPassageTheLeaderScoutedAndSpreadsOutAfter) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.supervised = true;
  s.role = Role::kUnassigned;
  Simulator sim(bus, s, {0.8, 0.7, 0.0});
  // The rehabilitee walks 1 m ahead of the leader (not on it: every robot keeps off her).
  sim.person = [](std::int64_t t) { return Vec2{3.0 + 0.5 * static_cast<double>(t) * 1e-9, 1.0}; };
  RobotNodeCore node(bus, s);
  auto roles = bus.CreateWriter<msgs::RoleAssignment>(Partition::Team(3), Simulator::Lockstep());
  auto leader = bus.CreateWriter<msgs::RobotPose>(Partition::Team(3), Simulator::Lockstep());
  const auto wedge = formation::FollowerSlotOffsets(formation::Shape::kWedge, 4, 0.6);
  std::vector<msgs::SlotAssignment> slots{{2, msgs::RobotRole::kLeader, 0.0, 0.0}};
  const std::uint32_t followers[] = {5, 1, 6, 7};
  for (std::size_t i = 0; i < 4; ++i) slots.push_back({followers[i], msgs::RobotRole::kFollower, wedge[i].x, wedge[i].y});
  roles->Write(Assignment(1, 1, 0, slots));
  double max_filed_y_error_m = 0.0;
  for (std::uint64_t k = 1; k <= 3000; ++k) {
    const double t = static_cast<double>(k - 1) * 0.01;
    msgs::RobotPose p{3, 2, TickTimeNs(k - 1), k - 1, 2.0 + 0.5 * t, 1.0, 0.0, 0.5, 0.0, {}};
    if (p.x_m >= 4.5 && p.x_m <= 5.0) p.passage_width_m = 1.2;
    if (k >= 2) leader->Write(p);
    sim.PublishTick(k);
    if (k >= 2) {
      ASSERT_TRUE(node.InputsReady(k)) << k;
    }
    node.Step(TickTimeNs(k), k);
    sim.TakeCommand(k);
    if (k == 400) {  // before the passage: the wedge slot
      EXPECT_NEAR(node.status().slot_offset_x_m, wedge[1].x, 1e-9);
      EXPECT_NEAR(node.status().slot_offset_y_m, wedge[1].y, 1e-9);
    }
    if (k == 1100) {  // filed: 1.2 m behind the leader on its trail
      EXPECT_NEAR(node.status().slot_offset_x_m, -1.2, 1e-9);
      EXPECT_NEAR(node.status().slot_offset_y_m, 0.0, 1e-9);
    }
    if (k >= 1300 && k <= 1500) max_filed_y_error_m = std::max(max_filed_y_error_m, std::abs(sim.plant.y_m - 1.0));
  }
  EXPECT_LT(max_filed_y_error_m, 0.1) << "the filed follower drives on the leader's trail";
  // Past the passage (x > 5 + 3 + 1 m): back in the wedge, 0.3 m right of the trail.
  EXPECT_NEAR(node.status().slot_offset_x_m, wedge[1].x, 1e-9);
  EXPECT_NEAR(node.status().slot_offset_y_m, wedge[1].y, 1e-9);
  EXPECT_NEAR(sim.plant.y_m, 0.7, 0.1);
  EXPECT_NEAR(sim.plant.x_m, 2.0 + 0.5 * 29.99 - 0.52, 0.25);
}

TEST(SupervisedNode, RealTimeExpiredAssignmentStopsAndAStallWaitsForAFreshAssignment) {
  transport::InProcessBus bus;
  NodeSettings s = Settings();
  s.lockstep = false;
  s.supervised = true;
  s.role = Role::kUnassigned;
  s.max_assignment_age_s = 0.5;
  s.role_confirm_gap_s = 0.3;
  Simulator sim(bus, s, {0.0, 1.0, 0.0});
  RobotNodeCore node(bus, s);
  auto roles = bus.CreateWriter<msgs::RoleAssignment>(Partition::Team(3));
  bool refresh = true;
  auto step = [&](std::uint64_t k) {
    if (refresh && k % 20 == 1) roles->Write(Assignment(3, 1, TickTimeNs(k), {kRobot1Leads}));
    sim.PublishTick(k);
    node.Step(TickTimeNs(k), 0);
    sim.TakeCommand(0);
  };
  for (std::uint64_t k = 1; k <= 500; ++k) step(k);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kNone);
  EXPECT_GT(sim.Speed(), 0.2);
  // The supervisor goes silent: after max_assignment_age_s the robot stops.
  refresh = false;
  for (std::uint64_t k = 501; k <= 520; ++k) step(k);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kNone);  // last refresh 0.39 s ago
  for (std::uint64_t k = 521; k <= 600; ++k) step(k);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kAssignmentExpired);
  refresh = true;
  for (std::uint64_t k = 601; k <= 700; ++k) step(k);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kNone);

  // The node's own loop stalls for 0.5 s (SIGSTOP): it must not act on its old role until an
  // assignment stamped after it resumed arrives.
  // Meanwhile the supervisor keeps sending; those assignments are stamped before the node resumed.
  for (std::uint64_t k = 701; k < 750; k += 20) roles->Write(Assignment(3, 1, TickTimeNs(k), {kRobot1Leads}));
  refresh = false;
  sim.PublishTick(750);
  node.Step(TickTimeNs(750), 0);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kRoleUnconfirmed);
  for (std::uint64_t k = 751; k <= 760; ++k) step(k);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kRoleUnconfirmed);
  EXPECT_TRUE(sim.braking);
  roles->Write(Assignment(3, 1, TickTimeNs(761), {kRobot1Leads}));
  for (std::uint64_t k = 761; k <= 770; ++k) step(k);
  EXPECT_EQ(node.status().stop_reason, msgs::StopReason::kNone);
}

// Fine sectors of 0.1 rad from -0.5 rad: sector i looks along -0.45 + 0.1 i.
msgs::ObstacleScan FineScan(std::int64_t stamp_ns, const std::map<std::size_t, double>& range_by_sector) {
  msgs::ObstacleScan s;
  s.stamp_ns = stamp_ns;
  s.eq8_status = {msgs::SectorStatus::kOutsideFieldOfView, msgs::SectorStatus::kClear, msgs::SectorStatus::kClear,
                  msgs::SectorStatus::kOutsideFieldOfView};
  s.first_sector_start_rad = -0.5;
  s.sector_width_rad = 0.1;
  s.range_m.assign(10, INFINITY);
  s.approach_rate_raw_mps.assign(10, 0.0);
  s.approach_rate_compensated_mps.assign(10, 0.0);
  s.status.assign(10, msgs::SectorStatus::kClear);
  for (const auto& [sector, range] : range_by_sector) {
    s.range_m[sector] = range;
    s.status[sector] = msgs::SectorStatus::kObstacle;
  }
  return s;
}

TEST(ObstacleInputs, PassageWidthIsTheNearestObstacleEachSideAheadLeavingOutThePersonAndOldScans) {
  ObstacleInputs inputs{fusion::SectorFusionSettings{}};
  const std::int64_t t = 1'000'000'000;
  // Door posts 2 m away at +-0.25 rad (0.495 m either side), the person 1 m ahead at 0.05 rad,
  // and a wall 3.5 m away at 0.35 rad (beyond the 3 m scouting range).
  inputs.OnScan(FineScan(t, {{7, 2.0}, {2, 2.0}, {5, 1.0}, {8, 3.5}}));
  const double post_m = 2.0 * std::sin(0.25);
  EXPECT_NEAR(inputs.PassageWidth(t, 0.1, 3.0, Vec2{1.0, 0.0}, 0.55), 2.0 * post_m, 1e-9);
  // Not leaving the person out: the person's side is 0.05 m from the centre line.
  EXPECT_NEAR(inputs.PassageWidth(t, 0.1, 3.0, std::nullopt, 0.55), post_m + 1.0 * std::sin(0.05), 1e-9);
  // Scouting only 1.5 m ahead: only the person (left) is in range, nothing on the right.
  EXPECT_NEAR(inputs.PassageWidth(t, 0.1, 1.5, std::nullopt, 0.0), std::sin(0.05) + 0.5 * msgs::kOpenPassageWidthM,
              1e-9);
  // An old scan says nothing: open.
  EXPECT_DOUBLE_EQ(inputs.PassageWidth(t + 200'000'000, 0.1, 3.0, std::nullopt, 0.0), msgs::kOpenPassageWidthM);
  // Nothing seen: open.
  inputs.OnScan(FineScan(t, {}));
  EXPECT_DOUBLE_EQ(inputs.PassageWidth(t, 0.1, 3.0, std::nullopt, 0.0), msgs::kOpenPassageWidthM);
}


// Figure 6's stop for something moving in, with the optional turning share: the ego-compensated
// approach rate must beat the bare threshold plus a share of the robot's own turning as the sector
// sees it. The numbers are setup d's: a table edge 0.5 m from the camera read as approaching at
// 0.335 m/s while the robot turned in place at 1.5 rad/s.
TEST(ObstacleInputs, WithATurningShareAMovingObstacleMustApproachFasterThanTurningCanFake) {
  ObstacleInputs inputs{fusion::SectorFusionSettings{}};
  const std::int64_t t = 1'000'000'000;
  msgs::ObstacleScan scan = FineScan(t, {{5, 0.5}});
  scan.approach_rate_compensated_mps[5] = -0.335;
  inputs.OnScan(scan);
  ObstacleInputs::MovingObstacleTest test;  // 0.35 m from the body edge, 0.25 m/s, share 0 (default)
  test.body_radius_m = 0.2;
  test.yaw_rate_radps = 1.5;
  EXPECT_TRUE(inputs.MovingObstacleWithin(t, 0.1, test)) << "share 0: the bare threshold, 0.335 > 0.25";
  test.ego_motion_share = 0.5;  // threshold 0.25 + 0.5 * 1.5 * 0.5 = 0.625
  EXPECT_FALSE(inputs.MovingObstacleWithin(t, 0.1, test));
  test.yaw_rate_radps = 0.0;  // not turning: the bare threshold
  EXPECT_TRUE(inputs.MovingObstacleWithin(t, 0.1, test));
  // A passer-by walking in at 1 m/s is seen while the robot turns at 1 rad/s (0.25 + 0.25).
  scan.approach_rate_compensated_mps[5] = -1.0;
  inputs.OnScan(scan);
  test.yaw_rate_radps = 1.0;
  EXPECT_TRUE(inputs.MovingObstacleWithin(t, 0.1, test));
  // Share 0: the bare threshold, whatever the robot does.
  scan.approach_rate_compensated_mps[5] = -0.335;
  inputs.OnScan(scan);
  test.ego_motion_share = 0.0;
  test.yaw_rate_radps = 1.5;
  EXPECT_TRUE(inputs.MovingObstacleWithin(t, 0.1, test));
  // Outside the allowed distance (0.5 - 0.2 = 0.3 < 0.35 inside; at 0.6 outside), or an old scan: no.
  EXPECT_FALSE(inputs.MovingObstacleWithin(t + 200'000'000, 0.1, test));
  scan.range_m[5] = 0.6;
  inputs.OnScan(scan);
  EXPECT_FALSE(inputs.MovingObstacleWithin(t, 0.1, test));
}

// Someone walking in from the side, where only the side proximity sensor (0 left, 3 right) sees:
// the stop needs an approach faster than twice the threshold plus what the robot's own turning
// sweeps (|ω|·(range + body radius)); a wall the robot drives along never triggers it.
TEST(ObstacleInputs, ASideSensorSeesSomeoneWalkingInButNotAWallAlongside) {
  ObstacleInputs::MovingObstacleTest test;  // within 0.35 m of the edge, 0.25 m/s
  test.body_radius_m = 0.2;
  auto run = [&](double range_start_m, double approach_mps, double yaw_rate_radps) {
    ObstacleInputs inputs{fusion::SectorFusionSettings{}};
    test.yaw_rate_radps = yaw_rate_radps;
    bool seen = false;
    const std::int64_t t0 = 1'000'000'000;
    for (int k = 0; k <= 10; ++k) {  // 50 Hz for 0.2 s
      const std::int64_t t = t0 + k * 20'000'000;
      const double range = range_start_m - approach_mps * 0.02 * k;
      inputs.OnProximity({3, 1, t, 0, {0.8, 0.8, 0.8, range}, {false, false, false, true}, 0.8});
      inputs.OnScan(FineScan(t, {}));  // the camera sees nothing ahead
      inputs.Fuse(t, 0.0, yaw_rate_radps);
      seen = inputs.MovingObstacleWithin(t, 0.1, test) || seen;
    }
    return seen;
  };
  EXPECT_TRUE(run(0.45, 1.0, 0.0)) << "a passer-by at 1 m/s from the right";
  EXPECT_FALSE(run(0.45, 0.4, 0.0)) << "0.4 m/s is below twice the threshold";
  EXPECT_FALSE(run(0.30, 0.0, 0.0)) << "a wall alongside at 0.3 m";
  EXPECT_FALSE(run(0.45, 1.0, 1.5)) << "turning at 1.5 rad/s sweeps up to 0.75 m/s";
}

// RobotStatus.stop_cause names the sensor whose reading fired the stop, so that a user can tell a
// passer-by walking in from a wall's range noise on a side beam.
TEST(ObstacleInputs, TheMovingObstacleCauseNamesTheSensorThatSawIt) {
  ObstacleInputs::MovingObstacleTest test;
  test.body_radius_m = 0.2;
  const std::int64_t t0 = 1'000'000'000;
  auto cause_after = [&](double side_range_start_m, double side_mps, double sector_range_m, double sector_rate_mps,
                         double front_left_rate_mps = 0.0) {
    ObstacleInputs inputs{fusion::SectorFusionSettings{}};
    msgs::StopCause cause = msgs::StopCause::kNone;
    for (int k = 0; k <= 10; ++k) {
      const std::int64_t t = t0 + k * 20'000'000;
      const double side = side_range_start_m - side_mps * 0.02 * k;
      inputs.OnProximity({3, 1, t, 0, {0.8, 0.8, 0.8, side}, {false, false, false, true}, 0.8});
      msgs::ObstacleScan scan = FineScan(t, {{4, sector_range_m}});
      scan.approach_rate_compensated_mps[4] = sector_rate_mps;
      if (front_left_rate_mps != 0.0) {  // the front-left eq-8 sector, 0.2 m from its corner
        scan.eq8_status[1] = msgs::SectorStatus::kObstacle;
        scan.eq8_range_m[1] = 0.2;
        scan.eq8_approach_rate_compensated_mps[1] = front_left_rate_mps;
      }
      inputs.OnScan(scan);
      inputs.Fuse(t, 0.0, 0.0);
      if (const msgs::StopCause c = inputs.MovingObstacleCause(t, 0.1, test); c != msgs::StopCause::kNone) cause = c;
    }
    return cause;
  };
  EXPECT_EQ(cause_after(0.45, 1.0, 2.0, 0.0), msgs::StopCause::kSideBeam) << "walking in from the right";
  EXPECT_EQ(cause_after(0.8, 0.0, 0.5, -1.0), msgs::StopCause::kKinectSector) << "closing in ahead, 0.3 m from the edge";
  EXPECT_EQ(cause_after(0.8, 0.0, 2.0, 0.0, -1.0), msgs::StopCause::kFrontSector) << "closing in at the front-left";
  EXPECT_EQ(cause_after(0.8, 0.0, 0.5, 0.0), msgs::StopCause::kNone) << "standing ahead";
  EXPECT_EQ(cause_after(0.8, 0.0, 2.0, -1.0), msgs::StopCause::kNone) << "closing in, but beyond the distance";
}

// A passer-by's band (beyond the rehabilitee's 0.35 m, within 0.5 m of the edge): a side beam
// counts an approach over its last 0.2 s of echoes, not its instantaneous rate, whose 3 % range
// noise at 0.45 m reads as approaching every few samples (setup d's low table); inside 0.35 m the
// beam's own rate still counts.
TEST(ObstacleInputs, BeyondHerDistanceASideBeamCountsOnlyASustainedApproach) {
  ObstacleInputs::MovingObstacleTest test;
  test.distance_m = 0.5;
  test.known_body_distance_m = 0.35;
  test.body_radius_m = 0.2;
  // 50 Hz for `seconds`; the right beam's range starts at range_start_m and closes at approach_mps,
  // with Gaussian noise of 3 % of range. Counts the steps the test fires.
  auto fired = [&](double range_start_m, double approach_mps, double seconds, unsigned seed) {
    ObstacleInputs inputs{fusion::SectorFusionSettings{}};
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    int count = 0;
    const std::int64_t t0 = 1'000'000'000;
    const int steps = static_cast<int>(seconds * 50.0);
    for (int k = 0; k <= steps; ++k) {
      const std::int64_t t = t0 + k * 20'000'000;
      const double truth = range_start_m - approach_mps * 0.02 * k;
      const double range = truth * (1.0 + 0.03 * unit(rng));
      inputs.OnProximity({3, 1, t, 0, {range, 0.8, 0.8, 0.8}, {true, false, false, false}, 0.8});
      inputs.OnScan(FineScan(t, {}));
      inputs.Fuse(t, 0.0, 0.0);
      count += inputs.MovingObstacleWithin(t, 0.1, test) ? 1 : 0;
    }
    return count;
  };
  for (unsigned seed = 1; seed <= 5; ++seed) {
    EXPECT_EQ(fired(0.45, 0.0, 60.0, seed), 0) << "a wall 0.45 m beside the standing robot, seed " << seed;
    EXPECT_GT(fired(0.50, 1.0, 0.12, seed), 0) << "someone closing at 1 m/s from 0.5 m, seed " << seed;
  }
  // The beam's instantaneous rate, as the test used it at 0.5 m before the band had its own rule:
  // the wall would fire.
  test.known_body_distance_m = 0.5;
  EXPECT_GT(fired(0.45, 0.0, 60.0, 1), 0);
}

// What lies on a body the robot tracks (the rehabilitee; a follower's leader) counts only within
// known_body_distance_m: she has her own rule, and a leader 0.45 m ahead that slows is no passer-by.
TEST(ObstacleInputs, AReadingOnABodyTheRobotTracksCountsOnlyAtItsOwnDistance) {
  ObstacleInputs inputs{fusion::SectorFusionSettings{}};
  const std::int64_t t = 1'000'000'000;
  ObstacleInputs::MovingObstacleTest test;
  test.distance_m = 0.5;
  test.known_body_distance_m = 0.35;
  test.body_radius_m = 0.2;
  test.camera_x_m = 0.1;
  // Sector 5 looks along 0.05 rad; a reading 0.65 m from the camera (0.45 m from the edge).
  msgs::ObstacleScan scan = FineScan(t, {{5, 0.65}});
  scan.approach_rate_compensated_mps[5] = -1.0;
  inputs.OnScan(scan);
  EXPECT_TRUE(inputs.MovingObstacleWithin(t, 0.1, test)) << "nobody known there: a passer-by";
  test.known_bodies[0] = ObstacleInputs::MovingObstacleTest::KnownBody{{1.0, 0.0}, 0.45};  // her, 0.75 m ahead
  EXPECT_FALSE(inputs.MovingObstacleWithin(t, 0.1, test)) << "the reading lies on her";
  scan.range_m[5] = 0.5;  // 0.3 m from the edge: inside her distance it counts again
  inputs.OnScan(scan);
  EXPECT_TRUE(inputs.MovingObstacleWithin(t, 0.1, test));
  test.known_bodies[0]->centre_m = {0.0, 2.0};  // she is elsewhere
  scan.range_m[5] = 0.65;
  inputs.OnScan(scan);
  EXPECT_TRUE(inputs.MovingObstacleWithin(t, 0.1, test));
}

// A front sector without a valid pixel while the other front sector has data, and its beam
// without an echo: something nearer than the camera ranges that the beam misses. The Kinect does
// not cover the front (a protective stop), and the node may turn on the spot (front_blind). Not
// when the camera sees nothing (a scan without front data does not refresh the scan's age), nor
// when the beam's reading is stale.
TEST(ObstacleInputs, AFrontSectorTheCameraCannotSeeIntoIsBlindNotStale) {
  const std::int64_t t = 1'000'000'000;
  auto fuse = [&](bool camera_sees_elsewhere, bool beam_fresh) {
    ObstacleInputs inputs{fusion::SectorFusionSettings{}};
    inputs.OnProximity({3, 1, beam_fresh ? t : t - 500'000'000, 0, {0.8, 0.8, 0.8, 0.8},
                        {false, false, false, false}, 0.8});  // no echo anywhere
    msgs::ObstacleScan scan = FineScan(t, {{7, 1.7}});        // a table 1.7 m off on the left
    scan.eq8_status[2] = msgs::SectorStatus::kNoData;         // the front-left sector: no pixel
    if (!camera_sees_elsewhere) {
      scan.eq8_status[1] = msgs::SectorStatus::kNoData;
      scan.status.assign(scan.status.size(), msgs::SectorStatus::kNoData);
    }
    inputs.OnScan(scan);
    return inputs.Fuse(t, 0.0, 0.0);
  };
  const FusedObstacles blind = fuse(true, true);
  EXPECT_TRUE(blind.all_valid);
  EXPECT_FALSE(blind.kinect_fresh);
  EXPECT_TRUE(blind.front_blind);
  const FusedObstacles dark = fuse(false, true);
  EXPECT_FALSE(dark.kinect_fresh);
  EXPECT_FALSE(dark.front_blind) << "the camera sees nothing: no scan taken";
  const FusedObstacles stale = fuse(true, false);
  EXPECT_FALSE(stale.all_valid);
  EXPECT_FALSE(stale.front_blind) << "the beam's reading is stale";
}

// Something nearer than the camera ranges in the path (a fine sector kTooClose: a table leg
// 6-12 cm ahead of the body, between the two front beams, which see nothing): the front sensor on
// its side reads touching, so eq 9 saturates, F1 brakes and the swept-path limit holds the robot.
// A sector whose centre lies off the path, the rule off, or an old scan change nothing.
TEST(ObstacleInputs, SomethingNearerThanTheCameraRangesInThePathReadsTouching) {
  const std::int64_t t = 1'000'000'000;
  auto fuse = [&](std::size_t sector, bool rule, std::int64_t scan_ns) {
    ObstacleInputs inputs{fusion::SectorFusionSettings{}, std::nullopt,
                          rule ? std::optional<NearObjectRule>{NearObjectRule{}} : std::nullopt};
    inputs.OnProximity({3, 1, t, 0, {0.8, 0.8, 0.8, 0.8}, {false, false, false, false}, 0.8});  // no echo
    msgs::ObstacleScan scan = FineScan(scan_ns, {{0, 2.0}});  // something 2 m off on the right
    scan.status[sector] = msgs::SectorStatus::kTooClose;
    scan.range_m[sector] = NAN;
    inputs.OnScan(scan);
    return inputs.Fuse(t, 0.0, 0.0);
  };
  // Sector 6 looks along +0.15 rad (left of the centre line), sector 3 along -0.15 rad.
  const FusedObstacles left = fuse(6, true, t);
  ASSERT_TRUE(left.all_valid);
  EXPECT_DOUBLE_EQ(left.distance_m[2], NearObjectRule{}.touching_m);
  EXPECT_TRUE(left.too_close[2]);
  EXPECT_FALSE(left.too_close[1]);
  EXPECT_GT(left.distance_m[1], 1.0);
  const FusedObstacles right = fuse(3, true, t);
  EXPECT_DOUBLE_EQ(right.distance_m[1], NearObjectRule{}.touching_m);
  EXPECT_GT(right.distance_m[2], 1.0);
  // Sector 9 looks along +0.45 rad: 0.15 m out from the camera that is 0.065 m to the left, in
  // the path too; a camera 1 m ahead of a wide robot's axle would look off it.
  NearObjectRule narrow;
  narrow.path_half_width_m = 0.05;
  {
    ObstacleInputs inputs{fusion::SectorFusionSettings{}, std::nullopt, narrow};
    inputs.OnProximity({3, 1, t, 0, {0.8, 0.8, 0.8, 0.8}, {false, false, false, false}, 0.8});
    msgs::ObstacleScan scan = FineScan(t, {});
    scan.status[9] = msgs::SectorStatus::kTooClose;
    inputs.OnScan(scan);
    const FusedObstacles off_path = inputs.Fuse(t, 0.0, 0.0);
    EXPECT_FALSE(off_path.too_close[2]) << "0.065 m beside the centre line, outside a 0.05 m path";
  }
  EXPECT_FALSE(fuse(6, false, t).too_close[2]) << "the rule off";
  EXPECT_GT(fuse(6, false, t).distance_m[2], 1.0);
  EXPECT_FALSE(fuse(6, true, t - 500'000'000).too_close[2]) << "an old scan";
}

// A scan without data in either front sector: a wall nearer than the camera ranges fills its
// view (h_family seed 28: the leader braked 0.37 m before a wall and stood there 85 s in a
// protective stop, because such scans were dropped and the last one went stale). Once the last
// scan with front data is too old, with both front beams echoing inside the camera's blind zone
// (0.6 m) the front is covered, as SectorFusion rules for a sector too close for the camera; with
// a beam silent, or only older scans, it is not: a dead camera still stops the robot. One such
// scan among good ones (a rejected frame) changes nothing.
TEST(ObstacleInputs, AScanWithoutFrontDataIsCoveredOnlyByNearBeams) {
  const std::int64_t t = 1'000'000'000;
  auto fuse = [&](double left_beam_m, double right_beam_m, std::int64_t scan_ns,
                  std::int64_t data_scan_ns = 0) {  // default: a second before t
    ObstacleInputs inputs{fusion::SectorFusionSettings{}};
    inputs.OnScan(FineScan(data_scan_ns, {{5, 2.0}}));  // the camera saw 2 m ahead
    inputs.OnProximity({3, 1, t, 0, {0.8, right_beam_m, left_beam_m, 0.8},
                        {false, std::isfinite(right_beam_m), std::isfinite(left_beam_m), false}, 0.8});
    msgs::ObstacleScan scan = FineScan(scan_ns, {});
    scan.eq8_status[1] = scan.eq8_status[2] = msgs::SectorStatus::kNoData;
    scan.status.assign(scan.status.size(), msgs::SectorStatus::kNoData);
    inputs.OnScan(scan);
    // The fine sectors stay the last front-data scan's, a second old: the passage reads open.
    const bool fine_sectors_stale =
        inputs.PassageWidth(t, 0.1, 3.0, std::nullopt, 0.0) == msgs::kOpenPassageWidthM;
    return std::pair{inputs.Fuse(t, 0.0, 0.0), fine_sectors_stale};
  };
  const auto [wall, fine_sectors_stale] = fuse(0.37, 0.37, t);
  EXPECT_TRUE(wall.all_valid);
  EXPECT_TRUE(wall.kinect_fresh) << "both front sectors too close for the camera, seen by their beams";
  EXPECT_FALSE(wall.front_blind);
  EXPECT_TRUE(wall.front_dark) << "covered by the beams alone";
  EXPECT_NEAR(wall.distance_m[1], 0.37, 1e-12);
  EXPECT_NEAR(wall.distance_m[2], 0.37, 1e-12);
  EXPECT_TRUE(fine_sectors_stale) << "nothing else is taken from a scan without front data";
  EXPECT_FALSE(fuse(INFINITY, 0.37, t).first.kinect_fresh) << "the left beam sees nothing: not covered";
  EXPECT_FALSE(fuse(INFINITY, 0.37, t).first.front_dark);
  EXPECT_FALSE(fuse(0.7, 0.37, t).first.kinect_fresh) << "an echo beyond the camera's blind zone";
  EXPECT_FALSE(fuse(INFINITY, INFINITY, t).first.kinect_fresh) << "a dead camera, nothing near";
  EXPECT_FALSE(fuse(0.37, 0.37, t - 500'000'000).first.kinect_fresh) << "the blank scan is old too";
  // One frame without front data (a rejected frame) 50 ms after a good scan changes nothing.
  const FusedObstacles one_bad = fuse(INFINITY, INFINITY, t, t - 50'000'000).first;
  EXPECT_TRUE(one_bad.kinect_fresh) << "the good scan is still fresh";
  EXPECT_FALSE(one_bad.front_dark);
}

// The obstacle memory in the node's fusion: a table edge the Kinect saw 1.2 m ahead and no longer
// sees (after 0.8 m of driving it is above the camera's view) still counts for the front
// sensors; without the memory they report nothing there.
TEST(ObstacleInputs, WithTheMemoryATableTopOutOfViewStillCountsForTheFrontSensors) {
  auto run = [](bool with_memory) {
    std::optional<ObstacleMemoryUse> use;
    if (with_memory) use = ObstacleMemoryUse{};  // fine sectors from 0.1 m ahead of the axle
    ObstacleInputs inputs{fusion::SectorFusionSettings{}, use};
    const std::int64_t t0 = 1'000'000'000, t1 = 2'600'000'000;
    msgs::ObstacleScan seen = FineScan(t0, {{4, 1.2}, {5, 1.2}});  // static: compensated rate 0
    inputs.OnScan(seen);
    for (int k = 0; k < 160; ++k) inputs.AdvanceBy(0.005, 0.0);  // 0.8 m ahead in 1.6 s
    inputs.OnProximity({3, 1, t1, 0, {0.8, 0.8, 0.8, 0.8}, {false, false, false, false}, 0.8});
    inputs.OnScan(FineScan(t1, {}));  // the camera sees nothing there now
    return inputs.Fuse(t1, 0.5, 0.0);
  };
  const FusedObstacles without = run(false), with = run(true);
  ASSERT_TRUE(without.all_valid);
  ASSERT_TRUE(with.all_valid);
  for (std::size_t i : {std::size_t{1}, std::size_t{2}}) {
    EXPECT_EQ(without.distance_m[i], INFINITY) << i;
    EXPECT_LT(with.distance_m[i], 0.40) << i;  // the edge is ~0.35 m ahead of the front corners
    EXPECT_GT(with.distance_m[i], 0.33) << i;
    EXPECT_TRUE(with.remembered[i]) << i;
  }
  EXPECT_FALSE(with.remembered[0] || with.remembered[3]) << "nothing beside the robot";
}


// The memory wired into the node: a leader driving after a person 8 m ahead sees a static edge
// 1.2 m ahead of its camera for 0.1 s, then the camera loses it. With the memory (default) the
// node brakes for it as it gets within d_max, as for anything its sensors see; with the memory
// off it drives on at speed.
TEST(RobotNode, BrakesForAnObstacleTheCameraSawAndLostOnlyWithTheMemory) {
  auto min_speed_after_losing_it = [](double lifetime_s) {
    transport::InProcessBus bus;
    NodeSettings s = Settings();
    s.obstacle_memory_lifetime_s = lifetime_s;
    Simulator sim(bus, s, {0.0, 1.0, 0.0});
    sim.person = [](std::int64_t t) { return Vec2{8.0 + 0.5 * static_cast<double>(t) * 1e-9, 1.0}; };
    RobotNodeCore node(bus, s);
    RunTicks(sim, node, 1, 400);  // catching up at full speed
    sim.scan_range_m = 1.2;       // static (rate 0), along the fake scan's one sector
    sim.scan_rate_mps = 0.0;
    RunTicks(sim, node, 401, 410);
    sim.scan_range_m = INFINITY;
    double min_speed = INFINITY;
    for (std::uint64_t k = 411; k <= 600; ++k) {
      RunTicks(sim, node, k, k);
      min_speed = std::min(min_speed, sim.Speed());
    }
    return min_speed;
  };
  const double with_memory = min_speed_after_losing_it(2.5), without = min_speed_after_losing_it(0.0);
  EXPECT_GT(without, 0.6) << "nothing seen: no braking";
  EXPECT_LT(with_memory, without - 0.2) << "the remembered edge brakes it (F1, eq 8)";
}

}  // namespace
}  // namespace swarmcare::robot_node
