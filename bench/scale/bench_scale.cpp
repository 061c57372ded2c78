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
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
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

// Time the main thread (the control / simulation loop) of a process spent waiting on a run queue,
// ns (/proc/<pid>/schedstat, field 2): runnable but not running because the CPUs were taken.
long long MainThreadRunQueueWaitNs(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/schedstat");
  long long on_cpu = 0, waiting = -1;
  in >> on_cpu >> waiting;
  return in ? waiting : -1;
}

// Busy and total jiffies of the whole machine (first line of /proc/stat).
std::pair<long long, long long> MachineJiffies() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  in >> cpu;
  long long v[10] = {};
  for (long long& x : v) in >> x;
  long long total = 0;
  for (long long x : v) total += x;
  const long long idle = v[3] + v[4];  // idle + iowait
  return {total - idle, total};
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// Sets the nice value of every thread of a process (Linux nice is per thread; threads created
// later inherit it from their creator). Returns false if any could not be set.
bool ReniceProcess(pid_t pid, int nice_value) {
  bool ok = true;
  std::error_code error;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", error)) {
    const auto tid = static_cast<id_t>(std::stol(task.path().filename().string()));
    ok = setpriority(PRIO_PROCESS, tid, nice_value) == 0 && ok;
  }
  return ok && !error;
}

struct CpuSample {
  Clock::time_point at;
  long long ticks;
  long long run_queue_wait_ns;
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
  // The machine's busy share of all cores between the samples nearest inside [from, to].
  double MachineBusyShare(Clock::time_point from, Clock::time_point to) const {
    const std::pair<long long, long long>* first = nullptr;
    const std::pair<long long, long long>* last = nullptr;
    for (std::size_t i = 0; i < machine_at_.size(); ++i) {
      if (machine_at_[i] < from || machine_at_[i] > to) continue;
      if (!first) first = &machine_[i];
      last = &machine_[i];
    }
    if (!first || last == first || last->second == first->second) return 0.0;
    return static_cast<double>(last->first - first->first) / static_cast<double>(last->second - first->second);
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
        if (ticks >= 0) samples_[name].push_back({now, ticks, MainThreadRunQueueWaitNs(pid)});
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
  std::vector<std::pair<long long, long long>> machine_;
  std::vector<Clock::time_point> machine_at_;
};

// The monitoring participant: every robot's WheelCommand and RobotStatus (all teams) and team 1's
// WheelEncoders (to know when the simulator's run starts and ends).
class Monitor {
 public:
  explicit Monitor(std::uint32_t domain) {
    transport::DdsBusOptions options;
    options.domain_id = domain;
    options.cyclone_config = kConfig;
    options.participant_name = "bench_scale_monitor";
    bus_ = std::make_unique<transport::DdsBus>(options);
    transport::ReaderOptions deep;
    deep.history_depth = 256;  // never lose a command while this process is descheduled
    commands_ = bus_->CreateReader<msgs::WheelCommand>(transport::Partition::AllTeams(), deep);
    statuses_ = bus_->CreateReader<msgs::RobotStatus>(transport::Partition::AllTeams(), deep);
    encoders_ = bus_->CreateReader<msgs::WheelEncoders>(transport::Partition::Team(1), deep);
    waitset_ = bus_->CreateWaitSet();
    waitset_->Attach(*commands_);
    waitset_->Attach(*statuses_);
    waitset_->Attach(*encoders_);
    thread_ = std::thread([this] { Loop(); });
  }
  ~Monitor() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    waitset_.reset();
    commands_.reset();
    statuses_.reset();
    encoders_.reset();
    bus_.reset();
  }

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
      for (const auto& s : commands_->Take())
        robots_[{s.data.team_id, s.data.robot_id}].command_stamps_ns.push_back(s.data.stamp_ns);
      for (const auto& s : statuses_->Take())
        robots_[{s.data.team_id, s.data.robot_id}].statuses.emplace_back(s.data.stamp_ns, s.data);
    }
  }

  std::unique_ptr<transport::DdsBus> bus_;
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
  std::optional<int> simulator_nice, node_nice, perception_nice;  // unset: inherit (0)
};

