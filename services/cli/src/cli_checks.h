// Command-line checks shared by the subcommands (CLI11 validators).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace swarmcare::cli {

// Simulated seconds: finite, at least one 10 ms tick (shorter runs simulate nothing and would pass
// every criterion), at most the simulator's 1e6 s. CLI::PositiveNumber lets NaN through.
inline CLI::Validator SimulatedSeconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !(value >= 0.01 && value <= 1e6))
          return "must be a number of seconds in [0.01, 1e6] (one 10 ms tick at least)";
        return {};
      },
      "SECONDS");
}

}  // namespace swarmcare::cli
