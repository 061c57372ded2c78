#include "run_command.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iomanip>
#include <ostream>

#include "swarmcare/launcher/run.h"
#include "swarmcare/services/runtime.h"

namespace swarmcare::cli {

namespace {

void PrintSummary(const std::filesystem::path& summary_path, std::ostream& out) {
  std::ifstream in(summary_path);
  nlohmann::json s;
  try {
    in >> s;
  } catch (const std::exception& e) {
    out << "cannot read " << summary_path << ": " << e.what() << "\n";
    return;
  }
  out << "setup " << s.value("setup", "?") << ", " << s.value("mode", "?") << ", seed "
      << s.value("seed", 0) << ": " << s.value("outcome", "?") << " after "
      << s.value("simulated_s", 0.0) << " s simulated\n";
  out << "  team robot  collisions  min clearance [m]  min clearance to people [m]\n";
  for (const auto& r : s.value("robots", nlohmann::json::array())) {
    out << "  " << std::setw(4) << r.value("team_id", 0) << std::setw(6) << r.value("robot_id", 0)
        << std::setw(12) << r.value("collisions", 0) << std::setw(19) << std::fixed
        << std::setprecision(3) << r.value("min_clearance_m", NAN) << std::setw(29)
        << r.value("min_people_clearance_m", NAN) << std::defaultfloat << "\n";
  }
}

}  // namespace

void AddRunOptions(CLI::App* app, RunOptions* o) {
  app->add_option("--scenario", o->scenario,
                  "Scenario file (.pbtxt) or built-in:<a..h>; default: setup a (empty room, leader "
                  "and follower)");
  app->add_option("--teams", o->teams, "Without --scenario: this many teams in setup a")
      ->check(CLI::Range(1u, 64u));
  app->add_option("--mode", o->mode, "lockstep or realtime (default: the scenario's)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app->add_option("--duration", o->duration_s, "Simulated seconds (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app->add_option("--seed", o->seed, "Seed (default: the scenario's)");
  app->add_option("--domain", o->domain_id, "DDS domain id")->check(CLI::Range(0u, 230u));
  app->add_option("--dds-config", o->dds_config,
                  "Cyclone configuration for every process (default: CYCLONEDDS_URI, else "
                  "deploy/cyclonedds/loopback.xml)");
  app->add_option("--out", o->out_dir, "Output folder (default: out/run-<time>)");
  app->add_option("--log-level", o->log_level, "Log level of the child processes")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app->add_option("--kinect", o->kinect, "Without --scenario: Kinect resolution")
      ->check(CLI::IsMember({"640x480", "320x240"}));
  app->add_flag("--in-process", o->in_process,
                "Run in this process (lockstep, in-process bus) instead of as separate processes");
  app->add_flag("--no-realtime-priority", o->no_realtime_priority,
                "Real-time mode: run every child at normal scheduling (default: SCHED_FIFO "
                "simulator 30, robot nodes 20, perception 10 where permitted; launcher/run.h)");
}

int RunRun(const RunOptions& o, std::ostream& out, std::ostream& err) {
  std::filesystem::path out_dir = o.out_dir;
  if (out_dir.empty()) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    out_dir = std::filesystem::path("out") / (std::string("run-") + stamp);
  }
  try {
    if (o.in_process) {
      simulator::SimulationSetup setup = launcher::LoadSetup(o.scenario, o.teams);
      if (o.duration_s) setup.duration_s = *o.duration_s;
      if (o.seed) setup.seed = *o.seed;
      if (!o.mode.empty() && o.mode != "lockstep") {
        err << "swarmcare run: --in-process runs are lockstep only\n";
        return 2;
      }
      setup.mode = simulator::SimulationMode::kLockstep;
      launcher::InProcessRun run(setup);
      const simulator::RunResult result = run.Run();
      run.simulator().WriteResults(out_dir, result);
      PrintSummary(out_dir / "summary.json", out);
      out << "results in " << out_dir.string() << "\n";
      return 0;
    }
    launcher::ProcessRunOptions p;
    p.scenario = o.scenario;
    p.teams = o.teams;
    if (!o.mode.empty()) p.mode = o.mode;
    p.duration_s = o.duration_s;
    p.seed = o.seed;
    p.domain_id = o.domain_id;
    p.dds_config = o.dds_config;
    p.out_dir = out_dir;
    p.log_level = o.log_level;
    p.kinect = o.kinect;
    if (o.no_realtime_priority) p.realtime_priorities = launcher::RealtimePriorities::Off();
    services::InstallStopSignals();
    const launcher::ProcessRunResult r = launcher::RunAsProcesses(p, services::StopRequested);
    for (const auto& e : r.exits) out << "  " << e.name << ": " << e.Describe() << "\n";
    if (!r.message.empty()) err << "swarmcare run: " << r.message << "\n";
    if (!r.summary_path.empty()) PrintSummary(r.summary_path, out);
    out << "results and logs in " << out_dir.string() << "\n";
    if (r.exit_code == 130) return 130;
    return r.exit_code == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    err << "swarmcare run: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace swarmcare::cli
