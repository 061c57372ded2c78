#include "batch_command.h"

#include <google/protobuf/text_format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <ostream>
#include <sstream>
#include <limits>
#include <thread>

#include "cli_checks.h"
#include "swarmcare/config/text_config.h"
#include "swarmcare/launcher/run.h"
#include "swarmcare/metrics/batch.h"
#include "swarmcare/report/report.h"
#include "swarmcare/services/runtime.h"
#include "swarmcare/simulator/evaluation.h"
#include "swarmcare/simulator/from_scenario.h"

namespace swarmcare::cli {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}


// "# proto-message: swarmcare.scenario.ScenarioFamily" (the shipped files' header) or nothing.
std::optional<bool> HeaderSaysFamily(const std::string& text) {
  const std::string key = "proto-message:";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t end = text.find('\n', at);
  const std::string type = text.substr(at + key.size(), end == std::string::npos ? end : end - at - key.size());
  if (type.find("ScenarioFamily") != std::string::npos) return true;
  if (type.find("Scenario") != std::string::npos) return false;
  return std::nullopt;
}

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof text, "%lldh%02lldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%lldm%02llds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%llds", s);
  return text;
}

std::string ProgressText(const BatchProgress& p) {
  const double runs_per_s = p.elapsed_wall_s > 0.0 ? static_cast<double>(p.done) / p.elapsed_wall_s : 0.0;
  const double realtime_factor = p.elapsed_wall_s > 0.0 ? p.simulated_s / p.elapsed_wall_s : 0.0;
  const double eta_s = p.done > 0 ? static_cast<double>(p.total - p.done) * p.elapsed_wall_s /
                                        static_cast<double>(p.done)
                                  : NAN;
  constexpr int kBarWidth = 24;
  const int filled = p.total > 0 ? static_cast<int>(kBarWidth * p.done / p.total) : 0;
  std::ostringstream line;
  line << "[" << std::string(static_cast<std::size_t>(filled), '#')
       << std::string(static_cast<std::size_t>(kBarWidth - filled), '.') << "] " << p.done << "/"
       << p.total << " runs  " << std::fixed << std::setprecision(2) << runs_per_s << " runs/s  "
       << std::setprecision(1) << realtime_factor << "x real time  elapsed "
       << Duration(p.elapsed_wall_s) << "  ETA " << (p.done == p.total ? "0s" : Duration(eta_s));
  return line.str();
}

// Draws the progress on stderr: redrawn in place on a terminal, a full line every 10 s (and at
// the end) otherwise, so CI logs stay readable.
class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& err, bool in_place, bool enabled)
      : err_(err), in_place_(in_place), enabled_(enabled) {}
  void operator()(const BatchProgress& p) {
    if (!enabled_) return;
    const bool final_update = p.done == p.total;
    if (in_place_) {
      err_ << "\r" << ProgressText(p) << "\x1b[K" << (final_update ? "\n" : "") << std::flush;
      return;
    }
    if (final_update || p.elapsed_wall_s - last_line_s_ >= 10.0) {
      if (final_update && printed_final_) return;
      err_ << ProgressText(p) << "\n" << std::flush;
      last_line_s_ = p.elapsed_wall_s;
      printed_final_ = final_update;
    }
  }

 private:
  std::ostream& err_;
  bool in_place_;
  bool enabled_;
  double last_line_s_ = 0.0;
  bool printed_final_ = false;
};

std::string ShellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+./:=@") ==
                        std::string::npos)
    return s;
  std::string quoted = "'";
  for (char c : s) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// The concrete scenario of a family seed as a file `swarmcare run --scenario` loads: the robot
// configuration named by its absolute path, doubles printed so they parse back to the same bits.
std::filesystem::path WriteConcreteScenario(const scenario::LoadedScenario& concrete,
                                            const std::filesystem::path& dir) {
  scenario::Scenario message = concrete.scenario;
  message.mutable_team()->set_robot_config(std::filesystem::absolute(concrete.robot_config_path).string());
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  if (!printer.PrintToString(message, &text)) throw std::runtime_error("cannot print scenario " + message.name());
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (message.name() + ".pbtxt");
  std::ofstream out(path);
  out << "# proto-file: swarmcare/scenario/scenario.proto\n"
      << "# proto-message: swarmcare.scenario.Scenario\n"
      << "# written by swarmcare batch: one seed of a family, to replay it\n"
      << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return std::filesystem::absolute(path);
}

}  // namespace

