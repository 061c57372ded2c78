// Scale run (issue 4, "Speed: scale"): 8 teams x 2 robots in real time as separate processes on
// this machine — 16 robot nodes, 16 perception services (Kinect 320x240), one simulator, exactly
// what `swarmcare run --teams 8 --mode realtime --kinect 320x240 --duration 60` starts (through
// the same launcher::RunAsProcesses) — watched by a monitoring DDS participant in this process.
//
// Missed control deadline (the definition this benchmark measures; RobotStatus has the field but
// the node does not count it): the node runs a control step per 100 Hz encoder sample and
// stamps each WheelCommand with the step's start time, so consecutive command stamps of a robot
// are its control period as executed. A gap of more than 15 ms (1.5 periods) between two
// consecutive commands of a robot is one missed deadline; it costs round(gap / 10 ms) - 1 control
// cycles. Only commands inside the simulator's run are counted: from the first to the last
// WheelEncoders sample the monitor sees (team 1; the simulator publishes encoders only while it
// runs its plant), so start-up (discovery, the settle second) is not counted.
// Also reported: the simulator's own late_steps / max_lag_s (summary.json), each robot's command
// rate, control_cycles and protective-stop share from its RobotStatus, and CPU per process from
// /proc/<pid>/stat (utime + stime, sampled every 250 ms; over the same window), plus the whole
// machine's busy share from /proc/stat (other work on the machine shows there), and the share of
// the run each process's main thread (the control / simulation loop) spent runnable but waiting
// for a CPU (/proc/<pid>/schedstat): the direct measure of "the machine could not run it".
//
// DDS domain 171 (bench/latency and bench/scale own 170-179: 170 latency, 171 scale),
// config deploy/cyclonedds/loopback.xml. Not a ctest test: it runs 60+ s and loads both cores.
//
//   bench_scale [--teams 8] [--duration 60] [--kinect 320x240] [--domain 171] [--out DIR]
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <future>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "swarmcare/launcher/run.h"
#include "swarmcare/transport/dds_bus.h"

namespace {

using namespace swarmcare;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kConfig = std::string("file://") + SWARMCARE_BENCH_LOOPBACK_CONFIG;
constexpr std::int64_t kPeriodNs = 10'000'000;          // 100 Hz control
constexpr std::int64_t kMissedGapNs = 15'000'000;       // 1.5 periods

// utime + stime of a process in clock ticks; -1 when it is gone.
long long ProcessCpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return -1;
  const auto close = line.rfind(')');  // the command name may contain spaces
  if (close == std::string::npos) return -1;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {  // field 3 is the state
    if (i == 14) utime = std::stoll(field);
    if (i == 15) stime = std::stoll(field);
  }
  return utime + stime;
}

// Scheduling of a process's main thread: "FIFO 30", "other" (/proc/<pid>/stat fields 40, 41).
std::string SchedulingOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return "?";
  const auto close = line.rfind(')');
  if (close == std::string::npos) return "?";
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  long rt_priority = 0, policy = -1;
  for (int i = 3; i <= 41 && fields >> field; ++i) {
    if (i == 40) rt_priority = std::stol(field);
    if (i == 41) policy = std::stol(field);
  }
  switch (policy) {
    case SCHED_OTHER: return "other";
    case SCHED_FIFO: return "FIFO " + std::to_string(rt_priority);
    case SCHED_RR: return "RR " + std::to_string(rt_priority);
    case SCHED_BATCH: return "batch";
    case SCHED_IDLE: return "idle";
    default: return "?";
  }
}

// Time the main thread (the control / simulation loop) of a process spent waiting on a run queue,
// ns (/proc/<pid>/schedstat, field 2): runnable but not running because the CPUs were taken.
long long MainThreadRunQueueWaitNs(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/schedstat");
  long long on_cpu = 0, waiting = -1;
  in >> on_cpu >> waiting;
  return in ? waiting : -1;
}

