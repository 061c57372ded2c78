// The swarmcare-simulator command line (CLI11), in the library so tests can run it in-process.
//
//   swarmcare-simulator [--mode lockstep|realtime] [--duration S] [--seed N] [--teams N]
//       [--robot-config FILE] [--kinect 640x480|320x240] [--domain ID] [--dds-config URI]
//       [--out DIR] [--log-level LEVEL] [--reply-timeout S] [--wait-for-nodes S]
//       [--settle S] [--no-perception] [--scenario FILE|built-in:<a..h>]
//
// Builds setup "a" (BuildSetupA) or the scenario's setup (FromScenario) with the overrides, opens one DDS participant (Cyclone
// configuration: --dds-config > CYCLONEDDS_URI > deploy/cyclonedds/loopback.xml; the options
// --domain, --dds-config, --log-level are services/common runtime.h's), waits for
// the nodes, runs, writes the ground truth, summary.json and each team's evaluation
// (WriteEvaluation; --time-series adds the CSV) to --out, and returns the exit status: 0
// completed (or stopped by SIGINT/SIGTERM; pass/fail is in summary.json), 1 run failed (a node
// did not reply, DDS failure), 2 bad command line or configuration (the message names the field).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "swarmcare/scenario/simulation_setup.h"

namespace swarmcare::simulator {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadConfiguration = 2;

class Simulator;

// The scenario a run is evaluated against (its formation, criteria, metrics options): the file
// or built-in:<id> the run was built from; empty (a run of BuildSetupA) = built-in:a, whose
// team each copy of setup a repeats. Throws config::ConfigError as scenario::LoadScenario.
scenario::SimulationSetup EvaluationScenario(const std::string& path_or_built_in);

// Evaluates every team of a finished (or stopped) run against `scenario` (EvaluateTeam) and
// writes each team's report into dir (report::WriteRunReport: metrics.json, trajectory.png,
// recording.json, time_series.csv if asked; names prefixed "team<id>-" when there are several
// teams), then adds to <dir>/summary.json (written by Simulator::WriteResults before) "passed"
// (every team passed and the run completed) and "teams": [{team_id, name, passed,
// first_failure, metrics_json, trajectory_png, recording_json, time_series_csv}]. Returns
// "passed". Throws std::runtime_error if a file cannot be written.
bool WriteEvaluation(const Simulator& simulator, bool run_completed,
                     const scenario::SimulationSetup& scenario, const std::filesystem::path& dir,
                     bool time_series_csv);

// Installs the SIGINT/SIGTERM handlers of services::InstallStopSignals (process-wide).
int RunSimulatorApp(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace swarmcare::simulator
