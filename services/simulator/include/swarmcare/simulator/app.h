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
// the nodes, runs, writes the ground truth and summary.json to --out, and returns the exit
// status: 0 completed (or stopped by SIGINT/SIGTERM), 1 run failed (a node did not reply, DDS
// failure), 2 bad command line or configuration (the message names the field).
#pragma once

#include <ostream>

namespace swarmcare::simulator {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadConfiguration = 2;

// Installs the SIGINT/SIGTERM handlers of services::InstallStopSignals (process-wide).
int RunSimulatorApp(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace swarmcare::simulator
