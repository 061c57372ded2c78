// Tests of services/simulator: the lockstep protocol of services/common lockstep.h as the
// simulator implements it (which samples exist at which tick, with which sim_tick and stamp_ns),
// the plant against dynamics::StepPlant, the reply barrier, determinism, the WheelCommand checks,
// the real-time loop, the command line, and one lockstep run over DDS on loopback that must give
// the same trajectories as the in-process run.
//
// DDS domain ids of this suite: 140-149 (140: SimulatorDds.LockstepOverDdsMatchesInProcess; 141: the
// command-line test, which must fail before it creates a participant). Every DDS
// participant uses deploy/cyclonedds/loopback.xml (127.0.0.1 only, multicast off).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/dynamics/plant.h"
#include "swarmcare/services/lockstep.h"
#include "swarmcare/simulator/app.h"
#include "swarmcare/simulator/from_scenario.h"
#include "swarmcare/simulator/simulator.h"
#include "swarmcare/transport/dds_bus.h"
#include "swarmcare/transport/in_process_bus.h"

namespace swarmcare::simulator {
namespace {

using namespace std::chrono_literals;
using services::kTickPeriodNs;
using transport::Partition;

// A small Kinect keeps the tests fast; the renderer's own tests cover full resolution.
world::KinectModel SmallKinect() {
  world::KinectModel model;
  model.width = 80;
  model.height = 60;
  return model;
}

SimulationSetup TestSetup() {
  SimulationSetup setup = BuildSetupA();
  setup.kinect = SmallKinect();
  return setup;
}

// Reads everything the simulator publishes for team 1 (deep histories: nothing is displaced).
struct Listener {
  explicit Listener(transport::Bus& bus, std::uint32_t team_id = 1) {
    transport::ReaderOptions options;
    options.history_depth = 1000;
    options.deadline = transport::kInfinite;
    options.liveliness_lease = transport::kInfinite;
    const Partition team = Partition::Team(team_id);
    const Partition robots = Partition::TeamRobots(team_id);  // robot-scoped topics, every robot
    encoders = bus.CreateReader<msgs::WheelEncoders>(robots, options);
    proximity = bus.CreateReader<msgs::ProximityRanges>(robots, options);
    rfid = bus.CreateReader<msgs::RfidFix>(team, options);
    depth = bus.CreateReader<msgs::DepthFrame>(robots, options);
    person = bus.CreateReader<msgs::PersonPose>(team, options);
    ticks = bus.CreateReader<msgs::SimTick>(Partition::Simulation(), options);
  }
  template <class T>
  static std::vector<T> Data(transport::Reader<T>& reader) {
    std::vector<T> out;
    for (auto& sample : reader.Take()) out.push_back(std::move(sample.data));
    return out;
  }
  std::unique_ptr<transport::Reader<msgs::WheelEncoders>> encoders;
  std::unique_ptr<transport::Reader<msgs::ProximityRanges>> proximity;
  std::unique_ptr<transport::Reader<msgs::RfidFix>> rfid;
  std::unique_ptr<transport::Reader<msgs::DepthFrame>> depth;
  std::unique_ptr<transport::Reader<msgs::PersonPose>> person;
  std::unique_ptr<transport::Reader<msgs::SimTick>> ticks;
};

// Plays the robot nodes of team 1: writes WheelCommands.
struct CommandSender {
  explicit CommandSender(transport::Bus& bus, std::uint32_t team_id = 1)
      : writer(bus.CreateWriter<msgs::WheelCommand>(Partition::Team(team_id))), team(team_id) {}
  void Send(std::uint32_t robot_id, std::uint64_t tick, double left_v, double right_v) {
    msgs::WheelCommand command;
    command.team_id = team;
    command.robot_id = robot_id;
    command.sim_tick = tick;
    command.stamp_ns = services::TickTimeNs(tick);
    command.left_voltage_v = left_v;
    command.right_voltage_v = right_v;
    writer->Write(command);
  }
  std::unique_ptr<transport::Writer<msgs::WheelCommand>> writer;
  std::uint32_t team;
};

// The commands of the deterministic drive used below: robot 1 curves left, robot 2 accelerates.
std::pair<double, double> DriveVoltages(std::uint32_t robot_id, std::uint64_t tick) {
  const double ramp = std::min(1.0, static_cast<double>(tick) / 50.0);
  if (robot_id == 1) return {4.0 * ramp, 6.0 * ramp};
  return {5.0 * ramp, 5.0 * ramp};
}

// ---- setup ------------------------------------------------------------------------------------

TEST(SimulatorSetup, SetupAIsValidAndPlacesTheTeamBehindThePerson) {
  const SimulationSetup setup = BuildSetupA();
  EXPECT_TRUE(ValidateSetup(setup).empty());
  ASSERT_EQ(setup.teams.size(), 1u);
  const TeamSetup& team = setup.teams[0];
  const auto& path = std::get<PathMotion>(team.person);
  ASSERT_EQ(team.robots.size(), 2u);
  // paper-setups.md: leader 1 m and follower 2 m behind the person, facing its heading (+x).
  EXPECT_DOUBLE_EQ(path.waypoints_m[0].x - team.robots[0].initial_pose.x_m, 1.0);
  EXPECT_DOUBLE_EQ(path.waypoints_m[0].x - team.robots[1].initial_pose.x_m, 2.0);
  // The loop stays 1 m from room 1's walls (x in [0, 5], y in [0, 6]).
  for (Vec2 p : path.waypoints_m) {
    EXPECT_GE(p.x, 1.0 - 1e-12);
    EXPECT_LE(p.x, 4.0 + 1e-12);
    EXPECT_GE(p.y, 1.0 - 1e-12);
    EXPECT_LE(p.y, 5.0 + 1e-12);
  }
  const SimulationSetup three = BuildSetupA(3);
  EXPECT_TRUE(ValidateSetup(three).empty());
  EXPECT_EQ(three.teams.size(), 3u);
  EXPECT_EQ(three.teams[2].team_id, 3u);
}

// A robot configuration whose eq 5 decays faster than the 1 ms RK4 plant step can follow (the
// damping rule's maximum) is refused by name before the run, not blown up during it.
TEST(SimulatorSetup, ARobotTooStiffForThePlantStepIsRefusedNamingItsFile) {
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "stiff_robot.pbtxt";
  {
    std::ifstream in(config::DefaultRobotConfigPath());
    std::stringstream text;
    text << in.rdbuf();
    std::string body = text.str();
    const std::string from = "motor_damping_nms_per_rad: 0.05";
    ASSERT_NE(body.find(from), std::string::npos);
    body.replace(body.find(from), from.size(), "motor_damping_nms_per_rad: 100");
    std::ofstream(path) << body;
  }
  transport::InProcessBus bus;
  try {
    Simulator sim(BuildSetupA(1, path.string()), bus);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ": eq 5 is too stiff"), std::string::npos) << e.what();
  }
  Simulator fine(BuildSetupA(1), bus);  // the default is 3 1/s against 2500
}

