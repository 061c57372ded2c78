#include "run_command.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iomanip>
#include <ostream>

#include "cli_checks.h"
#include "swarmcare/launcher/run.h"
#include "swarmcare/report/report.h"
#include "swarmcare/services/runtime.h"
#include "swarmcare/simulator/app.h"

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
}

// The metrics table of every team of a run folder; with time_series, each team's CSV recomputed
// from its recording (lossless JSON, so the same numbers the simulator measured).
bool PrintEvaluation(const std::filesystem::path& dir, const RunOptions& o, std::ostream& out) {
  const RunFolder folder = ReadRunFolder(dir);
  for (const TeamResult& team : folder.teams) {
    out << report::FormatRunTable(team.metrics);
    out << "plot: " << team.trajectory_png.string() << "\n";
    if (o.time_series) {
      const scenario::SimulationSetup evaluation = simulator::EvaluationScenario(o.scenario);
      const metrics::Recording recording = report::ReadRecordingJson(team.recording_json.string());
      metrics::MetricsOptions options = evaluation.metrics_options;
      options.keep_time_series = true;
      const world::Scene scene(launcher::LoadSetup(o.scenario, o.teams).scene);
      const metrics::RunMetrics again = metrics::ComputeMetrics(recording, scene, options);
      std::filesystem::path csv = team.recording_json;
      csv.replace_filename(team.recording_json.filename().string().substr(
                               0, team.recording_json.filename().string().size() - std::string("recording.json").size()) +
                           "time_series.csv");
      report::WriteTimeSeriesCsv(csv.string(), recording, again);
      out << "time series: " << csv.string() << "\n";
    }
  }
  return folder.passed;
}

}  // namespace

RunFolder ReadRunFolder(const std::filesystem::path& dir) {
  const std::filesystem::path summary_path = dir / "summary.json";
  std::ifstream in(summary_path);
  if (!in) throw std::runtime_error(summary_path.string() + ": cannot open");
  nlohmann::json s;
  try {
    in >> s;
    RunFolder folder;
    folder.setup = s.at("setup").get<std::string>();
    folder.outcome = s.at("outcome").get<std::string>();
    folder.passed = s.at("passed").get<bool>();
    for (const nlohmann::json& t : s.at("teams")) {
      TeamResult team;
      team.team_id = t.at("team_id").get<std::uint32_t>();
      team.metrics = report::ReadRunMetricsJson((dir / t.at("metrics_json").get<std::string>()).string());
      team.recording_json = std::filesystem::absolute(dir / t.at("recording_json").get<std::string>());
      team.trajectory_png = std::filesystem::absolute(dir / t.at("trajectory_png").get<std::string>());
      folder.teams.push_back(std::move(team));
    }
    if (folder.teams.empty()) throw std::runtime_error("no team was evaluated");
    return folder;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(summary_path.string() + ": " + e.what());
  }
}

void AddRunOptions(CLI::App* app, RunOptions* o) {
  app->add_option("--scenario", o->scenario,
                  "Scenario file (.pbtxt) or built-in:<a..h>; default: setup a (empty room, leader "
                  "and follower)");
  app->add_option("--teams", o->teams, "Without --scenario: this many teams in setup a")
      ->check(CLI::Range(1u, 64u));
  app->add_option("--mode", o->mode, "lockstep or realtime (default: the scenario's)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app->add_option("--duration", o->duration_s, "Simulated seconds (default: the scenario's)")
      ->check(SimulatedSeconds());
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
  app->add_flag("--full-frames", o->full_frames,
                "With --in-process: render every Kinect pixel (default: only those the perception "
                "reads; the run is the same to the bit)");
  app->add_flag("--no-realtime-priority", o->no_realtime_priority,
                "Real-time mode: run every child at normal scheduling (default, where permitted: "
                "simulator SCHED_FIFO 30 on the last CPU, robot nodes SCHED_FIFO 20 on the others, "
                "perception and supervisors nice -10, and the SCHED_FIFO children hold a zero CPU "
                "wake-up latency (PM QoS); launcher/run.h)");
  app->add_flag("--time-series", o->time_series,
                "Also write each team's time_series.csv (per sample: poses, modes, following "
                "error, clearances, lateral deviation, stop cause)");
  app->footer(
      "Results in --out: robots.csv, people.csv (ground truth), summary.json (outcome, "
      "\"passed\"), per team metrics.json, trajectory.png, recording.json, logs/ and config/.\n"
      "Exit status: 0 the run completed and every pass criterion of the scenario holds; 1 a "
      "process failed or the run did not complete; 2 bad input; 3 the run completed but a pass "
      "criterion failed; 130 interrupted.");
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
        return kRunBadInput;
      }
      setup.mode = simulator::SimulationMode::kLockstep;
      const scenario::SimulationSetup evaluation = simulator::EvaluationScenario(o.scenario);
      launcher::InProcessOptions in_process_options;
      in_process_options.render_only_perceived_pixels = !o.full_frames;
      launcher::InProcessRun run(setup, in_process_options);
      const simulator::RunResult result = run.Run();
      run.simulator().WriteResults(out_dir, result);
      const bool completed = result.outcome == simulator::RunResult::Outcome::kCompleted;
      simulator::WriteEvaluation(run.simulator(), completed, evaluation, out_dir, o.time_series);
      PrintSummary(out_dir / "summary.json", out);
      RunOptions printed = o;
      printed.time_series = false;  // written above with the run
      const bool passed = PrintEvaluation(out_dir, printed, out);
      out << "results in " << out_dir.string() << "\n";
      if (!completed) return kRunFailed;
      return passed ? kRunPassed : kRunCriteriaFailed;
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
    bool passed = false;
    if (!r.summary_path.empty()) {
      PrintSummary(r.summary_path, out);
      try {
        passed = PrintEvaluation(r.summary_path.parent_path(), o, out);
      } catch (const std::exception& e) {
        err << "swarmcare run: no evaluation: " << e.what() << "\n";
      }
    }
    out << "results and logs in " << out_dir.string() << "\n";
    if (r.exit_code == kRunInterrupted) return kRunInterrupted;
    if (r.exit_code != 0) return kRunFailed;
    return passed ? kRunPassed : kRunCriteriaFailed;
  } catch (const std::exception& e) {
    err << "swarmcare run: " << e.what() << "\n";
    return kRunBadInput;
  }
}

}  // namespace swarmcare::cli