int Run(std::uint32_t teams, double duration_s, const std::string& kinect, std::uint32_t domain,
        std::filesystem::path out_dir, const Priorities& priorities) {
  if (out_dir.empty())
    out_dir = std::filesystem::temp_directory_path() / ("swarmcare-bench-scale-" + std::to_string(getpid()));
  std::printf("bench_scale: %u teams x 2 robots, real time, Kinect %s, %.0f s, domain %u, out %s\n", teams,
              kinect.c_str(), duration_s, domain, out_dir.c_str());
  std::printf("load average before: %s (%ld cores online); nice simulator %d, nodes %d, perception %d\n",
              LoadAverage().c_str(), sysconf(_SC_NPROCESSORS_ONLN), priorities.simulator_nice.value_or(0),
              priorities.node_nice.value_or(0), priorities.perception_nice.value_or(0));
  std::fflush(stdout);

  Monitor monitor(domain);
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
  std::thread renicer;
  options.on_started = [&](launcher::ProcessGroup&, const std::map<std::string, pid_t>& pids) {
    sampler.Start(pids);
    // An experiment, off by default: nice values by role, set once every child has created its
    // DDS threads (2 s; the simulator's run starts only after all nodes matched).
    renicer = std::thread([pids, priorities] {
      std::this_thread::sleep_for(2s);
      for (const auto& [name, pid] : pids) {
        const std::optional<int>& nice_value = name == "simulator"                 ? priorities.simulator_nice
                                               : name.rfind("robot-node", 0) == 0 ? priorities.node_nice
                                                                                   : priorities.perception_nice;
        if (nice_value && !ReniceProcess(pid, *nice_value))
          std::fprintf(stderr, "bench_scale: could not set nice %d for %s\n", *nice_value, name.c_str());
      }
    });
  };
  launcher::ProcessRunResult result;
  try {
    result = launcher::RunAsProcesses(options);
  } catch (...) {
    if (renicer.joinable()) renicer.join();
    sampler.Stop();
    throw;
  }
  if (renicer.joinable()) renicer.join();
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

  std::printf("%-10s %9s %9s %8s %8s %10s %12s %15s %9s\n", "robot", "commands", "rate_Hz", "missed",
              "missed", "max_gap", "control", "protective", "last");
  std::printf("%-10s %9s %9s %8s %8s %10s %12s %15s %9s\n", "team-id", "", "", ">15ms", "cycles", "ms",
              "cycles", "stop_statuses", "mode");
  std::size_t total_missed = 0;
  std::int64_t total_missed_cycles = 0;
  double worst_gap_ms = 0.0, min_rate = 1e9;
  std::size_t robots = 0;
  // Missed deadlines by 100 ms bin and robot: many robots missing in the same bin point at the
  // machine (every process descheduled at once), a lone robot at that node.
  std::map<std::int64_t, std::size_t> robots_missing_in_bin;
  for (const auto& [key, record] : monitor.robots()) {
    const DeadlineFigures f = Deadlines(record.command_stamps_ns, from_ns, to_ns);
    std::vector<std::int64_t> bins;
    for (std::int64_t t : f.missed_at_ns) bins.push_back((t - from_ns) / 100'000'000);
    bins.erase(std::unique(bins.begin(), bins.end()), bins.end());
    for (std::int64_t bin : bins) ++robots_missing_in_bin[bin];
    std::size_t protective = 0, statuses_in_window = 0;
    std::uint64_t cycles_first = 0, cycles_last = 0;
    msgs::RobotMode last_mode = msgs::RobotMode::kStarting;
    for (const auto& [stamp, status] : record.statuses) {
      if (stamp < from_ns || stamp > to_ns) continue;
      if (statuses_in_window++ == 0) cycles_first = status.control_cycles;
      cycles_last = status.control_cycles;
      if (status.mode == msgs::RobotMode::kProtectiveStop) ++protective;
      last_mode = status.mode;
    }
    char name[32];
    std::snprintf(name, sizeof name, "%u-%u", key.first, key.second);
    char protective_text[32];
    std::snprintf(protective_text, sizeof protective_text, "%zu/%zu", protective, statuses_in_window);
    std::printf("%-10s %9zu %9.2f %8zu %8lld %10.1f %12llu %15s %9s\n", name, f.commands, f.rate_hz,
                f.missed_deadlines, static_cast<long long>(f.missed_cycles), f.max_gap_ms,
                static_cast<unsigned long long>(cycles_last - cycles_first), protective_text,
                ModeName(last_mode));
    total_missed += f.missed_deadlines;
    total_missed_cycles += f.missed_cycles;
    worst_gap_ms = std::max(worst_gap_ms, f.max_gap_ms);
    min_rate = std::min(min_rate, f.rate_hz);
    ++robots;
  }

  const auto cpu_from = monitor.first_encoder_at(), cpu_to = monitor.last_encoder_at();
  const double cpu_window_s = std::chrono::duration<double>(cpu_to - cpu_from).count();
  std::printf("\n%-34s %8s %10s %12s %18s\n", "process", "pid", "cpu_s", "%_of_1_core", "main_runq_wait_%");
  double total_cpu_s = 0.0;
  std::map<std::string, std::pair<double, int>> by_kind;  // kind -> (cpu s, count)
  std::map<std::string, double> wait_by_kind;              // kind -> main-thread run-queue wait s
  for (const std::string& name : sampler.Names()) {
    const double cpu_s = sampler.CpuSeconds(name, cpu_from, cpu_to);
    const double wait_s = sampler.RunQueueWaitSeconds(name, cpu_from, cpu_to);
    std::printf("%-34s %8d %10.2f %12.1f %18.1f\n", name.c_str(), sampler.PidOf(name), cpu_s,
                100.0 * cpu_s / cpu_window_s, 100.0 * wait_s / cpu_window_s);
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
  std::printf("\n%zu robots: missed 100 Hz deadlines (command gap > 15 ms) %zu, control cycles missed %lld, "
              "worst gap %.1f ms, lowest command rate %.2f Hz\n",
              robots, total_missed, static_cast<long long>(total_missed_cycles), worst_gap_ms, min_rate);
  std::size_t shared_bins = 0, lone_bins = 0;
  for (const auto& [bin, count] : robots_missing_in_bin) {
    if (count >= robots / 2) ++shared_bins;
    if (count == 1) ++lone_bins;
  }
  std::printf("100 ms intervals with a missed deadline: %zu, of which %zu with half the robots or more missing at "
              "once, %zu with a single robot\n",
              robots_missing_in_bin.size(), shared_bins, lone_bins);
  std::printf("target (100 Hz, no missed deadline over the run): %s\n",
              robots == 2u * teams && total_missed == 0 ? "met" : "MISSED");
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
  app.add_option("--nice-simulator", priorities.simulator_nice,
                 "Experiment: nice value for the simulator's threads (negative needs CAP_SYS_NICE)");
  app.add_option("--nice-nodes", priorities.node_nice, "Experiment: nice value for the robot nodes");
  app.add_option("--nice-perception", priorities.perception_nice, "Experiment: nice value for the perception services");
  app.add_option("--teams", teams, "Teams (2 robots each)")->check(CLI::Range(1, 16));
  app.add_option("--duration", duration_s, "Simulated seconds (real time)")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--kinect", kinect, "Depth frame size WxH");
  app.add_option("--domain", domain, "DDS domain id (bench/latency and bench/scale own 170-179)")
      ->check(CLI::Range(170, 179));
  app.add_option("--out", out_dir, "Folder for logs, configurations, summary.json (default: a temp folder)");
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(teams, duration_s, kinect, domain, out_dir, priorities);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_scale: %s\n", e.what());
    return 1;
  }
}
