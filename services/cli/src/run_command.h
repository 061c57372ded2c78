// `swarmcare run`: runs a scenario as separate processes on this machine (the simulator, per robot
// a robot node and a perception service, over DDS on loopback by default) or in one process
// (--in-process, lockstep, the same service cores over the in-process bus). Waits for the run,
// stops every child (also on Ctrl-C, or when one dies, which it reports), prints the result: the
// simulator's summary and, per team, the metrics table (report::FormatRunTable) of the run
// measured against the scenario's pass criteria (simulator::WriteEvaluation).
// Exit: 0 the run completed and every pass criterion holds, 1 a process failed (or the run did not
// complete), 2 bad input, 3 the run completed but a pass criterion failed, 130 interrupted.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "swarmcare/metrics/metrics.h"

namespace swarmcare::cli {

inline constexpr int kRunPassed = 0;
inline constexpr int kRunFailed = 1;          // a process failed, or the run did not complete
inline constexpr int kRunBadInput = 2;
inline constexpr int kRunCriteriaFailed = 3;  // completed, but a pass criterion failed
inline constexpr int kRunInterrupted = 130;

// One team's evaluation as the simulator wrote it into a run folder (summary.json "teams").
struct TeamResult {
  std::uint32_t team_id = 0;
  metrics::RunMetrics metrics;                 // from its metrics.json
  std::filesystem::path recording_json;        // absolute paths
  std::filesystem::path trajectory_png;
};

// A run folder: the simulator's outcome and every team's result.
struct RunFolder {
  std::string setup;
  std::string outcome;           // "completed", "stopped", "reply_timeout"
  bool passed = false;           // completed and every team passed
  std::vector<TeamResult> teams;
};

// Reads <dir>/summary.json and each team's metrics.json. Throws std::runtime_error naming the
// file when one is missing or malformed (e.g. a simulator without the evaluation).
RunFolder ReadRunFolder(const std::filesystem::path& dir);

struct RunOptions {
  std::string scenario;
  std::uint32_t teams = 1;
  std::string mode;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::uint32_t domain_id = 0;
  std::string dds_config;
  std::string out_dir;
  std::string log_level = "warn";
  std::string kinect = "640x480";
  bool in_process = false;
  bool full_frames = false;  // with in_process: render every Kinect pixel (launcher::InProcessOptions)
  bool no_realtime_priority = false;  // real-time runs: children at normal scheduling
  bool time_series = false;           // also write each team's time_series.csv
};

void AddRunOptions(CLI::App* app, RunOptions* options);
int RunRun(const RunOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarmcare::cli
