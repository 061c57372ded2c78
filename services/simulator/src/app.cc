#include "swarmcare/simulator/app.h"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/config/text_config.h"
#include "swarmcare/simulator/from_scenario.h"
#include "swarmcare/simulator/simulator.h"
#include "swarmcare/transport/cyclone_config.h"
#include "swarmcare/transport/dds_bus.h"
#include "swarmcare/transport/errors.h"

namespace swarmcare::simulator {

namespace {

// Set by the signal handler, read by the run loop (an atomic store is async-signal-safe when the
// atomic is lock-free, which static_assert checks).
std::atomic<Simulator*> g_running_simulator{nullptr};
std::atomic<bool> g_stop_signalled{false};
static_assert(std::atomic<Simulator*>::is_always_lock_free);
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void HandleStopSignal(int) {
  g_stop_signalled.store(true);
  if (Simulator* sim = g_running_simulator.load()) sim->RequestStop();
}

// Installs the handlers and restores the previous ones on destruction.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signalled.store(false);
    struct sigaction action {};
    action.sa_handler = HandleStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    g_running_simulator.store(nullptr);
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

struct Options {
  std::string mode = "lockstep";
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::uint32_t teams = 1;
  std::string robot_config;
  std::string kinect = "640x480";
  std::uint32_t domain_id = 0;
  std::string cyclone_config;
  std::string out_dir;
  std::string log_level = "info";
  double reply_timeout_s = 20.0;
  double wait_for_nodes_s = 30.0;
  bool no_perception = false;
  std::string scenario;
};

}  // namespace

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
  app.add_option("--domain", o.domain_id, "DDS domain id")
      ->check(CLI::Range(0u, 230u))
      ->capture_default_str();
  app.add_option("--cyclone-config", o.cyclone_config,
                 "Cyclone configuration (file or XML); default: CYCLONEDDS_URI, else loopback.xml");
  app.add_option("--out", o.out_dir, "Folder for robots.csv, people.csv, summary.json");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  app.add_option("--reply-timeout", o.reply_timeout_s,
                 "Lockstep: wall-clock seconds to wait for one tick's WheelCommands")
      ->capture_default_str();
  app.add_option("--wait-for-nodes", o.wait_for_nodes_s,
                 "Seconds to wait for every node's endpoints before the first tick (0: do not wait)")
      ->capture_default_str();
  app.add_option("--scenario", o.scenario,
                 "Scenario file (.pbtxt, libs/scenario) or built-in:<a..h>; default: setup a. Its "
                 "duration, seed and mode apply unless given on the command line");
  app.add_flag("--no-perception", o.no_perception,
               "Do not wait for DepthFrame readers (runs without perception services)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? kExitOk : kExitBadConfiguration;
  }
  spdlog::set_level(spdlog::level::from_str(o.log_level));

  std::vector<std::string> problems;
  if (!(o.reply_timeout_s > 0.0 && o.reply_timeout_s <= 3600.0)) {
    problems.push_back("--reply-timeout: must be in (0, 3600] s");
  }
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
  try {
    setup = from_scenario ? LoadSetupFromScenario(o.scenario) : BuildSetupA(o.teams, o.robot_config);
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

  StopSignals signals;
  std::unique_ptr<transport::DdsBus> bus;
  std::unique_ptr<Simulator> simulator;
  try {
    const transport::CycloneConfigChoice choice = transport::SelectCycloneConfig(
        o.cyclone_config.empty() ? std::nullopt : std::optional<std::string>(o.cyclone_config));
    spdlog::info("DDS domain {}, configuration from {}", o.domain_id, choice.Describe());
    transport::DdsBusOptions bus_options;
    bus_options.domain_id = o.domain_id;
    bus_options.cyclone_config = choice.config;
    bus_options.participant_name = "swarmcare-simulator";
    bus = std::make_unique<transport::DdsBus>(bus_options);
    SimulatorOptions options;
    options.reply_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(o.reply_timeout_s));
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
  g_running_simulator.store(simulator.get());
  if (g_stop_signalled.load()) simulator->RequestStop();

  try {
    if (o.wait_for_nodes_s > 0.0) {
      spdlog::info("waiting up to {} s for {} robot node(s){}", o.wait_for_nodes_s,
                   simulator->world().robot_count(), o.no_perception ? "" : " and perception");
      const auto deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(o.wait_for_nodes_s));
      std::string missing = "?";
      // Short waits so a signal is seen promptly.
      while (!g_stop_signalled.load() && std::chrono::steady_clock::now() < deadline) {
        missing = simulator->WaitForNodes(std::chrono::milliseconds(250), !o.no_perception);
        if (missing.empty()) break;
      }
      if (g_stop_signalled.load()) {
        spdlog::info("stopped before the run started");
        return kExitOk;
      }
      if (!missing.empty()) {
        err << "swarmcare-simulator: nodes missing after " << o.wait_for_nodes_s
            << " s: " << missing << '\n';
        return kExitRunFailed;
      }
    }
    const RunResult result = simulator->Run();
    spdlog::info("run {}: {} ticks, {:.2f} s simulated; WheelCommands accepted {}, dropped {}",
                 OutcomeName(result.outcome), result.ticks, result.simulated_s,
                 simulator->command_counters().accepted, simulator->command_counters().dropped());
    if (!o.out_dir.empty()) {
      simulator->WriteResults(o.out_dir, result);
      spdlog::info("ground truth and summary written to {}", o.out_dir);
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
