// `swarmcare batch`: Monte-Carlo runs of one scenario over N seeds, in this process (lockstep, the
// same service cores over the in-process bus, no DDS), on a pool of worker threads.
//
// What a seed varies:
// - a family file (ScenarioFamily, e.g. deploy/scenarios/paper/h_family.pbtxt or
//   built-in:h_family): scenario::Instantiate(family, seed) draws the tables, the person's walk and
//   the passers-by, and the run's seed is `seed` (every noise stream);
// - a scenario file (or built-in:<a..h>): the run's seed as `swarmcare run --seed` sets it (every
//   sensor-noise stream; the scenario's walk and social-force seeds are kept).
// Every seed's run is evaluated with simulator::EvaluateTeam against the scenario's criteria; the
// results are put in seed order whatever the thread timing, so the summary depends only on the
// scenario, the seeds and the duration, never on --jobs.
//
// Output: a progress line on stderr (runs done/N, runs per second, simulated seconds per wall
// second, ETA; redrawn with \r on a terminal, a full line every few seconds otherwise), then on
// stdout the batch summary (metrics::Summarize, report::FormatBatchSummary) and, per worst seed,
// the command that replays it as a multi-process run. <out>/batch.json holds the per-run metrics
// and the summary; for a family, <out>/scenarios/<family>-<seed>.pbtxt holds each worst seed's
// concrete scenario, which is what the replay command runs.
// Exit: 0 every run completed and passed its criteria, 1 a run failed its criteria or could not
// run, 2 bad input, 130 interrupted (the runs already finished are summarised).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "swarmcare/launcher/run.h"
#include "swarmcare/metrics/metrics.h"
#include "swarmcare/scenario/family.h"
#include "swarmcare/scenario/scenario.h"

namespace swarmcare::cli {

struct BatchOptions {
  std::string scenario;              // file or built-in:<a..h> / built-in:<f|g|h>_family
  std::uint32_t seeds = 10;          // how many seeds
  std::uint64_t first_seed = 1;      // seeds first_seed .. first_seed + seeds - 1
  std::uint32_t jobs = 0;            // worker threads; 0: std::thread::hardware_concurrency()
  std::optional<double> duration_s;  // override of the scenario's duration
  std::string out_dir;               // default: out/batch-<time>
  int worst = 5;                     // worst seeds listed
  std::string progress = "auto";     // auto (bar on a terminal, else lines) | bar | lines | none
  bool full_frames = false;          // render every Kinect pixel (launcher::InProcessOptions)
};

void AddBatchOptions(CLI::App* app, BatchOptions* options);
int RunBatch(const BatchOptions& options, std::ostream& out, std::ostream& err);

// What the seeds vary: a scenario (noise seeds) or a family (everything). Immutable once loaded,
// so worker threads share one.
class ScenarioSource {
 public:
  // A file holding a ScenarioFamily or a Scenario (told apart by its "# proto-message:" header,
  // else by which of the two it parses as), "built-in:<a..h>" or "built-in:<f|g|h>_family".
  // Throws config::ConfigError (naming file and field) or std::invalid_argument.
  static ScenarioSource Load(const std::string& spec);

  bool is_family() const { return std::holds_alternative<scenario::LoadedFamily>(source_); }
  const std::string& spec() const { return spec_; }
  std::string name() const;  // the family's or the scenario's name
  // The concrete scenario of a seed (a family instantiated; a scenario as loaded). Throws what
  // scenario::Instantiate throws.
  scenario::LoadedScenario ForSeed(std::uint64_t seed) const;

 private:
  std::string spec_;
  std::variant<scenario::LoadedScenario, scenario::LoadedFamily> source_;
};

// One seed's run.
struct SeedRun {
  std::uint64_t seed = 0;
  bool ok = false;           // ran to its end and was evaluated
  std::string error;         // why not (!ok)
  metrics::RunMetrics metrics;  // (ok) without time series
  double simulated_s = 0.0;
  double wall_s = 0.0;       // this run on its worker thread
};

struct BatchProgress {
  std::size_t done = 0;
  std::size_t total = 0;
  double simulated_s = 0.0;   // summed over the finished runs
  double elapsed_wall_s = 0.0;
};

// Runs every seed on `jobs` threads (at least 1, at most one per seed) and returns the runs in
// the order of `seeds`. `on_progress` is called from the calling thread (about four times a
// second and once at the end); `stop_requested` true: no further seed is started (the unstarted
// ones come back with ok = false, error "not run").
std::vector<SeedRun> RunSeeds(const ScenarioSource& source, std::span<const std::uint64_t> seeds,
                              unsigned jobs, std::optional<double> duration_s,
                              const std::function<void(const BatchProgress&)>& on_progress = {},
                              const std::function<bool()>& stop_requested = {},
                              const launcher::InProcessOptions& in_process = {});

// One seed, on the calling thread.
SeedRun RunSeed(const ScenarioSource& source, std::uint64_t seed, std::optional<double> duration_s,
                const launcher::InProcessOptions& in_process = {});

}  // namespace swarmcare::cli
