// swarmcare command-line tool; see `swarmcare --help`.
#include <CLI/CLI.hpp>
#include <iostream>

#include "batch_command.h"
#include "paper_command.h"
#include "run_command.h"
#include "stability_command.h"

int main(int argc, char** argv) {
  CLI::App app{"swarmcare: middleware for service-robot teams that escort a walking person"};
  app.require_subcommand(1);
  swarmcare::cli::StabilityOptions stability;
  CLI::App* stability_cmd = app.add_subcommand(
      "stability",
      "Stability of the reference model near walls (paper section 3.3, corrected by ERRATA "
      "E4-E8) for a robot configuration. Without an operating point: the whole envelope "
      "(every W and D in the sensing band, with and without a wall ahead, every speed up to "
      "v_max). Exit: 0 stable, 1 unstable, 2 bad input, 3 not applicable/neutral.");
  swarmcare::cli::AddStabilityOptions(stability_cmd, &stability);
  swarmcare::cli::RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "Run a scenario as separate processes on this machine (simulator, per robot a robot node "
      "and a perception service; DDS on loopback) or, with --in-process, in this process. Stops "
      "every child at the end, on Ctrl-C, or when one dies. Prints the run's metrics against the "
      "scenario's pass criteria. Exit: 0 completed and passed, 1 a process failed, 2 bad input, "
      "3 completed but a pass criterion failed, 130 interrupted.");
  swarmcare::cli::AddRunOptions(run_cmd, &run);
  swarmcare::cli::PaperOptions paper;
  CLI::App* paper_cmd = app.add_subcommand(
      "paper",
      "Run the paper's eight setups a-h, each as separate processes in lockstep (or "
      "--in-process), print one summary table, write the Figure-10-style panel and per-setup "
      "plots to the output folder. Exit: 0 every setup passed, 1 a run failed, 2 bad input, 3 a "
      "setup failed a criterion, 130 interrupted.");
  swarmcare::cli::AddPaperOptions(paper_cmd, &paper);
  swarmcare::cli::BatchOptions batch;
  CLI::App* batch_cmd = app.add_subcommand(
      "batch",
      "Run N seeds of a scenario or scenario family in this process (lockstep, in-process bus, "
      "all cores), show progress on stderr, print summary statistics and the worst seeds with "
      "the command that replays each as a multi-process run, write <out>/batch.json. Exit: 0 "
      "every run passed its criteria, 1 a run failed or could not run, 2 bad input, 130 "
      "interrupted.");
  swarmcare::cli::AddBatchOptions(batch_cmd, &batch);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // The commands report bad input themselves (exit 2); whatever escapes them still ends as a
  // message and exit 2, not an abort.
  try {
    if (stability_cmd->parsed()) return swarmcare::cli::RunStability(stability, std::cout, std::cerr);
    if (run_cmd->parsed()) return swarmcare::cli::RunRun(run, std::cout, std::cerr);
    if (paper_cmd->parsed()) return swarmcare::cli::RunPaper(paper, std::cout, std::cerr);
    if (batch_cmd->parsed()) return swarmcare::cli::RunBatch(batch, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "swarmcare: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
