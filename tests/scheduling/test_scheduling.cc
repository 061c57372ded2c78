// Real-time scheduling by role (issue 4, "Speed: scale"): a service's --realtime-priority, --nice
// and --cpus options set all its threads (and threads created later inherit them); without
// permission it reports EPERM, logs one warning and the process carries on at normal priority;
// the launcher gives each child of a real-time run its role's settings and none in lockstep.
//
// Everything that changes scheduling runs in a forked child, so the test process itself never
// becomes real-time. No timing is asserted (bench/scale measures deadlines).
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "swarmcare/launcher/run.h"
#include "swarmcare/services/runtime.h"

namespace swarmcare {
namespace {

using namespace std::chrono_literals;

// Runs `body` in a forked child; returns what it reported: "" for success, else the failure, or
// "skip: ..." when the check cannot be made here.
std::string InChild(const std::function<std::string()>& body) {
  int report[2];
  if (pipe(report) != 0) return "pipe failed";
  const pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    close(report[0]);
    const std::string message = body();
    (void)!write(report[1], message.data(), message.size());
    _exit(0);
  }
  close(report[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = read(report[0], buffer, sizeof buffer)) > 0;) message.append(buffer, static_cast<std::size_t>(n));
  close(report[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "the child did not finish normally";
  return message;
}

void ExpectChildReport(const std::string& report) {
  if (report.rfind("skip:", 0) == 0) GTEST_SKIP() << report;
  EXPECT_EQ(report, "");
}

std::string Policy(pid_t tid) {
  sched_param param{};
  const int policy = sched_getscheduler(tid);
  sched_getparam(tid, &param);
  if (policy == SCHED_FIFO) return "FIFO " + std::to_string(param.sched_priority);
  if (policy == SCHED_OTHER) return "other";
  return "policy " + std::to_string(policy);
}

pid_t ThisThreadId() { return static_cast<pid_t>(syscall(SYS_gettid)); }

// Whether this process may use SCHED_FIFO (root, CAP_SYS_NICE or RLIMIT_RTPRIO), probed in a child.
bool MayUseRealtimeScheduling() {
  return InChild([] {
           sched_param param{};
           param.sched_priority = 1;
           return sched_setscheduler(0, SCHED_FIFO, &param) == 0 ? "" : "no";
         }) == "";
}

TEST(SchedulingOptions, AreParsedWithTheCommonOptionsAndChecked) {
  auto parse = [](std::vector<std::string> args) {
    CLI::App app;
    services::CommonOptions options;
    services::AddCommonOptions(&app, &options);
    std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
    app.parse(args);
    return options;
  };
  EXPECT_EQ(parse({}).realtime_priority, 0);  // default: normal scheduling
  EXPECT_EQ(parse({"--realtime-priority", "25", "--domain", "3"}).realtime_priority, 25);
  EXPECT_EQ(parse({"--realtime-priority", "99"}).realtime_priority, 99);
  EXPECT_THROW(parse({"--realtime-priority", "100"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--realtime-priority", "-1"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--realtime-priority", "high"}), CLI::ParseError);
  EXPECT_EQ(parse({}).nice, 0);
  EXPECT_EQ(parse({"--nice", "-10"}).nice, -10);
  EXPECT_THROW(parse({"--nice", "-21"}), CLI::ValidationError);
  EXPECT_THROW(parse({"--nice", "20"}), CLI::ValidationError);
  EXPECT_EQ(parse({"--cpus", "0-1,3"}).cpus, "0-1,3");
  EXPECT_THROW(parse({"--cpus", "1-"}), CLI::ValidationError);
  EXPECT_FALSE(parse({}).cpu_wakeup_latency_us.has_value());  // default: no PM QoS request
  EXPECT_EQ(parse({"--cpu-wakeup-latency-us", "0"}).cpu_wakeup_latency_us, 0);
  EXPECT_EQ(parse({"--cpu-wakeup-latency-us", "50"}).cpu_wakeup_latency_us, 50);
  EXPECT_THROW(parse({"--cpu-wakeup-latency-us", "-1"}), CLI::ValidationError);
}

// The current PM QoS CPU latency target (us) the kernel applies; nothing if it cannot be read.
std::optional<std::int32_t> CpuLatencyTarget() {
  std::ifstream in("/dev/cpu_dma_latency", std::ios::binary);
  std::int32_t value = 0;
  if (!in.read(reinterpret_cast<char*>(&value), sizeof value)) return std::nullopt;
  return value;
}

TEST(RequestCpuWakeupLatency, HoldsTheTargetWhileTheProcessRunsAndTheKernelDropsItAtExit) {
  const std::optional<std::int32_t> before = CpuLatencyTarget();
  if (!before) GTEST_SKIP() << "/dev/cpu_dma_latency cannot be read here (not root?)";
  ExpectChildReport(InChild([] {
    const services::RealtimePriorityResult r = services::RequestCpuWakeupLatency(0);
    if (!r.applied) return "not applied: " + std::string(std::strerror(r.error));
    const std::optional<std::int32_t> held = CpuLatencyTarget();
    if (held != 0) return "target while held: " + (held ? std::to_string(*held) : std::string("unreadable"));
    // A second call replaces the value (the same request, not a second one).
    if (!services::RequestCpuWakeupLatency(0).applied) return std::string("second call failed");
    return std::string();
  }));
  // The child has exited, its descriptor is closed: the target is what it was (unless another
  // process on the machine asked for 0 meanwhile, which only ever lowers it).
  const std::optional<std::int32_t> after = CpuLatencyTarget();
  ASSERT_TRUE(after.has_value());
  EXPECT_LE(*after, *before);
  if (*before > 0) {
    EXPECT_GT(*after, 0) << "the child's request outlived it";
  }
}

TEST(ParseCpuList, ReadsSinglesAndRangesAndRejectsTheRest) {
  EXPECT_EQ(services::ParseCpuList("1"), std::vector<int>({1}));
  EXPECT_EQ(services::ParseCpuList("0-2,5"), std::vector<int>({0, 1, 2, 5}));
  for (const char* bad : {"", ",", "a", "1-", "-1", "2-1", "1,,2", "1.5", "0-99999"})
    EXPECT_FALSE(services::ParseCpuList(bad).has_value()) << bad;
}

TEST(ApplyCpuAffinity, RestrictsEveryThreadAndNewThreadsInheritIt) {
  ExpectChildReport(InChild([] {
    cpu_set_t allowed;
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return std::string("skip: no affinity here");
    int first = -1;
    for (int cpu = 0; cpu < CPU_SETSIZE && first < 0; ++cpu)
      if (CPU_ISSET(cpu, &allowed)) first = cpu;
    const services::RealtimePriorityResult r = services::ApplyCpuAffinity({first});
    cpu_set_t late{};
    std::thread thread([&] { sched_getaffinity(0, sizeof late, &late); });
    thread.join();
    cpu_set_t main_set{};
    sched_getaffinity(0, sizeof main_set, &main_set);
    if (!r.applied) return "not applied: error " + std::to_string(r.error);
    if (CPU_COUNT(&main_set) != 1 || !CPU_ISSET(first, &main_set)) return std::string("main thread not on one CPU");
    if (CPU_COUNT(&late) != 1 || !CPU_ISSET(first, &late)) return std::string("new thread not on that CPU");
    return std::string();
  }));
}

TEST(ApplyRealtimePriority, ZeroChangesNothingAndReportsNoError) {
  ExpectChildReport(InChild([] {
    const std::string before = Policy(0);
    const services::RealtimePriorityResult r = services::ApplyRealtimePriority(0);
    if (r.applied || r.error != 0 || r.threads != 0) return std::string("0 did something");
    if (Policy(0) != before) return "policy changed from " + before + " to " + Policy(0);
    return std::string();
  }));
}

TEST(ApplyRealtimePriority, PutsEveryThreadOnFifoAndNewThreadsInheritIt) {
  if (!MayUseRealtimeScheduling()) GTEST_SKIP() << "no permission for SCHED_FIFO here (not root, no CAP_SYS_NICE)";
  ExpectChildReport(InChild([] {
    // A thread that exists before the call (like a logger's) and one created after (like DDS's).
    std::atomic<pid_t> early_tid{0};
    std::atomic<bool> release{false};
    std::thread early([&] {
      early_tid = ThisThreadId();
      while (!release) std::this_thread::sleep_for(1ms);
    });
    while (early_tid == 0) std::this_thread::sleep_for(1ms);
    const services::RealtimePriorityResult r = services::ApplyRealtimePriority(7);
    std::string late_policy;
    std::thread late([&] { late_policy = Policy(0); });
    late.join();
    const std::string early_policy = Policy(early_tid);
    release = true;
    early.join();
    if (!r.applied || r.error != 0) return "not applied: " + std::to_string(r.error);
    if (r.threads != 2) return "threads set: " + std::to_string(r.threads) + ", expected 2";
    if (Policy(0) != "FIFO 7") return "main thread: " + Policy(0);
    if (early_policy != "FIFO 7") return "thread started before: " + early_policy;
    if (late_policy != "FIFO 7") return "thread started after: " + late_policy;
    return std::string();
  }));
}

TEST(ApplyNice, SetsTheNiceValueOfEveryThread) {
  ExpectChildReport(InChild([] {
    std::atomic<pid_t> early_tid{0};
    std::atomic<bool> release{false};
    std::thread early([&] {
      early_tid = ThisThreadId();
      while (!release) std::this_thread::sleep_for(1ms);
    });
    while (early_tid == 0) std::this_thread::sleep_for(1ms);
    // A positive value needs no permission; a negative one only with root or CAP_SYS_NICE.
    const services::RealtimePriorityResult r = services::ApplyNice(7);
    int late_nice = 0;
    std::thread late([&] { late_nice = getpriority(PRIO_PROCESS, static_cast<id_t>(ThisThreadId())); });
    late.join();
    const int early_nice = getpriority(PRIO_PROCESS, static_cast<id_t>(early_tid.load()));
    release = true;
    early.join();
    if (!r.applied || r.threads != 2) return "not applied to both threads: error " + std::to_string(r.error);
    if (getpriority(PRIO_PROCESS, 0) != 7) return std::string("main thread not at nice 7");
    if (early_nice != 7) return "thread started before at nice " + std::to_string(early_nice);
    if (late_nice != 7) return "thread started after at nice " + std::to_string(late_nice);
    return std::string();
  }));
}

TEST(ApplySchedulingOptions, WithoutPermissionReportsEpermWarnsOnceAndTheProcessCarriesOn) {
  ExpectChildReport(InChild([] {
    // Take the permission away: no RT rlimit, and (as root) become an unprivileged user, which
    // drops CAP_SYS_NICE.
    const rlimit none{0, 0};
    if (setrlimit(RLIMIT_RTPRIO, &none) != 0) return std::string("skip: cannot lower RLIMIT_RTPRIO");
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0))
      return std::string("skip: cannot drop root here");
    const services::RealtimePriorityResult r = services::ApplyRealtimePriority(20);
    if (r.applied) return std::string("applied without permission");
    if (r.error != EPERM) return "error " + std::to_string(r.error) + ", expected EPERM";
    const services::RealtimePriorityResult n = services::ApplyNice(-5);
    if (n.applied || (n.error != EACCES && n.error != EPERM)) return "nice -5: error " + std::to_string(n.error);
    std::ostringstream log;
    auto logger = std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
    spdlog::set_default_logger(logger);
    services::CommonOptions options;
    options.realtime_priority = 20;
    if (services::ApplySchedulingOptions(options)) return std::string("reported applied without permission");
    logger->flush();
    if (Policy(0) != "other") return "policy now " + Policy(0);
    const std::string text = log.str();
    if (text.find("[warning]") == std::string::npos || text.find("continuing at normal priority") == std::string::npos)
      return "no warning logged: " + text;
    if (text.find('\n') != text.size() - 1) return "more than one line logged: " + text;
    // The process carries on: threads still start and run normally.
    int computed = 0;
    std::thread worker([&] { computed = 6 * 7; });
    worker.join();
    return computed == 42 ? std::string() : std::string("worker did not run");
  }));
}

// Reads /proc/<pid>/cmdline as arguments.
std::vector<std::string> CommandLine(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline");
  std::vector<std::string> args;
  for (std::string arg; std::getline(in, arg, '\0');) args.push_back(arg);
  return args;
}

// The value after `option` in a child's command line; nothing without the option.
std::optional<int> Argument(pid_t pid, const std::string& option) {
  const std::vector<std::string> args = CommandLine(pid);
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == option) return std::stoi(args[i + 1]);
  return std::nullopt;
}