TEST(SimulatorSetup, ProblemsNameTheField) {
  SimulationSetup setup = BuildSetupA();
  setup.teams[0].robots[1].robot_id = setup.teams[0].robots[0].robot_id;
  setup.ground_truth_rate_hz = 30.0;
  setup.noise.rfid.rate_hz = 5.0;
  const auto problems = ValidateSetup(setup);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("ground_truth_rate_hz"), std::string::npos);
  EXPECT_NE(problems[1].find("noise.rfid.rate_hz"), std::string::npos);
  EXPECT_NE(problems[2].find("teams[0].robots[1].robot_id"), std::string::npos);
  transport::InProcessBus bus;
  EXPECT_THROW({ Simulator sim(setup, bus); }, SetupError);
}

TEST(SimulatorSetup, DerivedSeedsDifferPerStream) {
  EXPECT_EQ(DeriveSeed(1, 1, 1, 1), DeriveSeed(1, 1, 1, 1));
  EXPECT_NE(DeriveSeed(1, 1, 1, 1), DeriveSeed(1, 1, 2, 1));
  EXPECT_NE(DeriveSeed(1, 1, 1, 1), DeriveSeed(1, 1, 1, 2));
  EXPECT_NE(DeriveSeed(1, 1, 1, 1), DeriveSeed(2, 1, 1, 1));
}

TEST(SimulatorSetup, ScenarioASameTeamAsBuiltInSetupA) {
  const SimulationSetup from_file = LoadSetupFromScenario("built-in:a");
  const SimulationSetup built = BuildSetupA();
  ASSERT_EQ(from_file.teams.size(), 1u);
  ASSERT_EQ(from_file.teams[0].robots.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_NEAR(from_file.teams[0].robots[r].initial_pose.x_m, built.teams[0].robots[r].initial_pose.x_m, 1e-9);
    EXPECT_NEAR(from_file.teams[0].robots[r].initial_pose.y_m, built.teams[0].robots[r].initial_pose.y_m, 1e-9);
    EXPECT_EQ(from_file.teams[0].robots[r].robot_id, r + 1);
  }
  EXPECT_EQ(from_file.mode, SimulationMode::kLockstep);
  EXPECT_DOUBLE_EQ(from_file.duration_s, 60.0);
  EXPECT_DOUBLE_EQ(from_file.ground_truth_rate_hz, 20.0);  // record_period_s 0.05
  EXPECT_TRUE(ValidateSetup(from_file).empty());
}

TEST(SimulatorSetup, EveryPaperScenarioRunsAndStartsWithoutContact) {
  for (const std::string& id : scenario::BuiltInIds()) {
    SimulationSetup setup = LoadSetupFromScenario("built-in:" + id);
    setup.kinect = SmallKinect();
    transport::InProcessBus bus;
    Simulator sim(setup, bus);
    CommandSender nodes(bus);
    for (std::uint64_t k = 1; k <= 5; ++k) {
      sim.AdvanceTick();
      for (const auto& robot : setup.teams[0].robots) nodes.Send(robot.robot_id, k, 0.0, 0.0);
      ASSERT_TRUE(sim.AwaitReplies(1s).complete) << id;
    }
    for (const RobotTruth& robot : sim.ground_truth().frames.back().robots) {
      EXPECT_FALSE(robot.collision) << id << " robot " << robot.robot_id;
      EXPECT_GT(robot.clearance_m, 0.0) << id;
    }
  }
}

// ---- lockstep ---------------------------------------------------------------------------------