// Busy, total and steal jiffies of the whole machine (first line of /proc/stat; steal: time the
// hypervisor ran something else while this VM's vCPUs wanted to run).
struct Jiffies {
  long long busy = 0, total = 0, steal = 0;
};
Jiffies MachineJiffies() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  in >> cpu;
  long long v[10] = {};
  for (long long& x : v) in >> x;
  long long total = 0;
  for (long long x : v) total += x;
  const long long idle = v[3] + v[4];  // idle + iowait
  return {total - idle, total, v[7]};
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct CpuSample {
  Clock::time_point at;
  long long ticks;
  long long run_queue_wait_ns;
  std::string scheduling;
};

// Samples every child's CPU ticks (and this process's, and the machine's) every 250 ms.
class CpuSampler {
 public:
  void Start(const std::map<std::string, pid_t>& pids) {
    {
      std::lock_guard lock(mutex_);
      pids_ = pids;
      pids_["bench_scale (launcher + monitor)"] = getpid();
    }
    thread_ = std::thread([this] { Loop(); });
  }
  void Stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  // Run-queue wait of the main thread of `name` between the samples nearest inside [from, to], s.
  double RunQueueWaitSeconds(const std::string& name, Clock::time_point from, Clock::time_point to) const {
    const auto [first, last] = Bounds(name, from, to);
    if (!first || first->run_queue_wait_ns < 0 || last->run_queue_wait_ns < 0) return 0.0;
    return static_cast<double>(last->run_queue_wait_ns - first->run_queue_wait_ns) * 1e-9;
  }
  // CPU seconds of `name` between the samples nearest inside [from, to].
  double CpuSeconds(const std::string& name, Clock::time_point from, Clock::time_point to) const {
    const auto [first, last] = Bounds(name, from, to);
    if (!first) return 0.0;
    return static_cast<double>(last->ticks - first->ticks) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  // The first and last sample of `name` inside [from, to]; nulls when fewer than two.
  std::pair<const CpuSample*, const CpuSample*> Bounds(const std::string& name, Clock::time_point from,
                                                       Clock::time_point to) const {
    const auto it = samples_.find(name);
    if (it == samples_.end()) return {nullptr, nullptr};
    const CpuSample* first = nullptr;
    const CpuSample* last = nullptr;
    for (const CpuSample& s : it->second) {
      if (s.at < from || s.at > to) continue;
      if (!first) first = &s;
      last = &s;
    }
    if (!first || last == first) return {nullptr, nullptr};
    return {first, last};
  }
  // The scheduling of `name`'s main thread at the last sample inside [from, to].
  std::string Scheduling(const std::string& name, Clock::time_point from, Clock::time_point to) const {
    const auto [first, last] = Bounds(name, from, to);
    return last ? last->scheduling : "?";
  }
  // The machine's busy share of all cores between the samples nearest inside [from, to].
  double MachineBusyShare(Clock::time_point from, Clock::time_point to) const {
    const auto [first, last] = MachineBounds(from, to);
    if (!first || last == first || last->total == first->total) return 0.0;
    return static_cast<double>(last->busy - first->busy) / static_cast<double>(last->total - first->total);
  }
  // Steal time over [from, to] in seconds, summed over the vCPUs.
  double MachineStealSeconds(Clock::time_point from, Clock::time_point to) const {
    const auto [first, last] = MachineBounds(from, to);
    if (!first || last == first) return 0.0;
    return static_cast<double>(last->steal - first->steal) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& [name, pid] : pids_) names.push_back(name);
    return names;
  }
  pid_t PidOf(const std::string& name) const { return pids_.at(name); }

 private:
  void Loop() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      const auto now = Clock::now();
      for (const auto& [name, pid] : pids_) {
        const long long ticks = ProcessCpuTicks(pid);
        if (ticks >= 0) samples_[name].push_back({now, ticks, MainThreadRunQueueWaitNs(pid), SchedulingOf(pid)});
      }
      machine_.push_back(MachineJiffies());
      machine_at_.push_back(now);
      wake_.wait_for(lock, 250ms, [this] { return stop_; });
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
  std::map<std::string, pid_t> pids_;
  std::map<std::string, std::vector<CpuSample>> samples_;
  // The samples nearest inside [from, to].
  std::pair<const Jiffies*, const Jiffies*> MachineBounds(Clock::time_point from, Clock::time_point to) const {
    const Jiffies* first = nullptr;
    const Jiffies* last = nullptr;
    for (std::size_t i = 0; i < machine_at_.size(); ++i) {
      if (machine_at_[i] < from || machine_at_[i] > to) continue;
      if (!first) first = &machine_[i];
      last = &machine_[i];
    }
    return {first, last};
  }
  std::vector<Jiffies> machine_;
  std::vector<Clock::time_point> machine_at_;
};

