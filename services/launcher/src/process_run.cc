#include <google/protobuf/text_format.h>
#include <sched.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "swarmcare/launcher/run.h"
#include "swarmcare/simulator/from_scenario.h"

namespace swarmcare::launcher {

namespace {

void WriteText(const std::filesystem::path& path, const google::protobuf::Message& message,
               const std::string& header) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(message, &text);
  std::ofstream out(path);
  out << header << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

}  // namespace

Executables Executables::FromBuild() {
  const std::string dir = Env("SWARMCARE_BIN_DIR");
  if (!dir.empty())
    return {dir + "/swarmcare-simulator", dir + "/swarmcare-robot-node", dir + "/swarmcare-perception",
            dir + "/swarmcare-supervisor"};
  return {SWARMCARE_SIMULATOR_EXE, SWARMCARE_ROBOT_NODE_EXE, SWARMCARE_PERCEPTION_EXE,
          SWARMCARE_SUPERVISOR_EXE};
}

simulator::SimulationSetup LoadSetup(const std::string& scenario, std::uint32_t teams) {
  return scenario.empty() ? simulator::BuildSetupA(teams) : simulator::LoadSetupFromScenario(scenario);
}

ProcessRunResult RunAsProcesses(const ProcessRunOptions& o, const std::function<bool()>& stop_requested) {
  ProcessRunResult result;
  simulator::SimulationSetup setup = LoadSetup(o.scenario, o.teams);
  if (o.mode) setup.mode = *o.mode == "realtime" ? simulator::SimulationMode::kRealTime
                                                 : simulator::SimulationMode::kLockstep;
  const bool lockstep = setup.mode == simulator::SimulationMode::kLockstep;
  std::filesystem::create_directories(o.out_dir / "logs");
  std::filesystem::create_directories(o.out_dir / "config");

  std::map<std::string, std::string> env;
  if (!o.dds_config.empty()) env["CYCLONEDDS_URI"] = o.dds_config;
  const std::string domain = std::to_string(o.domain_id);
  auto with_priority = [&](std::vector<std::string> argv, int priority, int nice = 0,
                           const std::string& cpus = {}) {
    if (!lockstep && priority != 0) argv.insert(argv.end(), {"--realtime-priority", std::to_string(priority)});
    if (!lockstep && priority != 0 && o.realtime_priorities.cpu_wakeup_latency_us)
      argv.insert(argv.end(), {"--cpu-wakeup-latency-us", std::to_string(*o.realtime_priorities.cpu_wakeup_latency_us)});
    if (!lockstep && nice != 0) argv.insert(argv.end(), {"--nice", std::to_string(nice)});
    if (!lockstep && !cpus.empty()) argv.insert(argv.end(), {"--cpus", cpus});
    return argv;
  };
  // Real time: the simulator on the last CPU the launcher may use, the robot nodes on the others.
  std::string simulator_cpus, node_cpus;
  cpu_set_t allowed;
  if (!lockstep && o.realtime_priorities.split_cpus && sched_getaffinity(0, sizeof allowed, &allowed) == 0 &&
      CPU_COUNT(&allowed) >= 2) {
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (!CPU_ISSET(cpu, &allowed)) continue;
      if (!simulator_cpus.empty()) node_cpus += (node_cpus.empty() ? "" : ",") + simulator_cpus;
      simulator_cpus = std::to_string(cpu);
    }
  }
  auto child = [&](const std::string& name, std::vector<std::string> argv) {
    return ChildSpec{name, std::move(argv), env, (o.out_dir / "logs" / (name + ".log")).string()};
  };