TEST(SimulatorLockstep, DueSamplesAppearExactlyAtTheirTicks) {
  transport::InProcessBus bus;
  Simulator sim(TestSetup(), bus);
  Listener listen(bus);
  CommandSender nodes(bus);
  using services::IsDue;
  using services::LockstepInput;
  for (std::uint64_t k = 1; k <= 31; ++k) {
    ASSERT_EQ(sim.AdvanceTick(), k);
    const std::int64_t t_k = static_cast<std::int64_t>(k) * kTickPeriodNs;
    auto check = [&](const auto& samples, std::size_t expected_count, const char* topic) {
      EXPECT_EQ(samples.size(), expected_count) << topic << " at tick " << k;
      for (const auto& s : samples) {
        EXPECT_EQ(s.sim_tick, k) << topic;
        EXPECT_EQ(s.stamp_ns, t_k) << topic;
        EXPECT_EQ(s.team_id, 1u) << topic;
      }
    };
    // Two robots; RFID: a self fix and a person-tag fix per robot.
    check(Listener::Data(*listen.encoders), 2, "WheelEncoders");
    check(Listener::Data(*listen.proximity), k % 2 == 1 ? 2 : 0, "ProximityRanges");
    const auto rfid = Listener::Data(*listen.rfid);
    check(rfid, k % 10 == 1 ? 4 : 0, "RfidFix");
    const auto depth = Listener::Data(*listen.depth);
    check(depth, k % 3 == 1 ? 2 : 0, "DepthFrame");
    check(Listener::Data(*listen.person), k % 10 == 1 ? 1 : 0, "PersonPose");
    EXPECT_EQ(IsDue(LockstepInput::kDepthFrame, k), k % 3 == 1);
    for (const auto& frame : depth) {
      EXPECT_EQ(frame.width, 80u);
      EXPECT_EQ(frame.height, 60u);
      EXPECT_EQ(frame.data.size(), 80u * 60u);
    }
    int self_fixes = 0;
    for (const auto& fix : rfid) self_fixes += fix.kind == msgs::RfidFixKind::kRobotSelf ? 1 : 0;
    if (!rfid.empty()) {
      EXPECT_EQ(self_fixes, 2);
    }
    const auto ticks = Listener::Data(*listen.ticks);
    ASSERT_EQ(ticks.size(), 1u);
    EXPECT_EQ(ticks[0].sim_tick, k);
    EXPECT_EQ(ticks[0].sim_time_ns, t_k);
    EXPECT_EQ(ticks[0].stamp_ns, t_k);
    EXPECT_EQ(ticks[0].tick_period_ns, kTickPeriodNs);
    nodes.Send(1, k, 0.0, 0.0);
    nodes.Send(2, k, 0.0, 0.0);
    ASSERT_TRUE(sim.AwaitReplies(1s).complete);
  }
  EXPECT_EQ(sim.command_counters().accepted, 62u);
  EXPECT_EQ(sim.command_counters().dropped(), 0u);
}

TEST(SimulatorLockstep, RfidMissesArePublishedAsInvalidFixes) {
  // Certain misses: every due fix is still published, marked invalid (lockstep.h step 3).
  SimulationSetup setup = TestSetup();
  setup.noise.rfid.miss_probability = 1.0;
  setup.noise.rfid.person_dropout_probability = 1.0;
  transport::InProcessBus bus;
  Simulator sim(setup, bus);
  Listener listen(bus);
  sim.AdvanceTick();
  auto fixes = Listener::Data(*listen.rfid);
  ASSERT_EQ(fixes.size(), 4u);
  for (const auto& fix : fixes) EXPECT_FALSE(fix.valid);
  // No misses: valid fixes, the robot's own on the 0.25 m tag grid within a pitch of its
  // position, the person's within 5 sigma of the person's start (2.5, 1).
  setup.noise.rfid.miss_probability = 0.0;
  setup.noise.rfid.person_dropout_probability = 0.0;
  transport::InProcessBus bus2;
  Simulator sim2(setup, bus2);
  Listener listen2(bus2);
  sim2.AdvanceTick();
  fixes = Listener::Data(*listen2.rfid);
  ASSERT_EQ(fixes.size(), 4u);
  for (const auto& fix : fixes) {
    EXPECT_TRUE(fix.valid);
    if (fix.kind == msgs::RfidFixKind::kRobotSelf) {
      const auto& start = setup.teams[0].robots[fix.robot_id - 1].initial_pose;
      EXPECT_NEAR(fix.x_m, start.x_m, 0.25);
      EXPECT_NEAR(fix.y_m, start.y_m, 0.25);
      EXPECT_NEAR(std::remainder(fix.x_m, 0.25), 0.0, 1e-9);
    } else {
      EXPECT_NEAR(fix.x_m, 2.5, 5 * 0.05);
      EXPECT_NEAR(fix.y_m, 1.0, 5 * 0.05);
      EXPECT_DOUBLE_EQ(fix.std_dev_m, 0.05);
    }
  }
}