// The monitoring participant: every robot's WheelCommand and RobotStatus (all teams) and team 1's
// WheelEncoders (to know when the simulator's run starts and ends). Its participant lives in a
// thread of its own which can run SCHED_FIFO: a starved monitor loses commands (socket buffers
// overflow) and reports gaps the nodes never had. It runs below the simulator and the nodes
// (SCHED_FIFO 15 by default) and off the simulator's CPU: at SCHED_FIFO 40 anywhere, its Cyclone
// threads, woken by every team-1 encoder sample, preempted the simulator on its own CPU in the
// middle of its sends (perf sched_switch) and the run's deadlines suffered for the benchmark.
// The launcher's thread stays at normal priority, so the children it forks start at normal
// priority.
class Monitor {
 public:
  // watch_commands: also every WheelCommand (1600 samples/s for 16 robots), to check the nodes'
  // own deadline counts from outside; costs this process ~0.2 cores at SCHED_FIFO.
  Monitor(std::uint32_t domain, int realtime_priority, bool watch_commands) : watch_commands_(watch_commands) {
    std::promise<void> ready;
    std::future<void> started = ready.get_future();
    thread_ = std::thread([this, domain, realtime_priority, &ready] {
      try {
        // Off the last CPU (the launcher puts the simulator there); threads created from here
        // on (the participant's) inherit the mask.
        cpu_set_t allowed;
        if (sched_getaffinity(0, sizeof allowed, &allowed) == 0 && CPU_COUNT(&allowed) >= 2) {
          int last = -1;
          for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
            if (CPU_ISSET(cpu, &allowed)) last = cpu;
          CPU_CLR(last, &allowed);
          if (sched_setaffinity(0, sizeof allowed, &allowed) != 0)
            std::fprintf(stderr, "bench_scale: monitor not pinned (%s)\n", std::strerror(errno));
        }
        if (realtime_priority > 0) {
          sched_param param{};
          param.sched_priority = realtime_priority;
          if (sched_setscheduler(0, SCHED_FIFO, &param) != 0)
            std::fprintf(stderr, "bench_scale: monitor at normal priority (SCHED_FIFO %d: %s)\n", realtime_priority,
                         std::strerror(errno));
        }
        Open(domain);
      } catch (...) {
        ready.set_exception(std::current_exception());
        return;
      }
      ready.set_value();
      Loop();
      Close();
    });
    try {
      started.get();
    } catch (...) {
      thread_.join();
      throw;
    }
  }
  ~Monitor() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Open(std::uint32_t domain) {
    transport::DdsBusOptions options;
    options.domain_id = domain;
    options.cyclone_config = kConfig;
    options.participant_name = "bench_scale_monitor";
    bus_ = std::make_unique<transport::DdsBus>(options);
    transport::ReaderOptions deep;
    deep.history_depth = 256;  // never lose a command while this process is descheduled
    if (watch_commands_) commands_ = bus_->CreateReader<msgs::WheelCommand>(transport::Partition::AllTeams(), deep);
    statuses_ = bus_->CreateReader<msgs::RobotStatus>(transport::Partition::AllTeams(), deep);
    encoders_ = bus_->CreateReader<msgs::WheelEncoders>(transport::Partition::TeamRobots(1), deep);
    waitset_ = bus_->CreateWaitSet();
    if (commands_) waitset_->Attach(*commands_);
    waitset_->Attach(*statuses_);
    waitset_->Attach(*encoders_);
  }
  void Close() {
    waitset_.reset();
    commands_.reset();
    statuses_.reset();
    encoders_.reset();
    bus_.reset();
  }

