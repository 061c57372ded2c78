// `swarmcare stability`: the stability check of section 3.3 (corrected, ERRATA E4-E8) for a robot
// configuration, at one operating point (W, D, ν0), over a grid, or over the whole envelope where
// the analysis applies. Exit codes: 0 stable (no unstable point), 1 unstable, 2 bad input,
// 3 not applicable / neutral (no verdict at the requested point).
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <optional>
#include <string>

namespace swarmcare::cli {

struct StabilityOptions {
  std::string config_path;
  std::optional<double> width_m;     // W
  std::optional<double> wall_ahead_m;  // D
  bool no_wall_ahead = false;
  std::optional<double> speed_mps;   // ν0
  std::vector<double> width_range;   // min max steps
  std::vector<double> speed_range;   // min max steps
  bool json = false;
};

// Adds the subcommand's options to `app`.
void AddStabilityOptions(CLI::App* app, StabilityOptions* options);

// Runs the command; prints to `out` (report) and `err` (problems). Returns the exit code.
int RunStability(const StabilityOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarmcare::cli
