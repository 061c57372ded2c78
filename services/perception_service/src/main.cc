// swarmcare-perception: one robot's Kinect depth frames → obstacle scans, over DDS.
// See include/swarmcare/perception_service/perception_service_core.h; --help for options.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>

#include "swarmcare/perception_service/settings.h"
#include "swarmcare/services/runtime.h"

using namespace swarmcare;

int main(int argc, char** argv) {
  CLI::App app{"swarmcare perception service: Kinect depth frames of one robot -> per-sector "
               "obstacle distances and approach rates (eq 8), over DDS"};
  std::string config_path;
  std::optional<std::uint32_t> team, robot_id;
  bool lockstep = false;
  services::CommonOptions common;
  app.add_option("-c,--config", config_path, "Service configuration (.pbtxt, perception_service.proto)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--team", team, "Override team_id");
  app.add_option("--robot-id", robot_id, "Override robot_id");
  app.add_flag("--lockstep", lockstep, "Simulation lockstep (services/common lockstep.h)");
  services::AddCommonOptions(&app, &common);
  CLI11_PARSE(app, argc, argv);
  try {
    services::SetUpLogging("perception", common.log_level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }

  perception_service::ServiceSettings settings;
  try {
    config::PerceptionServiceConfig c;
    config::ParseTextFile(config_path, &c);
    if (team) c.set_team_id(*team);
    if (robot_id) c.set_robot_id(*robot_id);
    if (auto problems = config::CheckFieldRules(c, config_path); !problems.empty())
      throw config::ConfigError(problems);
    std::filesystem::path robot_path = c.has_robot_config()
                                           ? std::filesystem::path(c.robot_config())
                                           : std::filesystem::path(config::DefaultRobotConfigPath());
    if (robot_path.is_relative()) robot_path = std::filesystem::path(config_path).parent_path() / robot_path;
    settings = perception_service::MakeServiceSettings(c, config::LoadRobotConfig(robot_path.string()),
                                                       config_path);
    settings.lockstep = lockstep;
  } catch (const config::ConfigError& e) {
    spdlog::error("invalid configuration:\n{}", e.what());
    return 2;
  }

  services::InstallStopSignals();
  try {
    auto bus = services::CreateDdsBus(common, "perception-" + std::to_string(settings.robot_id));
    perception_service::PerceptionServiceCore core(*bus, settings);
    spdlog::info("team {} robot {}: camera at z = {:.2f} m, pitch {:.1f} deg, {} fine sectors", settings.team_id,
                 settings.robot_id, settings.mount.z_m, settings.mount.pitch_down_rad * 180 / 3.14159265,
                 settings.perception.fine_sector_count);
    services::RateLimitedLog log;
    std::uint64_t rejected_seen = 0;
    if (lockstep) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!core.WaitForRobotNode(std::chrono::milliseconds(100))) {
        if (services::StopRequested()) return 0;
        if (std::chrono::steady_clock::now() > deadline) {
          spdlog::error("lockstep start-up: no robot node subscribed to the scans within 60 s");
          return 4;
        }
      }
    }
    while (!services::StopRequested()) {
      if (!core.frames()->WaitForData(std::chrono::milliseconds(100))) continue;
      core.Poll();
      // Lockstep: a frame waits for its tick's encoder sample (usually there already).
      while (core.HasWaitingFrames() && !services::StopRequested()) {
        core.encoders()->WaitForData(std::chrono::milliseconds(20));
        core.Poll();
      }
      std::uint64_t rejected = 0;
      for (auto n : core.counters().rejected_by_error) rejected += n;
      if (rejected > rejected_seen) {
        log.Warn("rejected", "rejected " + std::to_string(rejected - rejected_seen) + " frame(s): " +
                                 std::string(perception::ToString(core.last_result().error)));
        rejected_seen = rejected;
      }
    }
    spdlog::info("stopping after {} frames ({} published scans)", core.counters().frames,
                 core.counters().scans_published);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 4;
  }
}