 public:

  using RobotKey = std::pair<std::uint32_t, std::uint32_t>;  // team, robot
  struct RobotRecord {
    std::vector<std::int64_t> command_stamps_ns;
    std::vector<std::pair<std::int64_t, msgs::RobotStatus>> statuses;  // by stamp
  };
  // After Stop().
  const std::map<RobotKey, RobotRecord>& robots() const { return robots_; }
  std::int64_t first_encoder_ns() const { return first_encoder_ns_; }
  std::int64_t last_encoder_ns() const { return last_encoder_ns_; }
  Clock::time_point first_encoder_at() const { return first_encoder_at_; }
  Clock::time_point last_encoder_at() const { return last_encoder_at_; }

 private:
  void Loop() {
    while (!stop_) {
      if (!waitset_->Wait(100ms)) continue;
      for (const auto& s : encoders_->Take()) {
        if (first_encoder_ns_ < 0) {
          first_encoder_ns_ = s.data.stamp_ns;
          first_encoder_at_ = Clock::now();
        }
        last_encoder_ns_ = std::max(last_encoder_ns_, s.data.stamp_ns);
        last_encoder_at_ = Clock::now();
      }
      for (const auto& s : commands_ ? commands_->Take() : decltype(commands_->Take()){})
        robots_[{s.data.team_id, s.data.robot_id}].command_stamps_ns.push_back(s.data.stamp_ns);
      for (const auto& s : statuses_->Take())
        robots_[{s.data.team_id, s.data.robot_id}].statuses.emplace_back(s.data.stamp_ns, s.data);
    }
  }

  std::unique_ptr<transport::DdsBus> bus_;
  bool watch_commands_ = false;
  std::unique_ptr<transport::Reader<msgs::WheelCommand>> commands_;
  std::unique_ptr<transport::Reader<msgs::RobotStatus>> statuses_;
  std::unique_ptr<transport::Reader<msgs::WheelEncoders>> encoders_;
  std::unique_ptr<transport::ReaderWaitSet> waitset_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::map<RobotKey, RobotRecord> robots_;
  std::int64_t first_encoder_ns_ = -1, last_encoder_ns_ = -1;
  Clock::time_point first_encoder_at_{}, last_encoder_at_{};
};

struct DeadlineFigures {
  std::vector<std::int64_t> missed_at_ns;  // stamp of the command that ended each long gap
  std::size_t commands = 0;
  std::size_t missed_deadlines = 0;  // gaps > 15 ms
  std::int64_t missed_cycles = 0;    // 100 Hz cycles without a command
  double max_gap_ms = 0.0;
  double rate_hz = 0.0;
};

DeadlineFigures Deadlines(std::vector<std::int64_t> stamps, std::int64_t from_ns, std::int64_t to_ns) {
  std::sort(stamps.begin(), stamps.end());
  DeadlineFigures f;
  std::int64_t previous = -1, first = -1;
  for (std::int64_t t : stamps) {
    if (t < from_ns || t > to_ns) continue;
    ++f.commands;
    if (first < 0) first = t;
    if (previous >= 0) {
      const std::int64_t gap = t - previous;
      f.max_gap_ms = std::max(f.max_gap_ms, static_cast<double>(gap) * 1e-6);
      if (gap > kMissedGapNs) {
        ++f.missed_deadlines;
        f.missed_at_ns.push_back(t);
        f.missed_cycles += std::llround(static_cast<double>(gap) / static_cast<double>(kPeriodNs)) - 1;
      }
    }
    previous = t;
  }
  if (f.commands > 1)
    f.rate_hz = static_cast<double>(f.commands - 1) / (static_cast<double>(previous - first) * 1e-9);
  return f;
}

const char* ModeName(msgs::RobotMode mode) {
  switch (mode) {
    case msgs::RobotMode::kStarting: return "starting";
    case msgs::RobotMode::kFollowing: return "following";
    case msgs::RobotMode::kAvoiding: return "avoiding";
    case msgs::RobotMode::kStopped: return "stopped";
    case msgs::RobotMode::kProtectiveStop: return "protective-stop";
  }
  return "?";
}

