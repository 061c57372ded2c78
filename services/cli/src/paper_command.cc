#include "paper_command.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <ostream>
#include <set>

#include "run_command.h"
#include "cli_checks.h"
#include "swarmcare/launcher/run.h"
#include "swarmcare/report/report.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/services/runtime.h"
#include "swarmcare/simulator/app.h"

namespace swarmcare::cli {

namespace {

// Panel titles: what each setup of paper-setups.md shows.
const std::map<std::string, std::string>& SetupTitles() {
  static const std::map<std::string, std::string> titles{
      {"a", "no obstacles, loop in room 1"},
      {"b", "no obstacles, through the doorway"},
      {"c", "aisle between dining tables"},
      {"d", "low table across the path"},
      {"e", "two low tables, staggered"},
      {"f", "random walk, 3 tables, 1 passer-by"},
      {"g", "random walk, 4 tables, 2 passers-by"},
      {"h", "both rooms, 5 tables, 3 passers-by"}};
  return titles;
}

std::string UtcStamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  return stamp;
}

nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// One setup's run and what was read back from its folder.
struct SetupRun {
  std::string id;
  std::filesystem::path dir;
  bool ran = false;     // its folder holds an evaluated run
  bool completed = false;
  std::string problem;  // why it did not run or complete
  double wall_s = 0.0;
  metrics::RunMetrics metrics;
  metrics::Recording recording;
  world::SceneDescription scene;
  std::filesystem::path plot;
};

// Runs one setup into run.dir; fills ran/completed/problem. Returns false if interrupted.
bool RunSetup(const PaperOptions& o, std::uint32_t domain_id, SetupRun* run, std::ostream& err) {
  const std::string scenario = "built-in:" + run->id;
  if (o.in_process) {
    simulator::SimulationSetup setup = launcher::LoadSetup(scenario, 1);
    if (o.duration_s) setup.duration_s = *o.duration_s;
    setup.mode = simulator::SimulationMode::kLockstep;
    const scenario::SimulationSetup evaluation = simulator::EvaluationScenario(scenario);
    launcher::InProcessOptions in_process_options;
      in_process_options.render_only_perceived_pixels = !o.full_frames;
      launcher::InProcessRun in_process(setup, in_process_options);
    const simulator::RunResult result = in_process.Run();
    in_process.simulator().WriteResults(run->dir, result);
    run->completed = result.outcome == simulator::RunResult::Outcome::kCompleted;
    simulator::WriteEvaluation(in_process.simulator(), run->completed, evaluation, run->dir, false);
    run->ran = true;
    if (!run->completed) run->problem = simulator::OutcomeName(result.outcome);
    return true;
  }
  launcher::ProcessRunOptions p;
  p.scenario = scenario;
  p.mode = "lockstep";
  p.duration_s = o.duration_s;
  p.domain_id = domain_id;
  p.dds_config = o.dds_config;
  p.out_dir = run->dir;
  p.log_level = o.log_level;
  const launcher::ProcessRunResult r = launcher::RunAsProcesses(p, services::StopRequested);
  if (r.exit_code == kRunInterrupted || services::StopRequested()) return false;
  if (r.exit_code != 0) {
    run->problem = r.message.empty() ? "exit " + std::to_string(r.exit_code) : r.message;
    for (const auto& e : r.exits) err << "  " << run->id << " " << e.name << ": " << e.Describe() << "\n";
  }
  run->ran = !r.summary_path.empty();
  run->completed = r.exit_code == 0;
  return true;
}

std::optional<RippleCheck> CheckRipple(const std::vector<SetupRun>& runs) {
  RippleCheck check;
  bool without = false, with = false;
  check.smallest_with_obstacles_m = std::numeric_limits<double>::infinity();
  for (const SetupRun& run : runs) {
    if (!run.ran) continue;
    if (run.id == "a" || run.id == "b") {
      check.worst_without_obstacles_m = std::max(check.worst_without_obstacles_m, run.metrics.WorstRipple());
      without = true;
    } else {
      check.smallest_with_obstacles_m = std::min(check.smallest_with_obstacles_m, run.metrics.WorstRipple());
      with = true;
    }
  }
  if (!without || !with) return std::nullopt;
  check.passed = check.worst_without_obstacles_m <= check.ratio * check.smallest_with_obstacles_m;
  return check;
}

}  // namespace