// ---- ScenarioSource -----------------------------------------------------------------------------

ScenarioSource ScenarioSource::Load(const std::string& spec) {
  ScenarioSource source;
  source.spec_ = spec;
  const std::string prefix = "built-in:";
  if (spec.rfind(prefix, 0) == 0) {
    const std::string id = spec.substr(prefix.size());
    const std::string family_suffix = "_family";
    if (id.size() > family_suffix.size() &&
        id.compare(id.size() - family_suffix.size(), family_suffix.size(), family_suffix) == 0) {
      source.source_ = scenario::BuiltInFamily(id.substr(0, id.size() - family_suffix.size()));
    } else {
      source.source_ = scenario::BuiltIn(id);
    }
    return source;
  }
  const std::string text = config::ReadTextFile(spec);
  const std::string base_dir = std::filesystem::path(spec).parent_path().string();
  const std::optional<bool> family = HeaderSaysFamily(text);
  if (family.has_value()) {
    if (*family) source.source_ = scenario::ParseFamily(text, spec, base_dir);
    else source.source_ = scenario::ParseScenario(text, spec, base_dir);
    return source;
  }
  try {
    source.source_ = scenario::ParseScenario(text, spec, base_dir);
  } catch (const config::ConfigError& as_scenario) {
    try {
      source.source_ = scenario::ParseFamily(text, spec, base_dir);
    } catch (const config::ConfigError& as_family) {
      std::vector<std::string> problems{spec + ": neither a Scenario nor a ScenarioFamily"};
      for (const std::string& p : as_scenario.problems()) problems.push_back("as a Scenario: " + p);
      for (const std::string& p : as_family.problems()) problems.push_back("as a ScenarioFamily: " + p);
      throw config::ConfigError(problems);
    }
  }
  return source;
}

std::string ScenarioSource::name() const {
  if (const auto* family = std::get_if<scenario::LoadedFamily>(&source_)) return family->family.name();
  return std::get<scenario::LoadedScenario>(source_).scenario.name();
}

scenario::LoadedScenario ScenarioSource::ForSeed(std::uint64_t seed) const {
  if (const auto* family = std::get_if<scenario::LoadedFamily>(&source_))
    return scenario::Instantiate(*family, seed);
  return std::get<scenario::LoadedScenario>(source_);
}

// ---- running ------------------------------------------------------------------------------------

SeedRun RunSeed(const ScenarioSource& source, std::uint64_t seed, std::optional<double> duration_s,
                const launcher::InProcessOptions& in_process_options) {
  SeedRun run;
  run.seed = seed;
  const Clock::time_point start = Clock::now();
  try {
    const scenario::LoadedScenario concrete = source.ForSeed(seed);
    // As `swarmcare run --scenario <file> --seed <seed> [--duration <d>]` builds it.
    simulator::SimulationSetup setup = simulator::FromScenario(concrete);
    setup.seed = seed;
    if (duration_s) setup.duration_s = *duration_s;
    setup.mode = simulator::SimulationMode::kLockstep;
    launcher::InProcessRun in_process(setup, in_process_options);
    const simulator::RunResult result = in_process.Run();
    run.simulated_s = result.simulated_s;
    if (result.outcome != simulator::RunResult::Outcome::kCompleted) {
      run.error = std::string(simulator::OutcomeName(result.outcome)) + ": " + result.message;
    } else {
      simulator::EvaluationOptions evaluation;
      evaluation.keep_time_series = false;
      run.metrics = simulator::EvaluateTeam(in_process.simulator(), 0, concrete, evaluation);
      run.ok = true;
    }
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  run.wall_s = SecondsSince(start);
  return run;
}

std::vector<SeedRun> RunSeeds(const ScenarioSource& source, std::span<const std::uint64_t> seeds,
                              unsigned jobs, std::optional<double> duration_s,
                              const std::function<void(const BatchProgress&)>& on_progress,
                              const std::function<bool()>& stop_requested,
                              const launcher::InProcessOptions& in_process) {
  std::vector<SeedRun> runs(seeds.size());
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    runs[i].seed = seeds[i];
    runs[i].error = "not run";
  }
  const unsigned workers = std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(seeds.size())));
  std::atomic<std::size_t> next{0};
  std::mutex mutex;  // guards done, simulated_s, runs[i] hand-over
  std::condition_variable changed;
  std::size_t done = 0;
  double simulated_s = 0.0;
  const Clock::time_point start = Clock::now();

  auto work = [&] {
    for (;;) {
      if (stop_requested && stop_requested()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= seeds.size()) return;
      SeedRun run = RunSeed(source, seeds[i], duration_s, in_process);
      std::lock_guard<std::mutex> lock(mutex);
      simulated_s += run.simulated_s;
      runs[i] = std::move(run);
      ++done;
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(workers);
  for (unsigned w = 0; w < workers; ++w) threads.emplace_back(work);

  {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      const bool finished = done == seeds.size();
      if (on_progress) on_progress({done, seeds.size(), simulated_s, SecondsSince(start)});
      if (finished) break;
      changed.wait_for(lock, std::chrono::milliseconds(250));
      // After a stop, the unstarted seeds never finish: leave once the started ones have.
      if (stop_requested && stop_requested() && done >= std::min(next.load(), seeds.size())) break;
    }
  }
  for (std::thread& t : threads) t.join();
  return runs;
}

