#include "swarmcare/services/runtime.h"

#include <dirent.h>
#include <fcntl.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <stdexcept>
#include <algorithm>
#include <vector>

#include "swarmcare/transport/cyclone_config.h"

namespace swarmcare::services {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }
}  // namespace

void AddCommonOptions(CLI::App* app, CommonOptions* o) {
  app->add_option("--domain", o->domain_id, "DDS domain id (0-230)")->check(CLI::Range(0, 230));
  app->add_option("--dds-config", o->dds_config,
                  "Cyclone DDS configuration (file path, file:// URI or XML); default: "
                  "CYCLONEDDS_URI, else deploy/cyclonedds/loopback.xml (loopback only)");
  app->add_option("--log-level", o->log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app->add_option("--realtime-priority", o->realtime_priority,
                  "SCHED_FIFO priority 1-99 for this process (0: normal scheduling); needs root or "
                  "CAP_SYS_NICE, else a warning and normal priority")
      ->check(CLI::Range(0, 99));
  app->add_option("--nice", o->nice,
                  "Nice value -20..19 for this process (0: unchanged); negative values need root or "
                  "CAP_SYS_NICE, else a warning and normal priority")
      ->check(CLI::Range(-20, 19));
  app->add_option("--cpu-wakeup-latency-us", o->cpu_wakeup_latency_us,
                  "Hold the CPUs' wake-up latency at or below this many microseconds while this "
                  "process runs (PM QoS, /dev/cpu_dma_latency; 0: idle CPUs poll instead of "
                  "halting); needs root, else a warning (default: no request)")
      ->check(CLI::Range(0, 1000000));
  app->add_option("--cpus", o->cpus, "CPUs this process may run on, e.g. 1 or 0-2,4 (default: any)")
      ->check([](const std::string& list) {
        return ParseCpuList(list) ? std::string() : "not a CPU list: " + list;
      });
}

std::optional<std::vector<int>> ParseCpuList(const std::string& list) {
  std::vector<int> cpus;
  std::size_t at = 0;
  while (at < list.size()) {
    const std::size_t end = std::min(list.find(',', at), list.size());
    const std::string item = list.substr(at, end - at);
    const std::size_t dash = item.find('-');
    try {
      std::size_t used = 0;
      const int first = std::stoi(item.substr(0, dash), &used);
      if (used != (dash == std::string::npos ? item.size() : dash)) return std::nullopt;
      int last = first;
      if (dash != std::string::npos) {
        last = std::stoi(item.substr(dash + 1), &used);
        if (used != item.size() - dash - 1) return std::nullopt;
      }
      if (first < 0 || last < first || last >= CPU_SETSIZE) return std::nullopt;
      for (int cpu = first; cpu <= last; ++cpu) cpus.push_back(cpu);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    at = end + 1;
  }
  if (cpus.empty()) return std::nullopt;
  return cpus;
}

namespace {

// Linux schedules threads, not processes: `set` runs for every thread that exists now (usually
// only main), from /proc/self/task; threads created later inherit the creator's setting.
RealtimePriorityResult ForEveryThread(const std::function<int(pid_t)>& set) {
  RealtimePriorityResult result;
  std::vector<pid_t> threads;
  if (DIR* dir = opendir("/proc/self/task")) {
    while (const dirent* entry = readdir(dir)) {
      if (entry->d_name[0] != '.') threads.push_back(static_cast<pid_t>(std::atol(entry->d_name)));
    }
    closedir(dir);
  }
  if (threads.empty()) threads.push_back(0);  // no /proc: the calling thread
  for (const pid_t tid : threads) {
    if (set(tid) != 0) {
      if (errno == ESRCH) continue;  // the thread ended meanwhile
      result.error = errno;
      return result;
    }
    ++result.threads;
  }
  result.applied = true;
  return result;
}

}  // namespace

RealtimePriorityResult ApplyRealtimePriority(int priority) {
  if (priority == 0) return {};
  sched_param param{};
  param.sched_priority = priority;
  return ForEveryThread([&](pid_t tid) { return sched_setscheduler(tid, SCHED_FIFO, &param); });
}

RealtimePriorityResult ApplyNice(int nice) {
  if (nice == 0) return {};
  return ForEveryThread(
      [&](pid_t tid) { return setpriority(PRIO_PROCESS, static_cast<id_t>(tid), nice); });
}

RealtimePriorityResult ApplyCpuAffinity(const std::vector<int>& cpus) {
  if (cpus.empty()) return {};
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int cpu : cpus) CPU_SET(cpu, &set);
  return ForEveryThread([&](pid_t tid) { return sched_setaffinity(tid, sizeof set, &set); });
}

RealtimePriorityResult RequestCpuWakeupLatency(int microseconds) {
  // Held open on purpose until the process exits: closing it would drop the request.
  static int held = -1;
  if (held < 0) held = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (held < 0) return {false, errno, 0};
  const std::int32_t value = microseconds;
  if (write(held, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) return {false, errno, 0};
  return {true, 0, 0};
}

bool ApplySchedulingOptions(const CommonOptions& o) {
  bool all_applied = true;
  if (!o.cpus.empty()) {
    const auto cpus = ParseCpuList(o.cpus);
    const RealtimePriorityResult affinity = cpus ? ApplyCpuAffinity(*cpus) : RealtimePriorityResult{false, EINVAL, 0};
    if (affinity.applied) {
      spdlog::info("scheduling: CPUs {}", o.cpus);
    } else {
      all_applied = false;
      spdlog::warn("cannot restrict to CPUs {}: {}; continuing on any CPU", o.cpus, std::strerror(affinity.error));
    }
  }
  const RealtimePriorityResult realtime = ApplyRealtimePriority(o.realtime_priority);
  if (realtime.applied) {
    spdlog::info("real-time scheduling: SCHED_FIFO priority {}", o.realtime_priority);
  } else if (realtime.error != 0) {
    all_applied = false;
    spdlog::warn("cannot use real-time scheduling (SCHED_FIFO priority {}): {}{}; continuing at "
                 "normal priority",
                 o.realtime_priority, std::strerror(realtime.error),
                 realtime.error == EPERM ? " (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO)" : "");
  }
  const RealtimePriorityResult nice = ApplyNice(o.nice);
  if (nice.applied) {
    spdlog::info("scheduling: nice {}", o.nice);
  } else if (nice.error != 0) {
    all_applied = false;
    spdlog::warn("cannot set nice {}: {}{}; continuing at normal priority", o.nice,
                 std::strerror(nice.error),
                 nice.error == EPERM || nice.error == EACCES ? " (needs root or CAP_SYS_NICE)" : "");
  }
  if (o.cpu_wakeup_latency_us) {
    const RealtimePriorityResult latency = RequestCpuWakeupLatency(*o.cpu_wakeup_latency_us);
    if (latency.applied) {
      spdlog::info("CPU wake-up latency held at <= {} us while this process runs (PM QoS)", *o.cpu_wakeup_latency_us);
    } else {
      all_applied = false;
      spdlog::warn("cannot request a CPU wake-up latency of {} us (/dev/cpu_dma_latency): {}{}; idle CPUs may "
                   "wake late", *o.cpu_wakeup_latency_us, std::strerror(latency.error),
                   latency.error == EACCES || latency.error == EPERM ? " (needs root)" : "");
    }
  }
  return all_applied;
}

void SetUpLogging(const std::string& process_name, const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off")
    throw std::invalid_argument("unknown log level '" + level + "'");
  spdlog::set_level(parsed);
  spdlog::set_pattern("[%H:%M:%S.%e] [" + process_name + "] [%^%l%$] %v");
}

void InstallStopSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

bool StopRequested() { return g_stop.load(); }

std::unique_ptr<transport::DdsBus> CreateDdsBus(const CommonOptions& o, const std::string& name) {
  ApplySchedulingOptions(o);
  const transport::CycloneConfigChoice choice = transport::SelectCycloneConfig(
      o.dds_config.empty() ? std::nullopt : std::optional<std::string>(o.dds_config));
  spdlog::info("DDS domain {}, configuration {}", o.domain_id, choice.Describe());
  transport::DdsBusOptions options;
  options.domain_id = o.domain_id;
  options.cyclone_config = choice.config;
  options.participant_name = name;
  return std::make_unique<transport::DdsBus>(options);
}

std::int64_t RealtimeNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

RateLimitedLog::RateLimitedLog(std::chrono::milliseconds period) : period_(period) {}

void RateLimitedLog::Warn(const std::string& key, const std::string& message) {
  Entry& e = entries_[key];
  const auto now = std::chrono::steady_clock::now();
  if (now - e.last < period_) {
    ++e.suppressed;
    return;
  }
  if (e.suppressed > 0)
    spdlog::warn("{} ({} more like it in the last {} ms)", message, e.suppressed, period_.count());
  else
    spdlog::warn("{}", message);
  e.last = now;
  e.suppressed = 0;
}

}  // namespace swarmcare::services