  ProcessGroup group;
  std::map<std::string, pid_t> pids;
  std::map<std::string, ChildSpec> specs;  // every child's command line, for scheduled (re)starts
  auto start = [&](const ChildSpec& spec) {
    specs[spec.name] = spec;
    if (std::find(o.deferred.begin(), o.deferred.end(), spec.name) != o.deferred.end()) return;
    pids[spec.name] = group.Start(spec);
  };
  const std::string header = "# written by swarmcare run for this run; see robot_node.proto\n";
  // Supervisors first: lockstep nodes wait for their assignment before tick 1.
  if (o.supervisor) {
    for (const SupervisorPlan& plan : PlanSupervisors(setup, o.standby_supervisor)) {
      const auto file = o.out_dir / "config" / (plan.name + ".pbtxt");
      WriteText(file, plan.config, "# written by swarmcare run for this run; see supervisor.proto\n");
      std::vector<std::string> argv{o.executables.supervisor, "--config", file.string(), "--domain",
                                    domain, "--log-level", o.log_level};
      if (lockstep) argv.push_back("--lockstep");
      start(child(plan.name, with_priority(argv, 0, o.realtime_priorities.supervisor_nice)));
    }
  }
  for (const RobotPlan& plan : PlanNodes(setup, o.supervisor)) {
    const std::string id = std::to_string(plan.team_id) + "-" + std::to_string(plan.robot_id);
    const auto node_file = o.out_dir / "config" / ("robot-node-" + id + ".pbtxt");
    WriteText(node_file, plan.node, header);
    std::vector<std::string> argv{o.executables.robot_node, "--config", node_file.string(), "--domain",
                                  domain, "--log-level", o.log_level};
    if (lockstep) argv.push_back("--lockstep");
    start(child("robot-node-" + id, with_priority(argv, o.realtime_priorities.robot_node,
                                                  o.realtime_priorities.realtime_nice, node_cpus)));
    if (plan.with_perception) {
      const auto perception_file = o.out_dir / "config" / ("perception-" + id + ".pbtxt");
      WriteText(perception_file, plan.perception, header);
      std::vector<std::string> pargv{o.executables.perception, "--config", perception_file.string(),
                                     "--domain", domain, "--log-level", o.log_level};
      if (lockstep) pargv.push_back("--lockstep");
      start(child("perception-" + id, with_priority(pargv, o.realtime_priorities.perception,
                                                    o.realtime_priorities.perception_nice)));
    }
  }
  std::vector<std::string> sim_argv{o.executables.simulator, "--domain", domain, "--out",
                                    o.out_dir.string(), "--log-level", o.log_level,
                                    "--mode", lockstep ? "lockstep" : "realtime"};
  if (!o.scenario.empty()) {
    sim_argv.insert(sim_argv.end(), {"--scenario", o.scenario});
  } else {
    sim_argv.insert(sim_argv.end(), {"--teams", std::to_string(o.teams), "--kinect", o.kinect});
  }
  if (o.duration_s) sim_argv.insert(sim_argv.end(), {"--duration", std::to_string(*o.duration_s)});
  if (o.seed) sim_argv.insert(sim_argv.end(), {"--seed", std::to_string(*o.seed)});
  const pid_t sim_pid = group.Start(child("simulator", with_priority(sim_argv, o.realtime_priorities.simulator,
                                                                     o.realtime_priorities.realtime_nice, simulator_cpus)));
  pids["simulator"] = sim_pid;
  spdlog::info("started {} processes; logs in {}", pids.size(), (o.out_dir / "logs").string());
  if (o.on_started) o.on_started(group, pids);
  const auto started = std::chrono::steady_clock::now();
  std::vector<bool> sent(o.signals.size(), false);
  std::vector<bool> started_again(o.starts.size(), false);

  while (true) {
    for (std::size_t i = 0; i < o.signals.size(); ++i) {
      if (sent[i] || std::chrono::steady_clock::now() - started < o.signals[i].after) continue;
      const auto it = pids.find(o.signals[i].child);
      if (it == pids.end()) throw std::invalid_argument("no child named " + o.signals[i].child);
      spdlog::info("sending signal {} to {}", o.signals[i].signal, o.signals[i].child);
      group.Signal(it->second, o.signals[i].signal);
      sent[i] = true;
    }
    for (std::size_t i = 0; i < o.starts.size(); ++i) {
      if (started_again[i] || std::chrono::steady_clock::now() - started < o.starts[i].after) continue;
      const auto it = specs.find(o.starts[i].child);
      if (it == specs.end()) throw std::invalid_argument("no child named " + o.starts[i].child);
      if (const auto running = pids.find(it->first); running != pids.end() && group.Running(running->second))
        throw std::logic_error(it->first + " is still running; kill it before restarting it");
      const bool restart = pids.count(it->first) != 0;
      spdlog::info("{} {}", restart ? "restarting" : "starting", it->first);
      it->second.append_log = restart;
      // A restarted robot node is not where the robot was docked: it starts from its RFID fixes.
      if (restart && it->first.rfind("robot-node-", 0) == 0 &&
          std::find(it->second.argv.begin(), it->second.argv.end(), "--forget-initial-pose") == it->second.argv.end())
        it->second.argv.push_back("--forget-initial-pose");
      pids[it->first] = group.Start(it->second);
      started_again[i] = true;
    }
    if (stop_requested && stop_requested()) {
      result.exit_code = 130;
      result.message = "interrupted";
      break;
    }
    const auto exit = group.WaitAny(std::chrono::milliseconds(100));
    if (!exit) continue;
    result.exits.push_back(*exit);
    if (exit->name == "simulator") {
      result.exit_code = exit->signaled ? 128 + exit->signal : exit->exit_code;
      if (result.exit_code != 0) result.message = "the simulator " + exit->Describe();
      break;
    }
    if (std::find(o.may_exit.begin(), o.may_exit.end(), exit->name) != o.may_exit.end()) {
      spdlog::info("{} {} (expected)", exit->name, exit->Describe());
      continue;
    }
    // Any other child ending before the simulator is a failure of the run.
    result.exit_code = 1;
    result.message = exit->name + " " + exit->Describe() + " during the run (log: " +
                     (o.out_dir / "logs" / (exit->name + ".log")).string() + ")";
    spdlog::error("{}", result.message);
    break;
  }
  for (auto& e : group.StopAll()) result.exits.push_back(e);
  if (std::filesystem::exists(o.out_dir / "summary.json")) result.summary_path = o.out_dir / "summary.json";
  return result;
}

}  // namespace swarmcare::launcher