TEST(SimulatorLockstep, ConstantCommandMovesTheRobotAsStepPlantPredicts) {
  SimulationSetup setup = TestSetup();
  setup.noise.encoders.sigma_radps = 0.0;
  setup.noise.encoders.slip_start_probability = 0.0;
  transport::InProcessBus bus;
  Simulator sim(setup, bus);
  Listener listen(bus);
  CommandSender nodes(bus);
  const dynamics::WheelVoltages command{6.0, 4.0};  // right, left: a left curve
  constexpr std::uint64_t kTicks = 80;

  // The prediction: tick 1 holds zero volts (no command yet), ticks 2.. hold the command of the
  // previous tick; 1 kHz RK4 (ten 1 ms steps per tick).
  const SimulatedRobot& robot = sim.world().robot(0);
  dynamics::PlantState expected = robot.state;
  std::vector<dynamics::PlantState> expected_per_tick;
  for (std::uint64_t k = 1; k <= kTicks; ++k) {
    const dynamics::WheelVoltages held = k == 1 ? dynamics::WheelVoltages{} : command;
    for (int step = 0; step < 10; ++step) {
      expected = dynamics::StepPlant(expected, held, robot.body, 1e-3);
    }
    expected_per_tick.push_back(expected);
  }

  for (std::uint64_t k = 1; k <= kTicks; ++k) {
    sim.AdvanceTick();
    const dynamics::PlantState& e = expected_per_tick[k - 1];
    const dynamics::PlantState& actual = sim.world().robot(0).state;
    ASSERT_EQ(actual.x_m, e.x_m) << "tick " << k;
    ASSERT_EQ(actual.y_m, e.y_m) << "tick " << k;
    ASSERT_EQ(actual.heading_rad, e.heading_rad) << "tick " << k;
    // Noise-free encoders report the plant's wheel rates exactly.
    for (const auto& enc : Listener::Data(*listen.encoders)) {
      if (enc.robot_id != 1) continue;
      EXPECT_EQ(enc.left_wheel_speed_radps, e.wheel_rate_left_radps);
      EXPECT_EQ(enc.right_wheel_speed_radps, e.wheel_rate_right_radps);
    }
    nodes.Send(1, k, command.left_v, command.right_v);
    nodes.Send(2, k, 0.0, 0.0);
    ASSERT_TRUE(sim.AwaitReplies(1s).complete);
  }
  // The ground truth holds the same numbers (recorded every tick at 100 Hz, frame 0 = start).
  const GroundTruthRecord& truth = sim.ground_truth();
  ASSERT_EQ(truth.frames.size(), kTicks + 1);
  EXPECT_EQ(truth.frames.back().robots[0].x_m, expected.x_m);
  EXPECT_EQ(truth.frames.back().robots[0].y_m, expected.y_m);
  // Physically: it moved forward and turned left (right wheel faster), the follower stayed put.
  EXPECT_GT(expected.x_m, robot.state.x_m - 1.0);  // sanity of the reference itself
  EXPECT_GT(truth.frames.back().robots[0].heading_rad, 0.05);
  EXPECT_GT(truth.frames.back().robots[0].speed_mps, 0.2);
  EXPECT_EQ(truth.frames.back().robots[1].x_m, setup.teams[0].robots[1].initial_pose.x_m);
  EXPECT_EQ(truth.frames.back().robots[0].right_voltage_v, 6.0);
}

TEST(SimulatorLockstep, DoesNotAdvanceWithoutEveryRobotsCommand) {
  transport::InProcessBus bus;
  Simulator sim(TestSetup(), bus);
  Listener listen(bus);
  CommandSender nodes(bus);
  ASSERT_EQ(sim.AdvanceTick(), 1u);
  nodes.Send(1, 1, 1.0, 1.0);
  const ReplyWait wait = sim.AwaitReplies(50ms);
  EXPECT_FALSE(wait.complete);
  ASSERT_EQ(wait.missing.size(), 1u);
  EXPECT_EQ(wait.missing[0], "team 1 robot 2");
  EXPECT_THROW(sim.AdvanceTick(), std::logic_error);
  EXPECT_EQ(sim.current_tick(), 1u);
  nodes.Send(2, 1, 1.0, 1.0);
  EXPECT_TRUE(sim.AwaitReplies(1s).complete);
  EXPECT_EQ(sim.AdvanceTick(), 2u);
  EXPECT_EQ(Listener::Data(*listen.ticks).size(), 2u);
}

TEST(SimulatorLockstep, RunReportsTheHungRobotByName) {
  SimulationSetup setup = TestSetup();
  setup.duration_s = 1.0;
  transport::InProcessBus bus;
  SimulatorOptions options;
  options.reply_timeout = 200ms;
  Simulator sim(setup, bus, options);
  transport::ReaderOptions tick_options;
  tick_options.history_depth = 64;
  auto ticks = bus.CreateReader<msgs::SimTick>(Partition::Simulation(), tick_options);
  CommandSender nodes(bus);
  // Robot 1's node answers every tick; robot 2's node is hung.
  std::atomic<bool> done{false};
  std::thread node([&] {
    while (!done.load()) {
      if (!ticks->WaitForData(20ms)) continue;
      for (const auto& tick : ticks->Take()) nodes.Send(1, tick.data.sim_tick, 0.0, 0.0);
    }
  });
  const RunResult result = sim.RunLockstep();
  done.store(true);
  node.join();
  EXPECT_EQ(result.outcome, RunResult::Outcome::kReplyTimeout);
  EXPECT_NE(result.message.find("team 1 robot 2"), std::string::npos) << result.message;
  EXPECT_EQ(result.message.find("robot 1,"), std::string::npos) << result.message;
  EXPECT_EQ(result.ticks, 0u);
  EXPECT_EQ(sim.current_tick(), 1u);
}

// Drives a full lockstep run of `ticks` ticks with DriveVoltages, collecting every sample.
struct Recording {
  std::vector<msgs::WheelEncoders> encoders;
  std::vector<msgs::ProximityRanges> proximity;
  std::vector<msgs::RfidFix> rfid;
  std::vector<msgs::DepthFrame> depth;
  std::vector<msgs::PersonPose> person;
  GroundTruthRecord truth;
};

template <class T>
void SortByKey(std::vector<T>& v) {
  std::stable_sort(v.begin(), v.end(), [](const T& a, const T& b) {
    return std::tuple(a.sim_tick, msgs::KeyOf(a)) < std::tuple(b.sim_tick, msgs::KeyOf(b));
  });
}

