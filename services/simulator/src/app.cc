#include "swarmcare/simulator/app.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/config/text_config.h"
#include "swarmcare/report/report.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/simulator/evaluation.h"
#include "swarmcare/simulator/from_scenario.h"
#include "swarmcare/simulator/simulator.h"
#include "swarmcare/services/runtime.h"
#include "swarmcare/transport/dds_bus.h"
#include "swarmcare/transport/errors.h"

namespace swarmcare::simulator {

namespace {

struct Options {
  std::string mode = "lockstep";
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::uint32_t teams = 1;
  std::string robot_config;
  std::string kinect = "640x480";
  services::CommonOptions common;  // --domain, --dds-config, --log-level
  std::string out_dir;
  double reply_timeout_s = 20.0;
  double wait_for_nodes_s = 30.0;
  double settle_s = 1.0;
  bool no_perception = false;
  std::string scenario;
  bool time_series = false;
};

}  // namespace

scenario::SimulationSetup EvaluationScenario(const std::string& path_or_built_in) {
  const std::string prefix = "built-in:";
  if (path_or_built_in.empty()) return scenario::ToSimulationSetup(scenario::BuiltIn("a"));
  if (path_or_built_in.rfind(prefix, 0) == 0)
    return scenario::ToSimulationSetup(scenario::BuiltIn(path_or_built_in.substr(prefix.size())));
  return scenario::ToSimulationSetup(scenario::LoadScenario(path_or_built_in));
}

bool WriteEvaluation(const Simulator& simulator, bool run_completed,
                     const scenario::SimulationSetup& scenario, const std::filesystem::path& dir,
                     bool time_series_csv) {
  using nlohmann::json;
  const std::size_t team_count = simulator.setup().teams.size();
  bool passed = run_completed;
  json teams = json::array();
  for (std::size_t t = 0; t < team_count; ++t) {
    const std::uint32_t team_id = simulator.setup().teams[t].team_id;
    const metrics::RunMetrics run = EvaluateTeam(simulator, t, scenario);
    // The recording again, with the slots the metrics used, for the plot and the CSV.
    metrics::Recording recording = simulator.MetricsRecording(t);
    scenario::FillFormationSlots(scenario, &recording);
    const std::string prefix = team_count > 1 ? "team" + std::to_string(team_id) + "-" : "";
    const report::RunReportFiles files =
        report::WriteRunReport(dir, prefix, recording, simulator.setup().scene, run, time_series_csv);
    passed = passed && run.passed;
    teams.push_back({{"team_id", team_id},
                     {"name", run.name},
                     {"passed", run.passed},
                     {"first_failure", run.FirstFailure()},
                     {"metrics_json", files.metrics_json},
                     {"trajectory_png", files.trajectory_png},
                     {"recording_json", files.recording_json},
                     {"time_series_csv", files.time_series_csv}});
  }
  const std::filesystem::path path = dir / "summary.json";
  json summary = json::object();
  {
    std::ifstream in(path);
    if (in) summary = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (summary.is_discarded()) summary = json::object();
  }
  summary["evaluated_against"] = scenario.name;
  summary["teams"] = teams;
  summary["passed"] = passed;
  std::ofstream out(path);
  out << report::JsonText(summary) << '\n';
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return passed;
}

int RunSimulatorApp(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "swarmcare-simulator: the world simulator. Integrates every robot's plant at 1 kHz from "
      "the WheelCommands it receives and publishes every sensor topic, in lockstep "
      "(services/common lockstep.h) or in real time. Runs setup a of paper-setups.md."};
  Options o;
  app.add_option("--mode", o.mode, "lockstep or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "Simulated seconds")->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of every noise and motion stream")->capture_default_str();
  app.add_option("--teams", o.teams, "Teams (each in its own copy of the home)")
      ->check(CLI::Range(1u, 64u))
      ->capture_default_str();
  app.add_option("--robot-config", o.robot_config,
                 "Robot configuration (.pbtxt) of every robot (default: the shipped one)");
  app.add_option("--kinect", o.kinect, "Kinect resolution")
      ->check(CLI::IsMember({"640x480", "320x240"}))
      ->capture_default_str();
  app.add_option("--out", o.out_dir,
                 "Folder for robots.csv, people.csv, summary.json, and per team metrics.json, "
                 "trajectory.png, recording.json");
  services::AddCommonOptions(&app, &o.common);
  app.add_option("--reply-timeout", o.reply_timeout_s,
                 "Lockstep: wall-clock seconds to wait for one tick's WheelCommands")
      ->capture_default_str();
  app.add_option("--wait-for-nodes", o.wait_for_nodes_s,
                 "Seconds to wait for every node's endpoints before the first tick (0: do not wait)")
      ->capture_default_str();
  app.add_option("--scenario", o.scenario,
                 "Scenario file (.pbtxt, libs/scenario) or built-in:<a..h>; default: setup a. Its "
                 "duration, seed and mode apply unless given on the command line");
  app.add_option("--settle", o.settle_s,
                 "Seconds to wait after every node matched before the first tick: discovery is "
                 "asymmetric, and a node's reader that has not yet matched the simulator's writer "
                 "loses tick 1's volatile samples (depth frames are best-effort)")
      ->capture_default_str();
  app.add_flag("--no-perception", o.no_perception,
               "Do not wait for DepthFrame readers (runs without perception services)");
  app.add_flag("--time-series", o.time_series,
               "Also write each team's time series (time_series.csv: poses, modes, following "
               "error, clearances, lateral deviation, stop cause per sample) to --out");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? kExitOk : kExitBadConfiguration;
  }
  services::SetUpLogging("simulator", o.common.log_level);

  std::vector<std::string> problems;
  if (!(o.reply_timeout_s > 0.0 && o.reply_timeout_s <= 3600.0)) {
    problems.push_back("--reply-timeout: must be in (0, 3600] s");
  }
  if (!(o.settle_s >= 0.0 && o.settle_s <= 60.0)) problems.push_back("--settle: must be in [0, 60] s");
  if (!(o.wait_for_nodes_s >= 0.0 && o.wait_for_nodes_s <= 3600.0)) {
    problems.push_back("--wait-for-nodes: must be in [0, 3600] s");
  }
  const bool from_scenario = !o.scenario.empty();
  auto given = [&](const char* name) { return app.get_option(name)->count() > 0; };
  if (from_scenario && given("--teams") && o.teams != 1) {
    problems.push_back("--teams: a scenario describes one team; run one simulator per scenario");
  }
  if (from_scenario && given("--robot-config")) {
    problems.push_back("--robot-config: the scenario names its robot configuration (team.robot_config)");
  }
  SimulationSetup setup;
  scenario::SimulationSetup evaluation;  // what the run is measured against
  try {
    setup = from_scenario ? LoadSetupFromScenario(o.scenario) : BuildSetupA(o.teams, o.robot_config);
    evaluation = EvaluationScenario(o.scenario);
  } catch (const std::exception& e) {
    problems.push_back(e.what());
  }
  if (!from_scenario || given("--mode")) {
    setup.mode = o.mode == "realtime" ? SimulationMode::kRealTime : SimulationMode::kLockstep;
  }
  if (!from_scenario || given("--duration")) setup.duration_s = o.duration_s;
  if (!from_scenario || given("--seed")) setup.seed = o.seed;
  if (!from_scenario || given("--kinect")) {
    setup.kinect = o.kinect == "320x240" ? world::KinectQvgaModel() : world::KinectModel{};
  }
  for (const std::string& problem : ValidateSetup(setup)) problems.push_back(problem);
  if (!problems.empty()) {
    err << "swarmcare-simulator: bad configuration:\n";
    for (const std::string& problem : problems) err << "  " << problem << '\n';
    return kExitBadConfiguration;
  }

  // Robot configurations before DDS: a bad file must not cost a participant on the domain.
  try {
    for (const TeamSetup& team : setup.teams) {
      for (const RobotSetup& robot : team.robots) config::LoadRobotConfig(robot.config_path);
    }
  } catch (const config::ConfigError& e) {
    err << "swarmcare-simulator: bad robot configuration: " << e.what() << '\n';
    return kExitBadConfiguration;
  }

  services::InstallStopSignals();
  std::unique_ptr<transport::DdsBus> bus;
  std::unique_ptr<Simulator> simulator;
  try {
    bus = services::CreateDdsBus(o.common, "swarmcare-simulator");
    SimulatorOptions options;
    options.reply_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(o.reply_timeout_s));
    options.stop_requested = services::StopRequested;
    simulator = std::make_unique<Simulator>(setup, *bus, options);
  } catch (const transport::ConfigError& e) {
    err << "swarmcare-simulator: bad configuration: " << e.what() << '\n';
    return kExitBadConfiguration;
  } catch (const config::ConfigError& e) {
    err << "swarmcare-simulator: bad robot configuration: " << e.what() << '\n';
    return kExitBadConfiguration;
  } catch (const SetupError& e) {
    err << "swarmcare-simulator: " << e.what() << '\n';
    return kExitBadConfiguration;
  } catch (const std::invalid_argument& e) {
    err << "swarmcare-simulator: bad configuration: " << e.what() << '\n';
    return kExitBadConfiguration;
  } catch (const std::exception& e) {
    err << "swarmcare-simulator: cannot start: " << e.what() << '\n';
    return kExitRunFailed;
  }

  try {
    if (o.wait_for_nodes_s > 0.0) {
      spdlog::info("waiting up to {} s for {} robot node(s){}", o.wait_for_nodes_s,
                   simulator->world().robot_count(), o.no_perception ? "" : " and perception");
      const auto deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(o.wait_for_nodes_s));
      std::string missing = "?";
      // Short waits so a signal is seen promptly.
      while (!services::StopRequested() && std::chrono::steady_clock::now() < deadline) {
        missing = simulator->WaitForNodes(std::chrono::milliseconds(250), !o.no_perception);
        if (missing.empty()) break;
      }
      if (services::StopRequested()) {
        spdlog::info("stopped before the run started");
        return kExitOk;
      }
      if (!missing.empty()) {
        err << "swarmcare-simulator: nodes missing after " << o.wait_for_nodes_s
            << " s: " << missing << '\n';
        return kExitRunFailed;
      }
      spdlog::info("every node matched; settling {} s before tick 1", o.settle_s);
      const auto settle_end = std::chrono::steady_clock::now() +
                              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(o.settle_s));
      while (!services::StopRequested() && std::chrono::steady_clock::now() < settle_end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    const RunResult result = simulator->Run();
    spdlog::info("run {}: {} ticks, {:.2f} s simulated; WheelCommands accepted {}, dropped {}",
                 OutcomeName(result.outcome), result.ticks, result.simulated_s,
                 simulator->command_counters().accepted, simulator->command_counters().dropped());
    if (!o.out_dir.empty()) {
      simulator->WriteResults(o.out_dir, result);
      const bool passed = WriteEvaluation(*simulator, result.outcome == RunResult::Outcome::kCompleted,
                                          evaluation, o.out_dir, o.time_series);
      spdlog::info("ground truth, metrics, plot and summary written to {}: {}", o.out_dir,
                   passed ? "pass criteria hold" : "pass criteria FAILED");
    }
    if (result.outcome == RunResult::Outcome::kReplyTimeout) {
      err << "swarmcare-simulator: " << result.message << '\n';
      return kExitRunFailed;
    }
    return kExitOk;
  } catch (const std::exception& e) {
    err << "swarmcare-simulator: run failed: " << e.what() << '\n';
    return kExitRunFailed;
  }
}

}  // namespace swarmcare::simulator
