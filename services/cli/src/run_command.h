// `swarmcare run`: runs a scenario as separate processes on this machine (the simulator, per robot
// a robot node and a perception service, over DDS on loopback by default) or in one process
// (--in-process, lockstep, the same service cores over the in-process bus). Waits for the run,
// stops every child (also on Ctrl-C, or when one dies, which it reports), prints the result.
// Exit: 0 the run completed, 1 a process failed, 2 bad input, 130 interrupted.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <optional>
#include <string>

namespace swarmcare::cli {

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
  bool no_realtime_priority = false;  // real-time runs: children at normal scheduling
};

void AddRunOptions(CLI::App* app, RunOptions* options);
int RunRun(const RunOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarmcare::cli
