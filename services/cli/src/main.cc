// swarmcare command-line tool; see `swarmcare --help`.
#include <CLI/CLI.hpp>
#include <iostream>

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (stability_cmd->parsed()) return swarmcare::cli::RunStability(stability, std::cout, std::cerr);
  return 2;
}
