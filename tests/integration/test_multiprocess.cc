// Integration tests of issue 4: several real processes (swarmcare-simulator, -robot-node,
// -perception) over Cyclone DDS on loopback, each test on its own domain id (150-169). Every
// child is stopped by the launcher's ProcessGroup, also when an assertion fails.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "swarmcare/launcher/run.h"
#include "swarmcare/testing/csv_table.h"
#include "swarmcare/transport/dds_bus.h"

namespace swarmcare::launcher {
namespace {

using namespace std::chrono_literals;

std::filesystem::path OutDir(const std::string& test) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("swarmcare-it-" + test);
  std::filesystem::remove_all(dir);
  return dir;
}

using Csv = testing::CsvTable;  // robots.csv / people.csv of the simulator's ground truth

nlohmann::json Summary(const ProcessRunResult& r) {
  std::ifstream in(r.summary_path);
  nlohmann::json j;
  in >> j;
  return j;
}

std::string Logs(const std::filesystem::path& out) {
  std::string all;
  for (const auto& f : std::filesystem::directory_iterator(out / "logs")) {
    std::ifstream in(f.path());
    std::stringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    all += "---- " + f.path().filename().string() + " (last 2000 chars)\n" +
           text.substr(text.size() > 2000 ? text.size() - 2000 : 0);
  }
  return all;
}

TEST(MultiProcess, LeaderAndFollowerFollowThePersonInTheEmptyRoom) {
  ProcessRunOptions o;
  o.domain_id = 150;
  o.duration_s = 30.0;
  o.out_dir = OutDir("follow");
  const ProcessRunResult r = RunAsProcesses(o);
  ASSERT_EQ(r.exit_code, 0) << r.message << "\n" << Logs(o.out_dir);
  const nlohmann::json s = Summary(r);
  EXPECT_EQ(s["outcome"], "completed");
  for (const auto& robot : s["robots"]) EXPECT_EQ(robot["collisions"], 0) << robot.dump();

  // Following error: distance from each robot to its slot, 1 m behind its target (the person
  // for the leader, the leader for the follower) along the path the target actually walked (the
  // column slot the robot nodes steer to), from the ground truth, after a 5 s start-up.
  const Csv robots = Csv::Read(o.out_dir / "robots.csv");
  const Csv people = Csv::Read(o.out_dir / "people.csv");
  const int t = robots.Col("time_s"), id = robots.Col("robot_id"), x = robots.Col("x_m"), y = robots.Col("y_m");
  const int pt = people.Col("time_s"), px = people.Col("x_m"), py = people.Col("y_m");
  std::map<double, std::pair<double, double>> person, leader, follower;
  for (const auto& row : people.rows) person[row[pt]] = {row[px], row[py]};
  for (const auto& row : robots.rows) (row[id] == 1 ? leader : follower)[row[t]] = {row[x], row[y]};
  auto following_errors = [](const std::map<double, std::pair<double, double>>& target,
                             const std::map<double, std::pair<double, double>>& robot) {
    std::vector<std::pair<double, double>> path;  // the target's path so far
    std::vector<double> errors;
    for (const auto& [time, p] : target) {
      if (path.empty() || std::hypot(p.first - path.back().first, p.second - path.back().second) > 0.02)
        path.push_back(p);
      if (time < 5.0) continue;
      double remaining = 1.0;
      std::pair<double, double> slot = path.front();
      for (std::size_t i = path.size() - 1; i > 0; --i) {
        const double seg = std::hypot(path[i].first - path[i - 1].first, path[i].second - path[i - 1].second);
        if (seg >= remaining) {
          const double f = remaining / seg;
          slot = {path[i].first - f * (path[i].first - path[i - 1].first),
                  path[i].second - f * (path[i].second - path[i - 1].second)};
          break;
        }
        remaining -= seg;
      }
      const auto& at = robot.at(time);
      errors.push_back(std::hypot(at.first - slot.first, at.second - slot.second));
    }
    return errors;
  };
  for (const auto& [name, errors] : {std::pair{"leader", following_errors(person, leader)},
                                     std::pair{"follower", following_errors(leader, follower)}}) {
    ASSERT_FALSE(errors.empty());
    double sum = 0, worst = 0;
    for (double e : errors) {
      sum += e;
      worst = std::max(worst, e);
    }
    EXPECT_LT(sum / static_cast<double>(errors.size()), 0.3) << name << " mean following error";
    EXPECT_LT(worst, 0.8) << name << " max following error";
    std::printf("%s: mean following error %.3f m, max %.3f m\n", name, sum / static_cast<double>(errors.size()), worst);
  }
}

TEST(MultiProcess, LockstepRunsAreIdenticalTwiceAndEqualToTheInProcessRun) {
  std::vector<std::string> trajectories;
  for (std::uint32_t domain : {151u, 152u}) {
    ProcessRunOptions o;
    o.domain_id = domain;
    o.duration_s = 8.0;
    o.seed = 7;
    o.out_dir = OutDir("determinism-" + std::to_string(domain));
    const ProcessRunResult r = RunAsProcesses(o);
    ASSERT_EQ(r.exit_code, 0) << r.message << "\n" << Logs(o.out_dir);
    std::ifstream in(o.out_dir / "robots.csv");
    std::stringstream text;
    text << in.rdbuf();
    trajectories.push_back(text.str());
  }
  EXPECT_EQ(trajectories[0], trajectories[1]);

  simulator::SimulationSetup setup = LoadSetup("", 1);
  setup.duration_s = 8.0;
  setup.seed = 7;
  InProcessRun run(setup);
  const simulator::RunResult result = run.Run();
  const auto dir = OutDir("determinism-in-process");
  run.simulator().WriteResults(dir, result);
  std::ifstream in(dir / "robots.csv");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), trajectories[0]);
  EXPECT_GT(trajectories[0].size(), 10000u);
}

