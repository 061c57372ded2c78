// swarmcare-supervisor: a team's swarm supervisor (roles, failover, formation health) over DDS.
// See include/swarmcare/supervisor/supervisor_core.h for topics and behaviour; --help for options.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <thread>

#include "swarmcare/config/text_config.h"
#include "swarmcare/services/runtime.h"
#include "swarmcare/supervisor/supervisor_core.h"

using namespace swarmcare;

int main(int argc, char** argv) {
  CLI::App app{"swarmcare supervisor: assigns a team's leader and follower slots (epoch-fenced, "
               "hot standby through DDS exclusive ownership) and publishes the formation's health, "
               "over DDS"};
  std::string config_path;
  std::optional<std::uint32_t> team, supervisor_id;
  std::optional<std::int32_t> strength;
  bool lockstep = false;
  services::CommonOptions common;
  app.add_option("-c,--config", config_path, "Supervisor configuration (.pbtxt, supervisor.proto)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--team", team, "Override team_id");
  app.add_option("--supervisor-id", supervisor_id, "Override supervisor_id");
  app.add_option("--strength", strength, "Override ownership_strength (the primary's is higher)");
  app.add_flag("--lockstep", lockstep,
               "Simulation lockstep: fixed assignment before tick 1, ages in simulated time");
  services::AddCommonOptions(&app, &common);
  CLI11_PARSE(app, argc, argv);
  try {
    services::SetUpLogging("supervisor", common.log_level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }

  supervisor::SupervisorSettings settings;
  try {
    config::SupervisorConfig c;
    config::ParseTextFile(config_path, &c);
    if (team) c.set_team_id(*team);
    if (supervisor_id) c.set_supervisor_id(*supervisor_id);
    if (strength) c.set_ownership_strength(*strength);
    if (auto problems = config::CheckFieldRules(c, config_path); !problems.empty())
      throw config::ConfigError(problems);
    settings = supervisor::MakeSupervisorSettings(c, config_path);
    settings.lockstep = lockstep;
  } catch (const config::ConfigError& e) {
    spdlog::error("invalid configuration:\n{}", e.what());
    return 2;
  }

  services::InstallStopSignals();
  try {
    auto bus = services::CreateDdsBus(common, "supervisor-" + std::to_string(settings.team_id) + "-" +
                                                  std::to_string(settings.supervisor_id));
    supervisor::SupervisorCore core(*bus, settings, [](const std::string& what) { spdlog::info("{}", what); });
    spdlog::info("team {} supervisor {} (strength {}): {} robots, {} formation, spacing {:.2f} m, robot lease "
                 "{:.2f} s, {} mode",
                 settings.team_id, settings.supervisor_id, settings.ownership_strength, settings.robot_ids.size(),
                 formation::ShapeName(settings.shape), settings.spacing_m, settings.robot_lease_s,
                 lockstep ? "lockstep" : "real-time");
    // 50 Hz: failover reacts within the robot lease + 20 ms; poses are keep-last per robot, so
    // nothing queues between cycles.
    constexpr auto kCycle = std::chrono::milliseconds(20);
    auto next = std::chrono::steady_clock::now();
    while (!services::StopRequested()) {
      core.Step(services::RealtimeNowNs());
      next += kCycle;
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // after a stall, no burst of catch-up cycles
      std::this_thread::sleep_until(next);
    }
    spdlog::info("stopping ({}; highest epoch {})", core.active() ? "active" : "standby", core.highest_epoch());
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 4;
  }
}