void AddPaperOptions(CLI::App* app, PaperOptions* o) {
  app->add_option("--out", o->out_dir, "Output folder (default: out/paper-<UTC time>)");
  app->add_option("--setups", o->setups, "Setups to run, comma separated (default: a,b,c,d,e,f,g,h)")
      ->delimiter(',')
      ->check(CLI::IsMember({"a", "b", "c", "d", "e", "f", "g", "h"}));
  app->add_flag("--in-process", o->in_process,
                "Run each setup in this process (lockstep, in-process bus) instead of as separate "
                "processes over DDS");
  app->add_flag("--full-frames", o->full_frames,
                "With --in-process: render every Kinect pixel (default: only those the perception "
                "reads; the runs are the same to the bit)");
  app->add_option("--domain", o->domain_id,
                  "DDS domain id of the first setup; setup i of the list runs on domain + i")
      ->check(CLI::Range(0u, 223u));
  app->add_option("--dds-config", o->dds_config,
                  "Cyclone configuration for every process (default: CYCLONEDDS_URI, else "
                  "deploy/cyclonedds/loopback.xml)");
  app->add_option("--log-level", o->log_level, "Log level of the child processes")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app->add_option("--duration", o->duration_s,
                  "Simulated seconds of every setup (default: each scenario's; a shorter run is "
                  "still measured against the full criteria)")
      ->check(SimulatedSeconds());
  app->footer(
      "Writes <out>/<id>/ (each run), <out>/trajectory-<id>.png, <out>/figure10.png, "
      "<out>/paper.json.\n"
      "Exit status: 0 every setup completed and passed its criteria and the ripple target holds "
      "(ripple of a and b at most half the smallest of c-h); 1 a run failed; 2 bad input; 3 a "
      "setup failed a criterion or the ripple target; 130 interrupted.");
}

