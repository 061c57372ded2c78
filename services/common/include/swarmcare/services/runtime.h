// The plumbing every service's main shares: the common command-line options (DDS domain and
// configuration, log level), spdlog set-up, SIGINT/SIGTERM handling, creating the process's one
// DDS participant, and rate-limited logging of dropped inputs.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarmcare/transport/dds_bus.h"

namespace swarmcare::services {

struct CommonOptions {
  std::uint32_t domain_id = 0;
  std::string dds_config;  // empty: CYCLONEDDS_URI, else deploy/cyclonedds/loopback.xml
  std::string log_level = "info";
  // --realtime-priority: SCHED_FIFO priority (1-99) the process asks for before it creates its
  // DDS participant (whose threads inherit it); 0: normal scheduling. See ApplySchedulingOptions.
  int realtime_priority = 0;
  // --nice: nice value (-20..19) for every thread, for time-shared services that should run ahead
  // of ordinary work (negative values need the same permission); 0: leave as is.
  int nice = 0;
  // --cpus: the CPUs (a list like "1" or "0-2,4") every thread may run on; empty: any.
  std::string cpus;
  // --cpu-wakeup-latency-us: the longest wake-up latency (us) the CPUs' idle states may have while
  // the process runs (PM QoS, RequestCpuWakeupLatency); unset: no request.
  std::optional<int> cpu_wakeup_latency_us;
};

void AddCommonOptions(CLI::App* app, CommonOptions* options);

// Sets the spdlog level and pattern (with the process name). Throws CLI::ValidationError-like
// std::invalid_argument on an unknown level.
void SetUpLogging(const std::string& process_name, const std::string& level);

// Installs SIGINT/SIGTERM handlers that set the flag returned by StopRequested().
void InstallStopSignals();
bool StopRequested();

// What asking for real-time scheduling gave.
struct RealtimePriorityResult {
  bool applied = false;      // every thread of the process now runs SCHED_FIFO at the priority
  int error = 0;             // errno otherwise (EPERM: neither root, CAP_SYS_NICE nor RLIMIT_RTPRIO)
  std::size_t threads = 0;   // threads set
};

// Puts every thread of the calling process on SCHED_FIFO at `priority` (1-99; threads created
// later inherit it). 0 does nothing and reports neither success nor error. Never throws.
RealtimePriorityResult ApplyRealtimePriority(int priority);

// Sets the nice value of every thread of the calling process (threads created later inherit it).
// 0 does nothing. Never throws; `applied` / `error` as for ApplyRealtimePriority (EACCES or EPERM
// without permission for a negative value).
RealtimePriorityResult ApplyNice(int nice);

// The CPU numbers of a list like "1", "0-2,4"; nothing if it is not one (or names none).
std::optional<std::vector<int>> ParseCpuList(const std::string& list);

// Restricts every thread of the calling process (and those created later) to `cpus`. Never
// throws; `applied` / `error` as for ApplyRealtimePriority (EINVAL: none of them usable).
RealtimePriorityResult ApplyCpuAffinity(const std::vector<int>& cpus);

// Asks the kernel (PM QoS, /dev/cpu_dma_latency) to keep every CPU's wake-up latency at or below
// `microseconds` for the rest of the process's life: the request holds while the process keeps the
// device open, and the kernel drops it when the process exits. 0 keeps idle CPUs polling instead of
// halting, so a timer or an arriving sample wakes a real-time thread at once; in a VM a halted vCPU
// is woken by the hypervisor, 1-2 ms late at times (bench/scale: real-time runs missed about four
// times as many deadlines without it). Costs: idle CPUs spin instead of sleeping. Calling it again
// replaces the value. Never throws; `applied` / `error` as for ApplyRealtimePriority (EACCES
// without root).
RealtimePriorityResult RequestCpuWakeupLatency(int microseconds);

// Applies options.realtime_priority, options.nice, options.cpus and options.cpu_wakeup_latency_us
// (those set) and logs the outcome: one info
// line each, or, without permission, one warning each and the process continues at normal
// priority (never fails a service). Returns whether everything asked for was applied.
bool ApplySchedulingOptions(const CommonOptions& options);

// The process's DDS participant, on the chosen configuration (logged). Applies the scheduling
// options first (ApplySchedulingOptions), so that the participant's threads (receive, timed
// events) inherit the service's priority.
std::unique_ptr<transport::DdsBus> CreateDdsBus(const CommonOptions& options,
                                                const std::string& participant_name);

// CLOCK_REALTIME in ns: the stamp clock of real-time mode (comparable across processes of a host).
std::int64_t RealtimeNowNs();

// Logs at most one message per key per period, with the number suppressed since.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::milliseconds period = std::chrono::seconds(1));
  void Warn(const std::string& key, const std::string& message);

 private:
  struct Entry {
    std::chrono::steady_clock::time_point last{};
    std::uint64_t suppressed = 0;
  };
  std::chrono::milliseconds period_;
  std::map<std::string, Entry> entries_;
};

}  // namespace swarmcare::services