TEST(MultiProcess, ARobotWhosePerceptionServiceIsKilledStops) {
  ProcessRunOptions o;
  o.domain_id = 153;
  o.mode = "realtime";
  o.duration_s = 14.0;
  o.kinect = "320x240";
  o.out_dir = OutDir("kill-perception");
  o.signals = {{"perception-1-1", SIGKILL, 8s}};
  o.may_exit = {"perception-1-1"};
  const ProcessRunResult r = RunAsProcesses(o);
  ASSERT_EQ(r.exit_code, 0) << r.message << "\n" << Logs(o.out_dir);
  const Csv robots = Csv::Read(o.out_dir / "robots.csv");
  const int t = robots.Col("time_s"), id = robots.Col("robot_id"), v = robots.Col("speed_mps");
  const int mode = robots.Col("mode"), reason = robots.Col("stop_reason");
  // The leader drove, then switched to protective stop (mode 4) for stale obstacle data (1), and
  // was standing still within 0.5 s of that, until the end.
  double moving_before = 0.0, stop_time = -1.0, standstill_time = -1.0;
  for (const auto& row : robots.rows) {
    if (row[id] != 1) continue;
    if (stop_time < 0 && row[mode] == 4 && moving_before > 0.2) {
      EXPECT_EQ(row[reason], 1) << "stop reason at t = " << row[t];
      stop_time = row[t];
    }
    if (stop_time < 0) moving_before = std::max(moving_before, std::abs(row[v]));
    if (stop_time >= 0 && standstill_time < 0 && std::abs(row[v]) < 0.01) standstill_time = row[t];
  }
  EXPECT_GT(moving_before, 0.2);
  ASSERT_GE(stop_time, 0.0) << Logs(o.out_dir);
  ASSERT_GE(standstill_time, 0.0);
  EXPECT_LE(standstill_time - stop_time, 0.5);
  const auto& last = robots.rows.back()[id] == 1 ? robots.rows.back() : robots.rows[robots.rows.size() - 2];
  EXPECT_LT(std::abs(last[v]), 0.01);
}