Recording RecordRun(const SimulationSetup& setup, std::uint64_t ticks) {
  transport::InProcessBus bus;
  Simulator sim(setup, bus);
  Listener listen(bus);
  CommandSender nodes(bus);
  Recording rec;
  auto append = [](auto& into, auto&& more) {
    for (auto& m : more) into.push_back(std::move(m));
  };
  for (std::uint64_t k = 1; k <= ticks; ++k) {
    sim.AdvanceTick();
    append(rec.encoders, Listener::Data(*listen.encoders));
    append(rec.proximity, Listener::Data(*listen.proximity));
    append(rec.rfid, Listener::Data(*listen.rfid));
    append(rec.depth, Listener::Data(*listen.depth));
    append(rec.person, Listener::Data(*listen.person));
    for (std::uint32_t robot : {1u, 2u}) {
      const auto [left, right] = DriveVoltages(robot, k);
      nodes.Send(robot, k, left, right);
    }
    EXPECT_TRUE(sim.AwaitReplies(1s).complete);
  }
  SortByKey(rec.encoders);
  SortByKey(rec.proximity);
  SortByKey(rec.rfid);
  SortByKey(rec.depth);
  rec.truth = sim.ground_truth();
  return rec;
}

// Setup a plus a passer-by crossing room 1, so people, contacts and every sensor move.
SimulationSetup BusySetup(std::uint64_t seed) {
  SimulationSetup setup = TestSetup();
  setup.seed = seed;
  world::PedestrianSpec passer;
  passer.start_m = {4.5, 0.6};
  passer.waypoints_m = {{4.5, 5.5}};
  passer.desired_speed_mps = 1.0;
  setup.passers_by.push_back(passer);
  return setup;
}

TEST(SimulatorLockstep, SameSeedGivesBitIdenticalSamplesAndGroundTruth) {
  constexpr std::uint64_t kTicks = 120;
  const Recording first = RecordRun(BusySetup(7), kTicks);
  const Recording second = RecordRun(BusySetup(7), kTicks);
  ASSERT_EQ(first.encoders.size(), 2 * kTicks);
  EXPECT_TRUE(first.encoders == second.encoders);
  EXPECT_TRUE(first.proximity == second.proximity);
  EXPECT_TRUE(first.rfid == second.rfid);
  EXPECT_TRUE(first.depth == second.depth);
  EXPECT_TRUE(first.person == second.person);
  EXPECT_TRUE(first.truth == second.truth);
  // The robots moved, the passer-by walked: the comparison is not of constants.
  EXPECT_GT(first.truth.frames.back().robots[0].speed_mps, 0.1);
  EXPECT_GT(first.truth.frames.back().people[1].y_m, 1.0);
  // Another seed draws other noise (the comparison above can fail).
  const Recording other = RecordRun(BusySetup(8), kTicks);
  EXPECT_FALSE(first.encoders == other.encoders);
  EXPECT_FALSE(first.depth == other.depth);
}

TEST(SimulatorLockstep, BadCommandsAreDroppedCountedAndNeverActedOn) {
  transport::InProcessBus bus;
  Simulator sim(TestSetup(), bus);
  CommandSender nodes(bus);
  CommandSender stranger(bus, 9);
  sim.AdvanceTick();
  // Before the valid reply of robot 1: garbage of every kind.
  nodes.Send(1, 1, std::numeric_limits<double>::quiet_NaN(), 1.0);     // non-finite
  nodes.Send(1, 1, 1.0, std::numeric_limits<double>::infinity());      // non-finite
  nodes.Send(1, 1, 30.0, 1.0);                                          // > 24 V (limits)
  nodes.Send(1, 1, 1.0, -24.5);                                         // < -24 V
  nodes.Send(7, 1, 1.0, 1.0);                                           // unknown robot
  stranger.Send(1, 1, 1.0, 1.0);                                        // unknown team
  nodes.Send(1, 0, 1.0, 1.0);                                           // old tick
  nodes.Send(1, 2, 1.0, 1.0);                                           // future tick
  EXPECT_FALSE(sim.PollReplies());
  nodes.Send(1, 1, 2.0, 3.0);  // the valid reply
  nodes.Send(1, 1, 9.0, 9.0);  // a repeated reply for the same tick
  nodes.Send(2, 1, 0.5, 0.5);
  EXPECT_TRUE(sim.AwaitReplies(1s).complete);
  const CommandCounters& c = sim.command_counters();
  EXPECT_EQ(c.non_finite, 2u);
  EXPECT_EQ(c.out_of_range, 2u);
  EXPECT_EQ(c.unknown_robot, 2u);
  EXPECT_EQ(c.out_of_order, 3u);
  EXPECT_EQ(c.accepted, 2u);
  // Only the valid reply is held.
  EXPECT_EQ(sim.world().robot(0).held_voltages.left_v, 2.0);
  EXPECT_EQ(sim.world().robot(0).held_voltages.right_v, 3.0);
  sim.AdvanceTick();
  EXPECT_EQ(sim.ground_truth().frames.back().robots[0].right_voltage_v, 3.0);
}

