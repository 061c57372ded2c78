// Running a simulation setup: as separate processes on this machine (the simulator, per robot a
// robot node and a perception service, over DDS), or in one process over the in-process bus with
// the same service cores (tests, the batch runner). Both take the same plan (plan.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarmcare/launcher/plan.h"
#include "swarmcare/launcher/process_group.h"
#include "swarmcare/simulator/simulator.h"

namespace swarmcare::launcher {

// Where the service executables are: $SWARMCARE_BIN_DIR/<name> if set, else the build tree's.
struct Executables {
  std::string simulator, robot_node, perception, supervisor;
  static Executables FromBuild();
};

// Scheduling of a real-time run's children by role, which each child applies to itself at
// start-up (--realtime-priority, --nice: services/common runtime.h). The simulator (the plant
// clock every deadline hangs on) runs SCHED_FIFO above the robot nodes (100 Hz control); the
// perception services (30 Hz frames) and supervisors (10 Hz) stay time-shared but at nice -10,
// ahead of ordinary work (builds) without taking from the real-time budget: with perception at
// SCHED_FIFO too the run's real-time share came to ~1.8 of 2 cores, the kernel's RT throttling
// (sched_rt_runtime_us, 95 % of each core) cut in and every robot missed deadlines (bench/scale).
// With split_cpus (and at least two CPUs the launcher may use) the simulator runs on the last of
// them and the robot nodes on the others (--cpus; perception and supervisors anywhere): real-time
// threads stay on the CPU they last ran on, so unpinned they piled up on one CPU now and then,
// reached the RT throttling limit there and stalled for tens of ms (229 missed deadlines in 60 s
// unpinned, 25 pinned, bench/scale). Without permission (root or CAP_SYS_NICE) a child logs one
// warning and runs at normal priority. 0: leave as is. Lockstep runs have no deadlines and never
// ask for any of it.
// realtime_nice: the nice value of the SCHED_FIFO processes (simulator, nodes). It matters only for
// their Cyclone threads that the DDS configuration runs time-shared (deploy/cyclonedds/loopback.xml:
// discovery, lease checks), which inherit it: at -10 they are not starved behind the perception
// services during discovery.
struct RealtimePriorities {
  int simulator = 30;        // SCHED_FIFO priority
  int robot_node = 20;       // SCHED_FIFO priority
  int perception = 0;        // SCHED_FIFO priority
  int perception_nice = -10;
  int supervisor_nice = -10;
  bool split_cpus = true;
  int realtime_nice = -10;
  // The CPU wake-up latency (us) every SCHED_FIFO child holds while it runs (PM QoS,
  // --cpu-wakeup-latency-us; why and what it costs: services::RequestCpuWakeupLatency, figures in
  // bench/scale/README.md). Unset: no request.
  std::optional<int> cpu_wakeup_latency_us = 0;
  static RealtimePriorities Off() { return {0, 0, 0, 0, 0, false, 0, std::nullopt}; }
};

struct ProcessRunOptions {
  std::string scenario;            // scenario file or built-in:<a..h>; empty: setup a
  std::uint32_t teams = 1;         // without a scenario: copies of setup a
  std::optional<std::string> mode; // lockstep | realtime (default: the scenario's)
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::uint32_t domain_id = 0;
  std::string dds_config;          // passed to every child as CYCLONEDDS_URI (empty: loopback.xml)
  std::filesystem::path out_dir;   // per-child logs, node configurations, ground truth, summary
  std::string log_level = "info";
  std::string kinect = "640x480";
  RealtimePriorities realtime_priorities;  // real-time mode only
  Executables executables = Executables::FromBuild();
  // Signals to send to children during the run, by child name, at wall-clock offsets from the
  // start (fault-injection tests: kill -9 a perception service, SIGSTOP a node, ...).
  struct ScheduledSignal {
    std::string child;
    int signal = 0;
    std::chrono::milliseconds after{0};
  };
  std::vector<ScheduledSignal> signals;
  // Children that may end before the simulator without failing the run (e.g. the one killed).
  std::vector<std::string> may_exit;
  // The team supervisors (plan.h PlanSupervisors): off runs every node on its configured role.
  bool supervisor = true;
  bool standby_supervisor = false;  // a hot standby per team ("supervisor-<team>-standby")
  // Children not started with the others (e.g. a supervisor started late) ...
  std::vector<std::string> deferred;
  // ... and (re)starts by child name at wall-clock offsets: a deferred child's first start, or a
  // restart of one that was killed (add it to may_exit), with the same command line.
  struct ScheduledStart {
    std::string child;
    std::chrono::milliseconds after{0};
  };
  std::vector<ScheduledStart> starts;
  // Called once every child is running.
  std::function<void(ProcessGroup&, const std::map<std::string, pid_t>&)> on_started;
};

struct ProcessRunResult {
  int exit_code = 0;                    // 0: the simulator finished its run
  std::string message;                  // what went wrong (which child died, ...)
  std::vector<ExitInfo> exits;          // every child, in the order they ended
  std::filesystem::path summary_path;   // <out>/summary.json when written
};

// Builds the setup the same way the simulator executable does (simulator/app.cc).
simulator::SimulationSetup LoadSetup(const std::string& scenario, std::uint32_t teams);

// Starts every process, waits for the simulator to finish, stops every child (also when one dies
// early, which is reported, or when stop_requested() becomes true).
ProcessRunResult RunAsProcesses(const ProcessRunOptions& options,
                                const std::function<bool()>& stop_requested = {});

struct InProcessOptions {
  // Each Kinect renders only the pixels its perception service reads (the grid and its
  // neighbours, perception::DepthSectorProcessor::FootprintFor; about 14 % of a 640×480 frame);
  // nothing else sees the frames of an in-process run. Perception outputs, and so the whole run,
  // are the same to the bit as with full frames (tests/integration compares the in-process run
  // with the multi-process one, whose frames are full). false: render every pixel.
  bool render_only_perceived_pixels = true;
};

// The same setup in one process, lockstep, the same service cores over the in-process bus.
class InProcessRun {
 public:
  explicit InProcessRun(const simulator::SimulationSetup& setup, const InProcessOptions& options = {});
  ~InProcessRun();
  simulator::RunResult Run();
  const simulator::Simulator& simulator() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmcare::launcher