std::string RoleOf(const std::string& child) {
  if (child == "simulator") return "simulator";
  if (child.rfind("robot-node-", 0) == 0) return "robot-node";
  if (child.rfind("perception-", 0) == 0) return "perception";
  if (child.rfind("supervisor-", 0) == 0) return "supervisor";
  return "other";
}

launcher::ProcessRunOptions OneTeam(const std::string& mode, const std::string& test) {
  launcher::ProcessRunOptions o;
  o.teams = 1;
  o.mode = mode;
  o.duration_s = 1.0;
  o.domain_id = 172;
  o.dds_config = std::string("file://") + SWARMCARE_LOOPBACK_CONFIG;
  o.out_dir = std::filesystem::path(testing::TempDir()) / ("swarmcare-scheduling-" + test);
  std::filesystem::remove_all(o.out_dir);
  o.log_level = "info";
  o.kinect = "320x240";
  return o;
}

TEST(LauncherPriorities, RealTimeRunGivesEachChildItsRolesPriority) {
  launcher::ProcessRunOptions o = OneTeam("realtime", "realtime");
  o.realtime_priorities = {33, 22, 11, -4, -3, true, -2};
  const std::map<std::string, int> expected{{"simulator", 33}, {"robot-node", 22}, {"perception", 11}};
  // The real-time processes get a nice value too: their time-shared Cyclone threads inherit it.
  const std::map<std::string, int> expected_nice{
      {"perception", -4}, {"supervisor", -3}, {"simulator", -2}, {"robot-node", -2}};
  const bool privileged = MayUseRealtimeScheduling();
  std::atomic<bool> checked{false};
  std::map<std::string, std::optional<int>> arguments, nice_arguments;
  std::map<std::string, std::string> cpu_arguments;
  std::map<std::string, std::optional<int>> latency_arguments;
  std::map<std::string, std::string> policies;
  std::map<std::string, int> nice_values;
  o.on_started = [&](launcher::ProcessGroup&, const std::map<std::string, pid_t>& pids) {
    for (const auto& [name, pid] : pids) {
      arguments[name] = Argument(pid, "--realtime-priority");
      nice_arguments[name] = Argument(pid, "--nice");
      const std::vector<std::string> args = CommandLine(pid);
      const auto at = std::find(args.begin(), args.end(), "--cpus");
      cpu_arguments[name] = at != args.end() && at + 1 != args.end() ? *(at + 1) : "";
      latency_arguments[name] = Argument(pid, "--cpu-wakeup-latency-us");
    }
    // With permission each child switches itself at start-up, before its DDS participant.
    const auto give_up = std::chrono::steady_clock::now() + 60s;
    for (const auto& [name, pid] : pids) {
      const auto role = expected.find(RoleOf(name));
      if (!privileged || role == expected.end()) continue;
      const std::string want = "FIFO " + std::to_string(role->second);
      while (Policy(pid) != want && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(20ms);
      policies[name] = Policy(pid);
    }
    for (const auto& [name, pid] : pids) {
      const auto nice = expected_nice.find(RoleOf(name));
      if (!privileged || nice == expected_nice.end()) continue;
      while (getpriority(PRIO_PROCESS, static_cast<id_t>(pid)) != nice->second &&
             std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(20ms);
      nice_values[name] = getpriority(PRIO_PROCESS, static_cast<id_t>(pid));
    }
    checked = true;
  };
  launcher::RunAsProcesses(o, [&] { return checked.load(); });
  ASSERT_TRUE(checked);
  int roles_seen = 0;
  for (const auto& [name, argument] : arguments) {
    const auto role = expected.find(RoleOf(name));
    if (role == expected.end()) {
      EXPECT_FALSE(argument.has_value()) << name;
    } else {
      ++roles_seen;
      EXPECT_EQ(argument, role->second) << name;
      if (privileged) {
        EXPECT_EQ(policies[name], "FIFO " + std::to_string(role->second)) << name;
      }
    }
    const auto nice = expected_nice.find(RoleOf(name));
    if (nice == expected_nice.end()) {
      EXPECT_FALSE(nice_arguments[name].has_value()) << name;
    } else {
      EXPECT_EQ(nice_arguments[name], nice->second) << name;
      if (privileged) {
        EXPECT_EQ(nice_values[name], nice->second) << name;
      }
    }
  }
  EXPECT_EQ(roles_seen, 5) << "simulator, 2 robot nodes, 2 perception services";
  // Every SCHED_FIFO child holds the zero CPU wake-up latency (the default) while it runs.
  for (const auto& [name, latency] : latency_arguments) {
    if (expected.count(RoleOf(name)) > 0) {
      EXPECT_EQ(latency, 0) << name;
    } else {
      EXPECT_FALSE(latency.has_value()) << name;
    }
  }
  // The simulator on the last usable CPU, the robot nodes on the others, the rest anywhere.
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &allowed)) cpus.push_back(cpu);
  std::string others;
  for (std::size_t i = 0; i + 1 < cpus.size(); ++i) others += (others.empty() ? "" : ",") + std::to_string(cpus[i]);
  for (const auto& [name, list] : cpu_arguments) {
    const std::string role = RoleOf(name);
    if (cpus.size() < 2 || (role != "simulator" && role != "robot-node")) {
      EXPECT_EQ(list, "") << name;
    } else {
      EXPECT_EQ(list, role == "simulator" ? std::to_string(cpus.back()) : others) << name;
    }
  }
}