TEST(SimulatorLockstep, WritesGroundTruthAndSummary) {
  SimulationSetup setup = TestSetup();
  setup.duration_s = 0.2;
  setup.ground_truth_rate_hz = 50.0;
  transport::InProcessBus bus;
  Simulator sim(setup, bus);
  CommandSender nodes(bus);
  for (std::uint64_t k = 1; k <= 20; ++k) {
    sim.AdvanceTick();
    nodes.Send(1, k, 0.0, 0.0);
    nodes.Send(2, k, 0.0, 0.0);
    ASSERT_TRUE(sim.AwaitReplies(1s).complete);
  }
  RunResult result;
  result.ticks = 20;
  const auto dir = std::filesystem::temp_directory_path() / "swarmcare_simulator_test_out";
  std::filesystem::remove_all(dir);
  sim.WriteResults(dir, result);
  std::ifstream robots(dir / "robots.csv");
  std::string line;
  int lines = 0;
  while (std::getline(robots, line)) {
    if (lines == 0) {
      EXPECT_TRUE(line.ends_with(",mode,role,stop_reason,stop_cause")) << line;
    }
    ++lines;
  }
  // Header + (frame 0 + 10 frames at 50 Hz) x 2 robots.
  EXPECT_EQ(lines, 1 + 11 * 2);
  std::ifstream summary(dir / "summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  EXPECT_NE(text.str().find("\"accepted\": 40"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("min_clearance_m"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(SimulatorLockstep, RecordsReportedModesAndConvertsToAMetricsRecording) {
  SimulationSetup setup = TestSetup();
  transport::InProcessBus bus;
  Simulator sim(setup, bus);
  CommandSender nodes(bus);
  auto status_writer = bus.CreateWriter<msgs::RobotStatus>(Partition::Team(1));
  sim.AdvanceTick();
  for (std::uint32_t robot : {1u, 2u}) {
    msgs::RobotStatus status;
    status.team_id = 1;
    status.robot_id = robot;
    status.sim_tick = 1;
    status.mode = robot == 1 ? msgs::RobotMode::kStopped : msgs::RobotMode::kFollowing;
    status.role = robot == 1 ? msgs::RobotRole::kLeader : msgs::RobotRole::kFollower;
    if (robot == 1) {
      status.stop_reason = msgs::StopReason::kPersonTooClose;
      status.stop_cause = msgs::StopCause::kSideBeam;
    }
    status_writer->Write(status);
    nodes.Send(robot, 1, 1.0, 1.0);
  }
  // Forged statuses of the same tick, written later, each with one enum value one past its last:
  // dropped and counted, so none replaces robot 2's or reaches the metrics' tables.
  for (int field = 0; field < 4; ++field) {
    msgs::RobotStatus forged;
    forged.team_id = 1;
    forged.robot_id = 2;
    forged.sim_tick = 1;
    if (field == 0) forged.mode = static_cast<msgs::RobotMode>(msgs::kRobotModeCount);
    if (field == 1) forged.role = static_cast<msgs::RobotRole>(msgs::kRobotRoleCount);
    if (field == 2) forged.stop_reason = static_cast<msgs::StopReason>(msgs::kStopReasonCount);
    if (field == 3) forged.stop_cause = static_cast<msgs::StopCause>(msgs::kStopCauseCount);
    status_writer->Write(forged);
  }
  ASSERT_TRUE(sim.AwaitReplies(1s).complete);
  for (std::uint64_t k = 2; k <= 11; ++k) {
    sim.AdvanceTick();
    if (k == 11) break;
    for (std::uint32_t robot : {1u, 2u}) nodes.Send(robot, k, 1.0, 1.0);
    ASSERT_TRUE(sim.AwaitReplies(1s).complete);
  }
  const auto& frames = sim.ground_truth().frames;
  ASSERT_EQ(frames.size(), 12u);
  // A status of tick j is used from frame j + 10 on (one status period later: certainly arrived
  // even though DDS orders nothing across writers). Frame 10 has none yet, frame 11 has tick 1's.
  EXPECT_FALSE(frames[10].robots[0].status_known);
  EXPECT_TRUE(frames[11].robots[0].status_known);
  EXPECT_EQ(frames[11].robots[0].role, msgs::RobotRole::kLeader);
  EXPECT_EQ(frames[11].robots[1].mode, msgs::RobotMode::kFollowing);
  EXPECT_EQ(frames[11].robots[0].stop_cause, msgs::StopCause::kSideBeam);
  EXPECT_EQ(sim.dropped_statuses(), 4u);

  const metrics::Recording recording = sim.MetricsRecording(0);
  EXPECT_EQ(recording.info.robot_count, 2);
  EXPECT_DOUBLE_EQ(recording.info.robot_radius_m, 0.2);
  ASSERT_EQ(recording.samples.size(), 12u);
  EXPECT_EQ(recording.samples[11].robots[0].target, metrics::kTargetPerson);
  EXPECT_EQ(recording.samples[11].robots[1].target, 0);  // follows the leader, robot index 0
  EXPECT_EQ(recording.samples[11].robots[1].mode, metrics::RobotMode::kFollowing);
  EXPECT_EQ(recording.samples[11].robots[0].stop_cause, metrics::StopCause::kSideBeam);
  EXPECT_EQ(recording.samples[10].robots[0].target, metrics::kNoTarget);
  EXPECT_EQ(recording.samples[11].person.x_m, frames[11].people[0].x_m);
  EXPECT_EQ(recording.samples[11].robots[0].pose.x_m, frames[11].robots[0].x_m);
  EXPECT_DOUBLE_EQ(recording.samples[11].time_s, 0.11);
}

TEST(SimulatorLockstep, WaitForNodesNamesWhatIsMissing) {
  transport::InProcessBus bus;
  Simulator sim(TestSetup(), bus);
  const std::string missing = sim.WaitForNodes(20ms, /*expect_perception=*/true);
  EXPECT_NE(missing.find("WheelCommand writers: 0 of 2"), std::string::npos) << missing;
  EXPECT_NE(missing.find("robot 1-2 DepthFrame has no reader"), std::string::npos) << missing;
  // Two nodes (each: sensor readers, then its command writer) and two perception services.
  std::vector<std::unique_ptr<transport::ReaderBase>> readers;
  std::vector<std::unique_ptr<CommandSender>> writers;
  for (std::uint32_t robot = 1; robot <= 2; ++robot) {
    readers.push_back(bus.CreateReader<msgs::WheelEncoders>(Partition::Robot(1, robot)));
    readers.push_back(bus.CreateReader<msgs::ProximityRanges>(Partition::Robot(1, robot)));
    readers.push_back(bus.CreateReader<msgs::RfidFix>(Partition::Team(1)));
    writers.push_back(std::make_unique<CommandSender>(bus));
  }
  EXPECT_EQ(sim.WaitForNodes(20ms, /*expect_perception=*/false), "");
  EXPECT_NE(sim.WaitForNodes(20ms, /*expect_perception=*/true), "");
  for (std::uint32_t robot = 1; robot <= 2; ++robot) {
    readers.push_back(bus.CreateReader<msgs::DepthFrame>(Partition::Robot(1, robot)));
    EXPECT_EQ(sim.WaitForNodes(20ms, /*expect_perception=*/true).empty(), robot == 2);
  }
  EXPECT_EQ(sim.WaitForNodes(20ms, /*expect_perception=*/true), "");
}

// ---- real time --------------------------------------------------------------------------------

TEST(SimulatorRealTime, PublishesAtNominalRatesWithWallClockStamps) {
  SimulationSetup setup = TestSetup();
  setup.mode = SimulationMode::kRealTime;
  setup.duration_s = 0.3;
  transport::InProcessBus bus;
  Simulator sim(setup, bus);
  Listener listen(bus);
  CommandSender nodes(bus);
  const auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  };
  // A command held from the start: robot 1 drives straight ahead.
  msgs::WheelCommand command;
  command.team_id = 1;
  command.robot_id = 1;
  command.stamp_ns = now_ns();
  command.left_voltage_v = 8.0;
  command.right_voltage_v = 8.0;
  nodes.writer->Write(command);
  const std::int64_t before_ns = now_ns();
  const RunResult result = sim.RunRealTime();
  const std::int64_t after_ns = now_ns();
  EXPECT_EQ(result.outcome, RunResult::Outcome::kCompleted);
  EXPECT_EQ(result.ticks, 30u);
  EXPECT_EQ(sim.command_counters().accepted, 1u);

  const auto encoders = Listener::Data(*listen.encoders);
  EXPECT_EQ(encoders.size(), 2u * 30u);  // 100 Hz x 0.3 s x 2 robots
  std::map<std::uint32_t, std::vector<std::int64_t>> stamps;
  for (const auto& e : encoders) {
    EXPECT_EQ(e.sim_tick, 0u);
    EXPECT_GE(e.stamp_ns, before_ns);
    EXPECT_LE(e.stamp_ns, after_ns);
    stamps[e.robot_id].push_back(e.stamp_ns);
  }
  for (const auto& [robot, s] : stamps) {
    for (std::size_t i = 1; i < s.size(); ++i) EXPECT_EQ(s[i] - s[i - 1], kTickPeriodNs);
  }
  EXPECT_EQ(Listener::Data(*listen.proximity).size(), 2u * 15u);  // 50 Hz
  EXPECT_EQ(Listener::Data(*listen.rfid).size(), 4u * 3u);        // 10 Hz, two fixes per robot
  EXPECT_EQ(Listener::Data(*listen.person).size(), 3u);           // 10 Hz
  // 30 Hz: robot 1 at 10, 43, ..., 276 ms, robot 2 shifted by half a period (26 ... 292 ms): 9 each.
  EXPECT_EQ(Listener::Data(*listen.depth).size(), 2u * 9u);
  EXPECT_TRUE(Listener::Data(*listen.ticks).empty());  // no SimTick outside lockstep
  // The held 8 V moved robot 1 ahead; robot 2 (no command) stayed.
  const auto& last = sim.ground_truth().frames.back();
  EXPECT_GT(last.robots[0].x_m, setup.teams[0].robots[0].initial_pose.x_m + 0.01);
  EXPECT_EQ(last.robots[1].x_m, setup.teams[0].robots[1].initial_pose.x_m);
}

TEST(SimulatorRealTime, WatchdogCutsTheMotorsOfASilentNode) {
  SimulationSetup setup = TestSetup();
  setup.mode = SimulationMode::kRealTime;
  setup.duration_s = 0.7;
  transport::InProcessBus bus;
  SimulatorOptions options;
  options.command_timeout = 300ms;
  Simulator sim(setup, bus, options);
  CommandSender nodes(bus);
  msgs::WheelCommand command;
  command.team_id = 1;
  command.robot_id = 1;
  command.stamp_ns = 1;
  command.left_voltage_v = 8.0;
  command.right_voltage_v = 8.0;
  nodes.writer->Write(command);  // the only command: accepted at 1 ms, then silence
  sim.RunRealTime();
  const auto& frames = sim.ground_truth().frames;  // 100 Hz, frame i at i * 10 ms
  ASSERT_EQ(frames.size(), 71u);
  EXPECT_EQ(frames[25].robots[0].left_voltage_v, 8.0);   // 250 ms: still held
  EXPECT_EQ(frames[35].robots[0].left_voltage_v, 0.0);   // 350 ms: > 300 ms since the command
  EXPECT_EQ(sim.world().robot(0).held_voltages.right_v, 0.0);
  // Without drive the wheels' damping brakes the robot (eq 4).
  EXPECT_LT(frames[70].robots[0].speed_mps, frames[30].robots[0].speed_mps);
}

TEST(SimulatorRealTime, OlderCommandsAreOutOfOrder) {
  SimulationSetup setup = TestSetup();
  setup.mode = SimulationMode::kRealTime;
  setup.duration_s = 0.02;
  transport::InProcessBus bus;
  Simulator sim(setup, bus);
  CommandSender nodes(bus);
  msgs::WheelCommand command;
  command.team_id = 1;
  command.robot_id = 2;
  command.stamp_ns = 2'000;
  command.left_voltage_v = 1.0;
  command.right_voltage_v = 1.0;
  nodes.writer->Write(command);
  command.stamp_ns = 1'000;  // older than the one accepted
  command.left_voltage_v = 5.0;
  nodes.writer->Write(command);
  sim.RunRealTime();
  EXPECT_EQ(sim.command_counters().accepted, 1u);
  EXPECT_EQ(sim.command_counters().out_of_order, 1u);
  EXPECT_EQ(sim.world().robot(1).held_voltages.left_v, 1.0);
}

// ---- command line -----------------------------------------------------------------------------

int RunApp(std::vector<std::string> args, std::string* err_text) {
  std::vector<const char*> argv = {"swarmcare-simulator"};
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = RunSimulatorApp(static_cast<int>(argv.size()), argv.data(), out, err);
  *err_text = err.str();
  return code;
}

TEST(SimulatorCommandLine, BadConfigurationExitsWithTwoNamingTheField) {
  std::string err;
  EXPECT_EQ(RunApp({"--duration", "-1"}, &err), kExitBadConfiguration);
  EXPECT_NE(err.find("duration_s"), std::string::npos) << err;
  EXPECT_EQ(RunApp({"--mode", "sometimes"}, &err), kExitBadConfiguration);
  EXPECT_NE(err.find("--mode"), std::string::npos) << err;
  // (A domain of this suite, in case a participant were created: it must not be.)
  EXPECT_EQ(RunApp({"--robot-config", "/nonexistent/robot.pbtxt", "--domain", "141"}, &err),
            kExitBadConfiguration);
  EXPECT_NE(err.find("/nonexistent/robot.pbtxt"), std::string::npos) << err;
  EXPECT_EQ(RunApp({"--scenario", "/nonexistent/scenario.pbtxt", "--domain", "141"}, &err),
            kExitBadConfiguration);
  EXPECT_NE(err.find("/nonexistent/scenario.pbtxt"), std::string::npos) << err;
  EXPECT_EQ(RunApp({"--scenario", "built-in:a", "--teams", "2", "--domain", "141"}, &err),
            kExitBadConfiguration);
  EXPECT_NE(err.find("--teams"), std::string::npos) << err;
  EXPECT_EQ(RunApp({"--help"}, &err), kExitOk);
}

// ---- DDS --------------------------------------------------------------------------------------

TEST(SimulatorDds, LockstepOverDdsMatchesInProcess) {
  SimulationSetup setup = TestSetup();
  setup.duration_s = 0.5;  // 50 ticks
  const std::string config = std::string("file://") + SWARMCARE_TEST_LOOPBACK_CONFIG;
  auto make_bus = [&](const char* name) {
    transport::DdsBusOptions options;
    options.domain_id = 140;
    options.cyclone_config = config;
    options.participant_name = name;
    return std::make_unique<transport::DdsBus>(options);
  };
  auto sim_bus = make_bus("simulator-under-test");
  auto node_bus = make_bus("test-nodes");
  Simulator sim(setup, *sim_bus);

  // The "nodes": per robot the sensor readers a robot node has, and one command writer; they
  // answer every SimTick with DriveVoltages.
  transport::ReaderOptions lockstep_reader;
  lockstep_reader.deadline = transport::kInfinite;
  lockstep_reader.liveliness_lease = transport::kInfinite;
  std::vector<std::unique_ptr<transport::ReaderBase>> sensor_readers;
  for (std::uint32_t robot = 1; robot <= 2; ++robot) {
    sensor_readers.push_back(
        node_bus->CreateReader<msgs::WheelEncoders>(Partition::Robot(1, robot), lockstep_reader));
    sensor_readers.push_back(
        node_bus->CreateReader<msgs::ProximityRanges>(Partition::Robot(1, robot), lockstep_reader));
    sensor_readers.push_back(
        node_bus->CreateReader<msgs::RfidFix>(Partition::Team(1), lockstep_reader));
  }
  auto ticks = node_bus->CreateReader<msgs::SimTick>(Partition::Simulation(), lockstep_reader);
  // One WheelCommand writer per robot node, as the simulator waits for.
  CommandSender robot1(*node_bus), robot2(*node_bus);
  ASSERT_EQ(sim.WaitForNodes(10s, /*expect_perception=*/false), "");

  std::atomic<bool> done{false};
  std::uint64_t replied_ticks = 0;
  std::thread node([&] {
    while (!done.load()) {
      if (!ticks->WaitForData(20ms)) continue;
      for (const auto& tick : ticks->Take()) {
        for (std::uint32_t robot : {1u, 2u}) {
          const auto [left, right] = DriveVoltages(robot, tick.data.sim_tick);
          (robot == 1 ? robot1 : robot2).Send(robot, tick.data.sim_tick, left, right);
        }
        ++replied_ticks;
      }
    }
  });
  const RunResult result = sim.RunLockstep();
  done.store(true);
  node.join();
  ASSERT_EQ(result.outcome, RunResult::Outcome::kCompleted) << result.message;
  EXPECT_EQ(result.ticks, 50u);
  EXPECT_EQ(replied_ticks, 50u);
  EXPECT_EQ(sim.command_counters().dropped(), 0u);

  const Recording in_process = RecordRun(setup, 50);
  EXPECT_TRUE(sim.ground_truth() == in_process.truth);
  EXPECT_GT(sim.ground_truth().frames.back().robots[1].speed_mps, 0.1);
}

}  // namespace
}  // namespace swarmcare::simulator