// ---- the command --------------------------------------------------------------------------------

void AddBatchOptions(CLI::App* app, BatchOptions* o) {
  app->add_option("--scenario", o->scenario,
                  "Scenario or family file (.pbtxt), built-in:<a..h> or built-in:<f|g|h>_family")
      ->required();
  app->add_option("--seeds", o->seeds, "Number of seeds")->check(CLI::Range(1u, 1000000u))->capture_default_str();
  app->add_option("--first-seed", o->first_seed, "First seed (seeds first .. first + N - 1)")
      ->check(CLI::NonNegativeNumber)  // else "-5" wraps round to 2^64 - 5
      ->capture_default_str();
  app->add_option("--jobs,-j", o->jobs, "Worker threads (default: the number of cores)")
      ->check(CLI::Range(1u, 1024u));
  app->add_option("--duration", o->duration_s, "Simulated seconds per run (default: the scenario's)")
      ->check(SimulatedSeconds());
  app->add_option("--out", o->out_dir, "Output folder for batch.json (default: out/batch-<time>)");
  app->add_option("--worst", o->worst, "How many worst seeds to list")->check(CLI::Range(0, 1000))->capture_default_str();
  app->add_option("--progress", o->progress, "Progress on stderr: auto (a bar on a terminal, else a line every 10 s), bar, lines, none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}))
      ->capture_default_str();
  app->add_flag("--full-frames", o->full_frames,
                "Render every Kinect pixel (default: only those the perception reads; the results are the same)");
}

int RunBatch(const BatchOptions& o, std::ostream& out, std::ostream& err) {
  std::filesystem::path out_dir = o.out_dir;
  if (out_dir.empty()) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm local{};
    localtime_r(&now, &local);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
    out_dir = std::filesystem::path("out") / (std::string("batch-") + stamp);
  }
  std::optional<ScenarioSource> source;
  try {
    source = ScenarioSource::Load(o.scenario);
    if (!source->is_family()) simulator::FromScenario(source->ForSeed(o.first_seed));  // bad tick etc.
  } catch (const std::exception& e) {
    err << "swarmcare batch: " << e.what() << "\n";
    return 2;
  }
  if (o.seeds > 0 && o.first_seed > std::numeric_limits<std::uint64_t>::max() - (o.seeds - 1)) {
    err << "swarmcare batch: --first-seed " << o.first_seed << " with --seeds " << o.seeds
        << " goes past the largest seed, " << std::numeric_limits<std::uint64_t>::max() << "\n";
    return 2;
  }
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < o.seeds; ++i) seeds.push_back(o.first_seed + i);
  const unsigned jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());

  const bool terminal = isatty(STDERR_FILENO) == 1;
  const bool in_place = o.progress == "bar" || (o.progress == "auto" && terminal);
  ProgressPrinter progress(err, in_place, o.progress != "none");
  services::InstallStopSignals();
  const Clock::time_point start = Clock::now();
  launcher::InProcessOptions in_process;
  in_process.render_only_perceived_pixels = !o.full_frames;
  const std::vector<SeedRun> runs = RunSeeds(*source, seeds, jobs, o.duration_s, std::ref(progress),
                                             services::StopRequested, in_process);
  const double wall_s = SecondsSince(start);
  const bool interrupted = services::StopRequested();

  // Summary over the runs that completed, in seed order.
  std::vector<std::uint64_t> ok_seeds;
  std::vector<metrics::RunMetrics> ok_metrics;
  std::vector<const SeedRun*> broken;
  double simulated_s = 0.0;
  double busy_wall_s = 0.0;
  for (const SeedRun& r : runs) {
    simulated_s += r.simulated_s;
    busy_wall_s += r.wall_s;
    if (r.ok) {
      ok_seeds.push_back(r.seed);
      ok_metrics.push_back(r.metrics);
    } else if (!(interrupted && r.error == "not run")) {
      broken.push_back(&r);
    }
  }

  nlohmann::json json;
  json["scenario"] = o.scenario;
  json["name"] = source->name();
  json["family"] = source->is_family();
  json["seeds"] = seeds;
  json["duration_override_s"] = o.duration_s ? nlohmann::json(*o.duration_s) : nlohmann::json(nullptr);
  json["runs"] = nlohmann::json::array();
  for (const SeedRun& r : runs) {
    nlohmann::json entry{{"seed", r.seed}, {"ok", r.ok}};
    if (r.ok) entry["metrics"] = report::ToJson(r.metrics);
    else entry["error"] = r.error;
    json["runs"].push_back(std::move(entry));
  }
  // Wall-clock figures only here: everything else is the same for every --jobs.
  json["timing"] = {{"jobs", jobs},
                    {"wall_s", wall_s},
                    {"simulated_s", simulated_s},
                    {"simulated_s_per_wall_s", wall_s > 0.0 ? simulated_s / wall_s : 0.0},
                    {"simulated_s_per_busy_thread_s", busy_wall_s > 0.0 ? simulated_s / busy_wall_s : 0.0}};

  metrics::BatchSummary summary;
  if (!ok_metrics.empty()) {
    summary = metrics::Summarize(ok_seeds, ok_metrics, o.worst);
    json["summary"] = report::ToJson(summary);
    out << report::FormatBatchSummary(source->name(), summary);
  } else {
    json["summary"] = nullptr;
    out << source->name() << ": no run completed\n";
  }
  for (const SeedRun* r : broken) out << "  seed " << r->seed << " did not run: " << r->error << "\n";

  try {
    std::filesystem::create_directories(out_dir);
    // Replay commands for the worst seeds (and the broken ones), as multi-process runs.
    std::vector<std::uint64_t> replay;
    for (const metrics::WorstSeed& w : summary.worst_seeds) replay.push_back(w.seed);
    for (const SeedRun* r : broken) replay.push_back(r->seed);
    if (!replay.empty()) out << "replay a seed as a multi-process run:\n";
    nlohmann::json replays = nlohmann::json::array();
    for (std::uint64_t seed : replay) {
      std::string file = o.scenario;
      if (source->is_family()) {
        try {
          file = WriteConcreteScenario(source->ForSeed(seed), out_dir / "scenarios").string();
        } catch (const std::exception& e) {
          out << "  seed " << seed << ": no scenario to replay (" << e.what() << ")\n";
          continue;
        }
      }
      std::string command = "swarmcare run --scenario " + ShellQuote(file) + " --seed " + std::to_string(seed);
      if (o.duration_s) {
        std::ostringstream d;
        d << std::setprecision(17) << *o.duration_s;
        command += " --duration " + d.str();
      }
      out << "  " << command << "\n";
      replays.push_back({{"seed", seed}, {"command", command}});
    }
    json["replay"] = replays;
    const std::filesystem::path json_path = out_dir / "batch.json";
    std::ofstream file(json_path);
    file << report::JsonText(json) << "\n";
    if (!file) throw std::runtime_error("cannot write " + json_path.string());
    out << "per-run metrics and summary in " << json_path.string() << "\n";
  } catch (const std::exception& e) {
    err << "swarmcare batch: " << e.what() << "\n";
    return 2;
  }
  err << "swarmcare batch: " << runs.size() << " runs, " << std::fixed << std::setprecision(1)
      << simulated_s << " s simulated in " << wall_s << " s wall on " << jobs << " threads = "
      << (wall_s > 0.0 ? simulated_s / wall_s : 0.0) << "x real time\n" << std::defaultfloat;
  if (interrupted) return 130;
  const bool all_passed = broken.empty() && ok_metrics.size() == runs.size() &&
                          summary.passed_runs == static_cast<int>(runs.size());
  return all_passed ? 0 : 1;
}

}  // namespace swarmcare::cli