struct Priorities {
  launcher::RealtimePriorities realtime;  // SCHED_FIFO by role, as swarmcare run sets them
  int monitor = 15;                       // the monitor's participant thread (0: normal); below the run's
  bool watch_commands = false;
};

int Run(std::uint32_t teams, double duration_s, const std::string& kinect, std::uint32_t domain,
        std::filesystem::path out_dir, const Priorities& priorities) {
  if (out_dir.empty())
    out_dir = std::filesystem::temp_directory_path() / ("swarmcare-bench-scale-" + std::to_string(getpid()));
  std::printf("bench_scale: %u teams x 2 robots, real time, Kinect %s, %.0f s, domain %u, out %s\n", teams,
              kinect.c_str(), duration_s, domain, out_dir.c_str());
  std::printf("load average before: %s (%ld cores online); children ask for SCHED_FIFO (0: none) simulator %d, "
              "nodes %d, perception %d; nice perception %d, supervisors %d, simulator and nodes %d; monitor SCHED_FIFO %d\n",
              LoadAverage().c_str(), sysconf(_SC_NPROCESSORS_ONLN), priorities.realtime.simulator,
              priorities.realtime.robot_node, priorities.realtime.perception, priorities.realtime.perception_nice,
              priorities.realtime.supervisor_nice, priorities.realtime.realtime_nice, priorities.monitor);
  {
    std::ifstream rt("/proc/sys/kernel/sched_rt_runtime_us");
    long rt_runtime_us = 0;
    if (rt >> rt_runtime_us)
      std::printf("RT throttling: sched_rt_runtime_us %ld (of 1,000,000 per period)\n", rt_runtime_us);
  }
  if (priorities.realtime.cpu_wakeup_latency_us)
    std::printf("CPU wake-up latency held by the real-time children: <= %d us (PM QoS)\n",
                *priorities.realtime.cpu_wakeup_latency_us);
  else
    std::printf("CPU wake-up latency: no request (idle CPUs may halt)\n");
  const auto started_utc = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char started_text[32];
  std::strftime(started_text, sizeof started_text, "%Y-%m-%d %H:%M:%S", std::gmtime(&started_utc));
  std::printf("started %s UTC\n", started_text);
  std::fflush(stdout);

  Monitor monitor(domain, priorities.monitor, priorities.watch_commands);
  CpuSampler sampler;
  launcher::ProcessRunOptions options;
  options.teams = teams;
  options.mode = "realtime";
  options.duration_s = duration_s;
  options.domain_id = domain;
  options.dds_config = kConfig;
  options.out_dir = out_dir;
  options.log_level = "warn";
  options.kinect = kinect;
  options.realtime_priorities = priorities.realtime;
  options.on_started = [&](launcher::ProcessGroup&, const std::map<std::string, pid_t>& pids) {
    sampler.Start(pids);
  };
  launcher::ProcessRunResult result;
  try {
    result = launcher::RunAsProcesses(options);
  } catch (...) {
    sampler.Stop();
    throw;
  }
  sampler.Stop();
  monitor.Stop();
  std::printf("load average after: %s\n", LoadAverage().c_str());
  if (result.exit_code != 0) {
    std::printf("run failed (exit %d): %s\n", result.exit_code, result.message.c_str());
    return 1;
  }
  if (monitor.first_encoder_ns() < 0) {
    std::printf("the monitor saw no WheelEncoders of team 1: no run window\n");
    return 1;
  }

  const std::int64_t from_ns = monitor.first_encoder_ns(), to_ns = monitor.last_encoder_ns();
  const double window_s = static_cast<double>(to_ns - from_ns) * 1e-9;
  std::printf("\nrun window (first to last team-1 encoder sample): %.2f s\n\n", window_s);

  std::printf("%-10s %9s %9s %8s %8s %10s %12s %12s %15s %9s\n", "robot", "commands", "rate_Hz", "missed",
              "missed", "max_gap", "control", "node_counted", "protective", "last");
  std::printf("%-10s %9s %9s %8s %8s %10s %12s %12s %15s %9s\n", "team-id", "", "", ">15ms", "cycles", "ms",
              "cycles", "missed", "stop_statuses", "mode");
  std::size_t total_missed = 0;
  std::uint64_t total_node_missed = 0;  // RobotStatus.missed_control_deadlines over the window
  std::int64_t total_missed_cycles = 0;
  double worst_gap_ms = 0.0, min_rate = 1e9, max_rate = 0.0;
  std::size_t robots = 0;
  // Missed deadlines by 100 ms bin and robot (from the statuses whose count rose): many robots
  // missing in the same bin point at the machine (every process descheduled at once), a lone
  // robot at that node.
  std::map<std::int64_t, std::size_t> robots_missing_in_bin;
  for (const auto& [key, record] : monitor.robots()) {
    const DeadlineFigures f = Deadlines(record.command_stamps_ns, from_ns, to_ns);
    auto statuses = record.statuses;
    std::sort(statuses.begin(), statuses.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::int64_t> bins;
    std::size_t protective = 0, statuses_in_window = 0;
    std::uint64_t cycles_first = 0, cycles_last = 0, node_missed_first = 0, node_missed_last = 0;
    msgs::RobotMode last_mode = msgs::RobotMode::kStarting;
    for (const auto& [stamp, status] : statuses) {
      if (stamp < from_ns || stamp > to_ns) continue;
      if (statuses_in_window > 0 && status.missed_control_deadlines > node_missed_last)
        bins.push_back((stamp - from_ns) / 100'000'000);
      if (statuses_in_window++ == 0) {
        cycles_first = status.control_cycles;
        node_missed_first = status.missed_control_deadlines;
      }
      cycles_last = status.control_cycles;
      node_missed_last = status.missed_control_deadlines;
      if (status.mode == msgs::RobotMode::kProtectiveStop) ++protective;
      last_mode = status.mode;
    }
    bins.erase(std::unique(bins.begin(), bins.end()), bins.end());
    for (std::int64_t bin : bins) ++robots_missing_in_bin[bin];
    char name[32];
    std::snprintf(name, sizeof name, "%u-%u", key.first, key.second);
    char protective_text[32];
    std::snprintf(protective_text, sizeof protective_text, "%zu/%zu", protective, statuses_in_window);
    const std::uint64_t node_missed = node_missed_last - node_missed_first;
    char command_columns[96] = "        -         -        -        -          -";
    if (priorities.watch_commands)
      std::snprintf(command_columns, sizeof command_columns, "%9zu %9.2f %8zu %8lld %10.1f", f.commands, f.rate_hz,
                    f.missed_deadlines, static_cast<long long>(f.missed_cycles), f.max_gap_ms);
    std::printf("%-10s %s %12llu %12llu %15s %9s\n", name, command_columns,
                static_cast<unsigned long long>(cycles_last - cycles_first),
                static_cast<unsigned long long>(node_missed), protective_text, ModeName(last_mode));
    total_node_missed += node_missed;
    total_missed += f.missed_deadlines;
    total_missed_cycles += f.missed_cycles;
    worst_gap_ms = std::max(worst_gap_ms, f.max_gap_ms);
    const double control_rate_hz = static_cast<double>(cycles_last - cycles_first) / window_s;
    min_rate = std::min(min_rate, control_rate_hz);
    max_rate = std::max(max_rate, control_rate_hz);
    ++robots;
  }

  const auto cpu_from = monitor.first_encoder_at(), cpu_to = monitor.last_encoder_at();
  const double cpu_window_s = std::chrono::duration<double>(cpu_to - cpu_from).count();
  std::printf("\n%-34s %8s %10s %12s %18s %12s\n", "process", "pid", "cpu_s", "%_of_1_core", "main_runq_wait_%",
              "scheduling");
  double total_cpu_s = 0.0;
  std::map<std::string, std::pair<double, int>> by_kind;  // kind -> (cpu s, count)
  std::map<std::string, double> wait_by_kind;              // kind -> main-thread run-queue wait s
  for (const std::string& name : sampler.Names()) {
    const double cpu_s = sampler.CpuSeconds(name, cpu_from, cpu_to);
    const double wait_s = sampler.RunQueueWaitSeconds(name, cpu_from, cpu_to);
    std::printf("%-34s %8d %10.2f %12.1f %18.1f %12s\n", name.c_str(), sampler.PidOf(name), cpu_s,
                100.0 * cpu_s / cpu_window_s, 100.0 * wait_s / cpu_window_s,
                sampler.Scheduling(name, cpu_from, cpu_to).c_str());
    total_cpu_s += cpu_s;
    auto& w = wait_by_kind[name.rfind("robot-node", 0) == 0 ? "robot-node (each)"
                           : name.rfind("perception", 0) == 0 ? "perception (each)"
                                                                : name];
    w += wait_s;
    auto& k = by_kind[name.rfind("robot-node", 0) == 0 ? "robot-node (each)"
                      : name.rfind("perception", 0) == 0 ? "perception (each)"
                                                           : name];
    k.first += cpu_s;
    k.second += 1;
  }
  std::printf("\n%-34s %10s %12s %18s\n", "by kind (mean per process)", "cpu_s", "%_of_1_core",
              "main_runq_wait_%");
  for (const auto& [kind, v] : by_kind)
    std::printf("%-34s %10.2f %12.1f %18.1f\n", kind.c_str(), v.first / v.second,
                100.0 * v.first / v.second / cpu_window_s, 100.0 * wait_by_kind[kind] / v.second / cpu_window_s);
  const double machine = sampler.MachineBusyShare(cpu_from, cpu_to);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  std::printf("%-34s %10.2f %12.1f\n", "all processes of the run", total_cpu_s, 100.0 * total_cpu_s / cpu_window_s);
  std::printf("machine busy (all processes, %ld cores): %.1f %% of %ld cores = %.2f cores; of which this run "
              "%.2f cores, other work %.2f cores\n",
              cores, 100.0 * machine, cores, machine * static_cast<double>(cores), total_cpu_s / cpu_window_s,
              machine * static_cast<double>(cores) - total_cpu_s / cpu_window_s);
  std::printf("steal (the hypervisor ran something else while this VM wanted its vCPUs): %.2f s over the window\n",
              sampler.MachineStealSeconds(cpu_from, cpu_to));

  std::ifstream summary_in(out_dir / "summary.json");
  if (summary_in) {
    const nlohmann::json summary = nlohmann::json::parse(summary_in, nullptr, false);
    if (!summary.is_discarded())
      std::printf("\nsimulator summary: ticks %s, late_steps (> 1 ms behind the 1 kHz schedule) %s, max_lag %.1f ms, "
                  "wheel_commands %s\n",
                  summary.value("ticks", nlohmann::json()).dump().c_str(),
                  summary.value("late_steps", nlohmann::json()).dump().c_str(),
                  1e3 * summary.value("max_lag_s", 0.0),
                  summary.value("wheel_commands", nlohmann::json()).dump().c_str());
  }
  std::printf("\n%zu robots: missed 100 Hz deadlines counted by the nodes themselves "
              "(RobotStatus.missed_control_deadlines: a step > 15 ms after the previous) %llu; control rate "
              "%.2f-%.2f Hz (control_cycles over the window; above 100 Hz: late samples got a step of their own "
              "after a fallback step)\n",
              robots, static_cast<unsigned long long>(total_node_missed), min_rate, max_rate);
  if (priorities.watch_commands)
    std::printf("seen from outside (command gap > 15 ms): %zu, control cycles missed %lld, worst gap %.1f ms\n",
                total_missed, static_cast<long long>(total_missed_cycles), worst_gap_ms);
  std::size_t shared_bins = 0, lone_bins = 0;
  for (const auto& [bin, count] : robots_missing_in_bin) {
    if (count >= robots / 2) ++shared_bins;
    if (count == 1) ++lone_bins;
  }
  std::printf("100 ms intervals with a missed deadline: %zu, of which %zu with half the robots or more missing at "
              "once, %zu with a single robot\n",
              robots_missing_in_bin.size(), shared_bins, lone_bins);
  if (!robots_missing_in_bin.empty()) {
    // When they were (s into the window) and how many robots missed: bursts at the start point at
    // discovery, bursts spread over the run at the machine.
    std::string when;
    for (const auto& [bin, count] : robots_missing_in_bin)
      when += (when.empty() ? "" : ", ") + std::to_string(bin / 10) + "." + std::to_string(bin % 10) + " s (" +
              std::to_string(count) + ")";
    std::printf("  at %s\n", when.c_str());
  }
  std::printf("target (100 Hz, no missed deadline over the run): %s\n",
              robots == 2u * teams && total_missed == 0 && total_node_missed == 0 ? "met" : "MISSED");
  std::printf("logs and node configurations: %s\n", out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Scale run: N teams x 2 robots as processes in real time; missed 100 Hz deadlines, CPU per process"};
  std::uint32_t teams = 8, domain = 171;
  double duration_s = 60.0;
  std::string kinect = "320x240";
  std::filesystem::path out_dir;
  Priorities priorities;
  app.add_option("--nice-perception", priorities.realtime.perception_nice, "Nice value of the perception services")
      ->check(CLI::Range(-20, 19))
      ->capture_default_str();
  app.add_option("--nice-supervisors", priorities.realtime.supervisor_nice, "Nice value of the supervisors")
      ->check(CLI::Range(-20, 19))
      ->capture_default_str();
  app.add_option("--nice-realtime", priorities.realtime.realtime_nice,
                 "Nice value of the simulator and the nodes (their time-shared Cyclone threads inherit it)")
      ->check(CLI::Range(-20, 19))
      ->capture_default_str();
  bool no_realtime_priority = false;
  app.add_flag("--no-realtime-priority", no_realtime_priority,
               "Children at normal scheduling (swarmcare run --no-realtime-priority)");
  app.add_option("--rt-simulator", priorities.realtime.simulator, "SCHED_FIFO priority of the simulator (0: none)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--rt-nodes", priorities.realtime.robot_node, "SCHED_FIFO priority of the robot nodes (0: none)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--rt-perception", priorities.realtime.perception,
                 "SCHED_FIFO priority of the perception services (0: none)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  int wakeup_latency_us = 0;
  app.add_option("--cpu-wakeup-latency-us", wakeup_latency_us,
                 "CPU wake-up latency the real-time children hold while they run (PM QoS; -1: no request)")
      ->check(CLI::Range(-1, 1000000))
      ->capture_default_str();
  app.add_flag("--watch-commands", priorities.watch_commands,
               "Also receive every WheelCommand and count command gaps > 15 ms from outside (a check of the "
               "nodes' own counts; ~0.2 cores more)");
  app.add_option("--rt-monitor", priorities.monitor,
                 "SCHED_FIFO priority of this benchmark's monitoring participant (0: normal; a starved monitor "
                 "loses commands and reports gaps the nodes never had)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--teams", teams, "Teams (2 robots each)")->check(CLI::Range(1, 16));
  app.add_option("--duration", duration_s, "Simulated seconds (real time)")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--kinect", kinect, "Depth frame size WxH");
  app.add_option("--domain", domain, "DDS domain id (bench/latency and bench/scale own 170-179)")
      ->check(CLI::Range(170, 179));
  app.add_option("--out", out_dir, "Folder for logs, configurations, summary.json (default: a temp folder)");
  CLI11_PARSE(app, argc, argv);
  if (wakeup_latency_us < 0) priorities.realtime.cpu_wakeup_latency_us.reset();
  else priorities.realtime.cpu_wakeup_latency_us = wakeup_latency_us;
  if (no_realtime_priority) priorities.realtime = launcher::RealtimePriorities::Off();
  try {
    return Run(teams, duration_s, kinect, domain, out_dir, priorities);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_scale: %s\n", e.what());
    return 1;
  }
}