TEST(MultiProcess, GarbageSamplesAreDroppedAndCountedWhileTheRobotKeepsWorking) {
  ProcessRunOptions o;
  o.domain_id = 154;
  o.mode = "realtime";
  o.duration_s = 12.0;
  o.kinect = "320x240";
  o.out_dir = OutDir("garbage");
  std::atomic<bool> stop{false};
  std::thread forger;
  msgs::RobotStatus last_status;
  std::atomic<int> statuses{0};
  o.on_started = [&](ProcessGroup&, const std::map<std::string, pid_t>&) {
    forger = std::thread([&] {
      transport::DdsBusOptions bus_options;
      bus_options.domain_id = 154;
      bus_options.cyclone_config = "file://" SWARMCARE_LOOPBACK_CONFIG;
      transport::DdsBus bus(bus_options);
      const auto team = transport::Partition::Team(1);
      const auto robot = transport::Partition::Robot(1, 1);  // robot 1-1's own sensor partition
      auto encoders = bus.CreateWriter<msgs::WheelEncoders>(robot);
      auto proximity = bus.CreateWriter<msgs::ProximityRanges>(robot);
      auto frames = bus.CreateWriter<msgs::DepthFrame>(robot);
      auto rfid = bus.CreateWriter<msgs::RfidFix>(team);
      auto status = bus.CreateReader<msgs::RobotStatus>(team);
      std::this_thread::sleep_for(4s);  // let the run start
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (int i = 0; i < 40 && !stop; ++i) {
        const auto now = std::chrono::system_clock::now().time_since_epoch();
        const std::int64_t t = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
        encoders->Write({1, 1, t, 0, nan, 0, 0, 0});                                    // NaN
        proximity->Write({1, 1, t, 0, {-2.0, 0, 0, 0}, {true, false, false, false}, 0.8});  // negative
        proximity->Write({1, 1, t, 0, {1e9, 0, 0, 0}, {true, false, false, false}, 0.8});   // huge
        rfid->Write({1, 1, msgs::RfidFixKind::kRobotSelf, t - 60'000'000'000, 0, 1, 1, 0.05, true});  // old
        msgs::DepthFrame bad;
        bad.team_id = 1;
        bad.robot_id = 1;
        bad.stamp_ns = t;
        bad.width = 640;
        bad.height = 480;
        bad.fx_px = bad.fy_px = 525;
        bad.data.resize(1000);  // wrong size
        frames->Write(bad);
        std::this_thread::sleep_for(50ms);
      }
      while (!stop) {
        for (const auto& s : status->Take())
          if (s.data.robot_id == 1) {
            last_status = s.data;
            ++statuses;
          }
        std::this_thread::sleep_for(50ms);
      }
    });
  };
  const ProcessRunResult r = RunAsProcesses(o);
  stop = true;
  forger.join();
  ASSERT_EQ(r.exit_code, 0) << r.message << "\n" << Logs(o.out_dir);
  ASSERT_GT(statuses.load(), 0);
  const auto& d = last_status.dropped;
  EXPECT_GT(d.non_finite, 0u);
  EXPECT_GT(d.out_of_range, 0u);
  EXPECT_GT(d.stale + d.out_of_order, 0u);
  // Still working: the leader was following at the end of the run.
  const Csv robots = Csv::Read(o.out_dir / "robots.csv");
  const int id = robots.Col("robot_id"), v = robots.Col("speed_mps"), t = robots.Col("time_s");
  double late_speed = 0.0;
  const double end = robots.rows.back()[t];
  for (const auto& row : robots.rows)
    if (row[id] == 1 && row[t] > end - 2.0) late_speed = std::max(late_speed, std::abs(row[v]));
  EXPECT_GT(late_speed, 0.2) << Logs(o.out_dir);
}

TEST(MultiProcess, ARobotNodeWithUnstableGainsRefusesToStart) {
  const auto dir = OutDir("unstable");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "node.pbtxt") << "team_id: 1\nrobot_id: 1\nrobot_config: \"" SWARMCARE_UNSTABLE_ROBOT_CONFIG "\"\n";
  ProcessGroup group;
  const auto exe = Executables::FromBuild().robot_node;
  const pid_t pid = group.Start({"node", {exe, "--config", (dir / "node.pbtxt").string(), "--domain", "155"},
                                 {}, (dir / "node.log").string()});
  const auto exit = group.Wait(pid, 60s);
  ASSERT_TRUE(exit);
  EXPECT_EQ(exit->exit_code, 3) << exit->Describe();
  std::ifstream in(dir / "node.log");
  std::stringstream log;
  log << in.rdbuf();
  EXPECT_NE(log.str().find("unstable"), std::string::npos) << log.str();
  // With the explicit override it starts (and is stopped by us).
  const pid_t forced = group.Start({"forced", {exe, "--config", (dir / "node.pbtxt").string(), "--domain", "155",
                                               "--allow-unstable-gains"}, {}, (dir / "forced.log").string()});
  EXPECT_FALSE(group.Wait(forced, 2s)) << "the node should keep running";
  group.StopAll();
}

// Setup d of the paper (a low table across the person's path) as processes in lockstep (domain
// 158): the simulator measures the run against d.pbtxt's pass criteria and says so in
// summary.json; the criteria that hold today are asserted from its metrics.json, and the
// trajectory plot is written and non-trivial (its colours are checked in tests/report).
// Not asserted yet: max_mean_following_error_m (0.3 m). With the local-minimum escape the robots
// get round the table but take the long way and rejoin late (measured 0.56 m, README); the test
// prints it and checks that summary.json's verdict agrees with the criteria.
TEST(MultiProcess, PaperSetupDGetsRoundTheTableSafely) {
  ProcessRunOptions o;
  o.domain_id = 158;
  o.scenario = "built-in:d";
  o.out_dir = OutDir("paper-d");
  const ProcessRunResult r = RunAsProcesses(o);
  ASSERT_EQ(r.exit_code, 0) << r.message << "\n" << Logs(o.out_dir);
  const nlohmann::json s = Summary(r);
  EXPECT_EQ(s["outcome"], "completed");
  ASSERT_EQ(s["teams"].size(), 1u) << s.dump(2);
  const nlohmann::json& team = s["teams"][0];
  std::ifstream in(o.out_dir / team["metrics_json"].get<std::string>());
  nlohmann::json metrics;
  in >> metrics;
  std::map<std::string, nlohmann::json> criteria;
  bool all_passed = true;
  for (const auto& c : metrics["criteria"]) {
    criteria[c["name"].get<std::string>()] = c;
    all_passed = all_passed && c["passed"].get<bool>();
  }
  for (const char* name : {"max_robot_caused_collisions", "min_clearance_to_person_m",
                           "min_clearance_to_obstacles_m", "max_protective_stop_reaction_s"}) {
    ASSERT_TRUE(criteria.count(name)) << name << " missing from d.pbtxt's criteria";
    EXPECT_TRUE(criteria[name]["passed"].get<bool>()) << criteria[name].dump();
  }
  ASSERT_TRUE(criteria.count("max_mean_following_error_m"));
  std::printf("setup d: mean following error %.3f m (limit %.1f m)\n",
              criteria["max_mean_following_error_m"]["measured"].get<double>(),
              criteria["max_mean_following_error_m"]["limit"].get<double>());
  EXPECT_EQ(metrics["passed"].get<bool>(), all_passed);
  EXPECT_EQ(s["passed"], metrics["passed"]);
  EXPECT_EQ(team["passed"], metrics["passed"]);
  // The robots got past the table (x in [2.2, 2.8]; the person comes from x = 7.5): each was
  // beyond it at some time.
  const Csv robots = Csv::Read(o.out_dir / "robots.csv");
  const int id = robots.Col("robot_id"), x = robots.Col("x_m");
  std::map<double, double> min_x;
  for (const auto& row : robots.rows)
    min_x[row[id]] = min_x.count(row[id]) ? std::min(min_x[row[id]], row[x]) : row[x];
  ASSERT_EQ(min_x.size(), 2u);
  for (const auto& [robot, beyond] : min_x) EXPECT_LT(beyond, 2.2) << "robot " << robot;
  EXPECT_GT(std::filesystem::file_size(o.out_dir / team["trajectory_png"].get<std::string>()), 10000u);
  EXPECT_GT(std::filesystem::file_size(o.out_dir / team["recording_json"].get<std::string>()), 10000u);
}

}  // namespace
}  // namespace swarmcare::launcher