TEST(LauncherPriorities, LockstepRunAndPrioritiesOffAskForNone) {
  for (const bool lockstep : {true, false}) {
    launcher::ProcessRunOptions o = OneTeam(lockstep ? "lockstep" : "realtime", lockstep ? "lockstep" : "off");
    if (!lockstep) o.realtime_priorities = launcher::RealtimePriorities::Off();
    std::atomic<bool> checked{false};
    std::map<std::string, std::vector<std::string>> command_lines;
    o.on_started = [&](launcher::ProcessGroup&, const std::map<std::string, pid_t>& pids) {
      for (const auto& [name, pid] : pids) command_lines[name] = CommandLine(pid);
      checked = true;
    };
    launcher::RunAsProcesses(o, [&] { return checked.load(); });
    ASSERT_TRUE(checked);
    EXPECT_GE(command_lines.size(), 5u);
    for (const auto& [name, args] : command_lines) {
      const std::string where = name + (lockstep ? " (lockstep)" : " (off)");
      EXPECT_GT(args.size(), 3u) << where;
      EXPECT_EQ(std::count(args.begin(), args.end(), "--realtime-priority"), 0) << where;
      EXPECT_EQ(std::count(args.begin(), args.end(), "--nice"), 0) << where;
      EXPECT_EQ(std::count(args.begin(), args.end(), "--cpus"), 0) << where;
      EXPECT_EQ(std::count(args.begin(), args.end(), "--cpu-wakeup-latency-us"), 0) << where;
    }
  }
}

}  // namespace
}  // namespace swarmcare
