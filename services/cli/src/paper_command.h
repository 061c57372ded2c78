// `swarmcare paper`: the paper's eight setups (../shared/paper-setups.md, deploy/scenarios/paper
// a … h) run one after the other, each as separate processes over DDS in lockstep
// (launcher::RunAsProcesses, setup i of the list on domain --domain + i) or, with --in-process,
// in this process. Each run is measured by the simulator against its scenario's pass criteria
// (simulator::WriteEvaluation). Prints one summary table (report::FormatSummaryTable) and the
// cross-setup quality targets of issue 6, and writes to the output folder:
//   <id>/                 each run's folder (ground truth, summary.json, metrics.json,
//                         trajectory.png, recording.json, logs/, config/)
//   trajectory-<id>.png   each setup's trajectory plot
//   figure10.png          the Figure-10-style panel of every setup run (report::RenderPanel)
//   paper.json            every setup's verdict and figures, the quality targets
// Exit: 0 every setup completed and passed and the ripple target holds, 1 a run failed (a process
// died, a run did not complete), 2 bad input, 3 a setup failed a pass criterion or the ripple
// target, 130 interrupted.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace swarmcare::cli {

struct PaperOptions {
  std::string out_dir;               // default: out/paper-<UTC time>
  std::vector<std::string> setups;   // default: a … h
  bool in_process = false;
  bool full_frames = false;  // with in_process: render every Kinect pixel (launcher::InProcessOptions)
  std::uint32_t domain_id = 0;       // multi-process: setup i of the list runs on domain_id + i
  std::string dds_config;
  std::string log_level = "warn";
  std::optional<double> duration_s;  // override every scenario's duration (quick looks)
};

void AddPaperOptions(CLI::App* app, PaperOptions* options);
int RunPaper(const PaperOptions& options, std::ostream& out, std::ostream& err);

// The ripple target of issue 6 ("no ripples without obstacles"): the worst robot ripple of each
// of a and b at most `ratio` times the smallest worst-robot ripple of c … h. Only the setups
// given take part; without a or b, or without any of c … h, it is not checked (nullopt).
struct RippleCheck {
  double worst_without_obstacles_m = 0.0;  // max over a, b
  double smallest_with_obstacles_m = 0.0;  // min over c … h
  double ratio = 0.5;
  bool passed = false;
};

}  // namespace swarmcare::cli