int RunPaper(const PaperOptions& o, std::ostream& out, std::ostream& err) {
  std::vector<std::string> ids = o.setups.empty() ? scenario::BuiltInIds() : o.setups;
  {
    std::set<std::string> seen;
    std::vector<std::string> unique;
    for (const std::string& id : ids)
      if (seen.insert(id).second) unique.push_back(id);
    ids = unique;
  }
  const std::filesystem::path out_dir =
      o.out_dir.empty() ? std::filesystem::path("out") / ("paper-" + UtcStamp()) : std::filesystem::path(o.out_dir);
  out << "paper setups " << [&] {
    std::string list;
    for (const std::string& id : ids) list += (list.empty() ? "" : ",") + id;
    return list;
  }() << (o.in_process ? " in this process" : " as separate processes over DDS (lockstep)");
  std::error_code absolute_error;  // e.g. the working directory was deleted
  const std::filesystem::path shown = std::filesystem::absolute(out_dir, absolute_error);
  out << "; output folder " << (absolute_error ? out_dir : shown).string() << "\n";

  std::vector<SetupRun> runs(ids.size());
  services::InstallStopSignals();
  const auto start = std::chrono::steady_clock::now();
  try {
    std::filesystem::create_directories(out_dir);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      SetupRun& run = runs[i];
      run.id = ids[i];
      run.dir = out_dir / run.id;
      std::filesystem::remove_all(run.dir);
      const auto t0 = std::chrono::steady_clock::now();
      try {
        if (!RunSetup(o, o.domain_id + static_cast<std::uint32_t>(i), &run, err)) {
          err << "swarmcare paper: interrupted during setup " << run.id << "\n";
          return kRunInterrupted;
        }
      } catch (const std::exception& e) {
        run.ran = false;
        run.problem = e.what();
      }
      run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (run.ran) {
        try {
          const RunFolder folder = ReadRunFolder(run.dir);
          const TeamResult& team = folder.teams.front();
          run.metrics = team.metrics;
          run.metrics.name = run.id + ": " + folder.setup;
          run.recording = report::ReadRecordingJson(team.recording_json.string());
          run.plot = team.trajectory_png;
          run.scene = launcher::LoadSetup("built-in:" + run.id, 1).scene;
          run.completed = run.completed && folder.outcome == "completed";
          if (folder.outcome != "completed" && run.problem.empty()) run.problem = folder.outcome;
        } catch (const std::exception& e) {
          run.ran = false;
          run.problem = e.what();
        }
      }
      out << "  setup " << run.id << ": "
          << (!run.ran ? "did not run (" + run.problem + ")"
              : !run.completed ? "did not complete (" + run.problem + ")"
              : run.metrics.passed ? std::string("PASS")
                                   : "FAIL (" + run.metrics.FirstFailure() + ")")
          << ", " << std::fixed << std::setprecision(1) << run.wall_s << " s wall clock"
          << std::defaultfloat << "\n";
    }
  } catch (const std::exception& e) {
    err << "swarmcare paper: " << e.what() << "\n";
    return kRunBadInput;
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<metrics::RunMetrics> measured;
  std::vector<report::PanelEntry> panel;
  nlohmann::json setups = nlohmann::json::array();
  bool all_ran = true, all_passed = true;
  for (const SetupRun& run : runs) {
    all_ran = all_ran && run.ran && run.completed;
    all_passed = all_passed && run.ran && run.metrics.passed;
    nlohmann::json entry{{"id", run.id}, {"folder", run.id}, {"ran", run.ran}, {"completed", run.completed},
                         {"problem", run.problem}, {"wall_s", run.wall_s}};
    if (run.ran) {
      measured.push_back(run.metrics);
      const std::string title = "(" + run.id + ") " + SetupTitles().at(run.id) + ": " +
                                (run.metrics.passed ? "pass" : "FAIL");
      panel.push_back({title, &run.recording, &run.scene, &run.metrics});
      const metrics::RunMetrics& m = run.metrics;
      entry.update({{"passed", m.passed},
                    {"first_failure", m.FirstFailure()},
                    {"robot_caused_collisions", m.RobotCausedCollisions()},
                    {"passer_by_contacts", m.PasserByContacts()},
                    {"min_clearance_to_person_m", Number(m.MinClearanceToPerson())},
                    {"min_clearance_to_people_m", Number(m.MinClearanceToPeople())},
                    {"worst_mean_following_error_m", m.WorstMeanFollowingError()},
                    {"max_following_error_m", m.MaxFollowingError()},
                    {"worst_ripple_rms_m", m.WorstRipple()},
                    {"worst_protective_stop_reaction_s", m.WorstProtectiveStopReaction()},
                    {"protective_stop_events", m.protective_stops.size()},
                    {"plot", "trajectory-" + run.id + ".png"}});
    }
    setups.push_back(entry);
  }

  out << "\n" << report::FormatSummaryTable(measured);
  const std::optional<RippleCheck> ripple = CheckRipple(runs);
  if (ripple) {
    out << "ripple target (a, b at most " << ripple->ratio << " x the smallest of c-h): "
        << std::fixed << std::setprecision(3) << ripple->worst_without_obstacles_m << " m vs "
        << ripple->ratio * ripple->smallest_with_obstacles_m << " m: " << (ripple->passed ? "holds" : "MISSED")
        << std::defaultfloat << "\n";
  } else {
    out << "ripple target: not checked (needs a or b and one of c-h)\n";
  }

  nlohmann::json report_json{{"setups", setups}, {"wall_s", total_s}, {"in_process", o.in_process}};
  if (ripple)
    report_json["ripple_target"] = {{"worst_without_obstacles_m", ripple->worst_without_obstacles_m},
                                    {"smallest_with_obstacles_m", ripple->smallest_with_obstacles_m},
                                    {"ratio", ripple->ratio},
                                    {"passed", ripple->passed}};
  report_json["passed"] = all_ran && all_passed && (!ripple || ripple->passed);
  try {
    for (const SetupRun& run : runs)
      if (run.ran)
        std::filesystem::copy_file(run.plot, out_dir / ("trajectory-" + run.id + ".png"),
                                   std::filesystem::copy_options::overwrite_existing);
    if (!panel.empty()) {
      const int columns = panel.size() > 1 ? 2 : 1;
      report::WritePanelPng((out_dir / "figure10.png").string(), panel,
                            "The paper's setups (Figure 10 style), measured in lockstep", columns);
    }
    std::ofstream json_out(out_dir / "paper.json");
    json_out << report::JsonText(report_json) << "\n";
    if (!json_out) throw std::runtime_error((out_dir / "paper.json").string() + ": write failed");
  } catch (const std::exception& e) {
    err << "swarmcare paper: " << e.what() << "\n";
    return kRunFailed;
  }
  const std::string where = std::filesystem::absolute(out_dir).string();
  out << "figure: " << where << "/figure10.png\n"
      << "per-setup plots: " << where << "/trajectory-<id>.png; runs, logs and metrics: " << where
      << "/<id>/\n"
      << "total " << std::fixed << std::setprecision(1) << total_s << " s wall clock" << std::defaultfloat
      << "\n";
  if (!all_ran) return kRunFailed;
  return all_passed && (!ripple || ripple->passed) ? kRunPassed : kRunCriteriaFailed;
}

}  // namespace swarmcare::cli
