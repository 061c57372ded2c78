// swarmcare-robot-node: one robot's pose estimate, safety logic and control over DDS.
// See include/swarmcare/robot_node/robot_node_core.h for topics and behaviour; --help for options.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/robot_node/robot_node_core.h"
#include "swarmcare/services/endpoint_options.h"
#include "swarmcare/services/lockstep.h"
#include "swarmcare/services/runtime.h"
#include "swarmcare/stability/analysis.h"

using namespace swarmcare;

namespace {

constexpr int kExitOk = 0, kExitBadConfig = 2, kExitUnstable = 3, kExitRuntime = 4;

int RunLockstep(robot_node::RobotNodeCore& core, transport::Bus& bus) {
  transport::ReaderOptions options = services::ReaderOptionsFor(/*lockstep=*/true);
  options.history_depth = 64;
  auto ticks = bus.CreateReader<msgs::SimTick>(transport::Partition::Simulation(), options);
  std::uint64_t done = 0;
  // Tick-1 outputs are volatile: first make sure the followers' pose readers are matched.
  const auto peers_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!core.WaitForPeers(std::chrono::milliseconds(100))) {
    if (services::StopRequested()) return kExitOk;
    if (std::chrono::steady_clock::now() > peers_deadline) {
      spdlog::error("lockstep start-up: {} within 60 s",
                    core.assignment().epoch == 0
                        ? "no role assignment from the supervisor"
                        : "the followers' RobotPose readers did not match");
      return kExitRuntime;
    }
  }
  while (!services::StopRequested()) {
    if (!ticks->WaitForData(std::chrono::milliseconds(100))) continue;
    std::vector<std::uint64_t> pending;
    for (const auto& t : ticks->Take()) pending.push_back(t.data.sim_tick);
    std::sort(pending.begin(), pending.end());
    for (std::uint64_t tick : pending) {
      if (tick <= done) continue;
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (!core.InputsReady(tick)) {
        if (services::StopRequested()) return kExitOk;
        if (std::chrono::steady_clock::now() > give_up) {
          spdlog::error("tick {}: inputs still missing after 30 s; giving up", tick);
          return kExitRuntime;
        }
        if (transport::ReaderBase* missing = core.MissingInput(tick))
          missing->WaitForData(std::chrono::milliseconds(50));
      }
      core.Step(services::TickTimeNs(tick), tick);
      done = tick;
    }
  }
  return kExitOk;
}

int RunRealTime(robot_node::RobotNodeCore& core) {
  // Event-driven: a control step as soon as new encoder data of this robot arrives (100 Hz from
  // the drivers or the simulator; a teammate's encoders wake the reader too but do not step), and
  // a fallback step 12.5 ms after the previous step's start when none came. The 100 Hz deadline
  // (no step more than 15 ms after the previous: RobotStatus.missed_control_deadlines) is thus
  // kept by this node's own clock, with 2.5 ms for its wake-up, whatever the jitter of its inputs;
  // a fallback step runs the controller on the newest inputs there are (stale ones still lead to
  // a protective stop well within the 150 ms target). A late sample still gets its own step when
  // it arrives, so the command rate exceeds 100 Hz by the late samples only (bench/scale: with
  // the fallback at 10 ms after the step's end the loop ran at 130 Hz; at 15 ms every sample more
  // than 5 ms late was a missed deadline).
  constexpr auto kFallbackAfter = services::kTickPeriod * 5 / 4;
  std::uint64_t fallback_steps = 0;
  auto next = std::chrono::steady_clock::now();
  while (!services::StopRequested()) {
    const auto now = std::chrono::steady_clock::now();
    const auto wait = next > now ? next - now : std::chrono::nanoseconds(0);
    const bool data = core.trigger()->WaitForData(std::chrono::duration_cast<std::chrono::nanoseconds>(wait));
    const bool own_encoders = data && core.NewOwnEncoders(services::RealtimeNowNs());
    const auto step_start = std::chrono::steady_clock::now();
    if (!own_encoders && step_start < next) continue;
    if (!own_encoders) ++fallback_steps;
    core.Step(services::RealtimeNowNs(), 0);
    next = step_start + kFallbackAfter;
  }
  spdlog::info("real time: {} of {} control steps were fallback steps (no new encoder sample within "
               "12.5 ms), {} missed 100 Hz deadlines",
               fallback_steps, core.status().control_cycles, core.status().missed_control_deadlines);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmcare robot node: pose estimate (RFID + odometry), protective stop and the "
               "paper's controller for one robot, over DDS"};
  std::string node_config_path;
  std::optional<std::uint32_t> team, robot_id, leader;
  std::string role;
  bool lockstep = false, allow_unstable = false, forget_initial_pose = false;
  services::CommonOptions common;
  app.add_option("-c,--config", node_config_path, "Node configuration (.pbtxt, robot_node.proto)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--team", team, "Override team_id");
  app.add_option("--robot-id", robot_id, "Override robot_id");
  app.add_option("--role", role, "Override role")->check(CLI::IsMember({"leader", "follower"}));
  app.add_option("--leader", leader, "Override leader_robot_id (followers)");
  app.add_flag("--lockstep", lockstep, "Run on the simulator's ticks (services/common lockstep.h)");
  app.add_flag("--forget-initial-pose", forget_initial_pose,
               "Ignore initial_x_m/y_m/heading: start from the first RFID fix (a node restarted "
               "mid-run is not where the robot was docked)");
  app.add_flag("--allow-unstable-gains", allow_unstable,
               "Start even if the stability check calls the configured gains unstable");
  services::AddCommonOptions(&app, &common);
  CLI11_PARSE(app, argc, argv);

  try {
    services::SetUpLogging("robot-node", common.log_level);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadConfig;
  }

  robot_node::NodeSettings settings;
  config::RobotConfig robot;
  try {
    config::RobotNodeConfig node;
    config::ParseTextFile(node_config_path, &node);
    if (team) node.set_team_id(*team);
    if (robot_id) node.set_robot_id(*robot_id);
    if (!role.empty()) node.set_role(role == "leader" ? config::LEADER : config::FOLLOWER);
    if (leader) node.set_leader_robot_id(*leader);
    if (auto problems = config::CheckFieldRules(node, node_config_path); !problems.empty())
      throw config::ConfigError(problems);
    std::filesystem::path robot_path = node.has_robot_config()
                                           ? std::filesystem::path(node.robot_config())
                                           : std::filesystem::path(config::DefaultRobotConfigPath());
    if (robot_path.is_relative())
      robot_path = std::filesystem::path(node_config_path).parent_path() / robot_path;
    robot = config::LoadRobotConfig(robot_path.string());
    settings = robot_node::MakeNodeSettings(node, robot, node_config_path);
    settings.lockstep = lockstep;
    if (forget_initial_pose) settings.initial_pose.reset();
  } catch (const config::ConfigError& e) {
    spdlog::error("invalid configuration:\n{}", e.what());
    return kExitBadConfig;
  }

  // Refuse gains the stability tool calls unstable anywhere in the envelope (issue 4).
  stability::EnvelopeSpec envelope;
  envelope.max_speed_mps = robot.limits().max_speed_mps();
  const stability::EnvelopeResult verdict =
      stability::AnalyzeEnvelope(config::ToStabilityParams(robot), envelope);
  if (verdict.unstable > 0) {
    const auto& w = verdict.least_stable;
    spdlog::log(allow_unstable ? spdlog::level::warn : spdlog::level::err,
                "stability check: {} of {} operating points unstable (e.g. W = {:.3f} m, v0 = {:.2f} "
                "m/s: {}); see `swarmcare stability --config ...`",
                verdict.unstable, verdict.stable + verdict.unstable + verdict.no_verdict,
                w.point.corridor_half_width_m, w.point.speed_mps, w.reason);
    if (!allow_unstable) return kExitUnstable;
  } else {
    spdlog::info("stability check: all {} operating points of the envelope stable", verdict.stable);
  }

  services::InstallStopSignals();
  try {
    auto bus = services::CreateDdsBus(common, "robot-node-" + std::to_string(settings.robot_id));
    services::RateLimitedLog drops;
    robot_node::RobotNodeCore core(*bus, settings,
                                   [&](transport::TopicId topic, robot_node::DropReason reason,
                                       const std::string& what) {
                                     const std::string name(transport::TopicOf(topic).topic_name);
                                     drops.Warn(name + robot_node::ToString(reason),
                                                "dropped " + name + " sample (" +
                                                    robot_node::ToString(reason) + "): " + what);
                                   });
    spdlog::info("team {} robot {} as {}, {} mode", settings.team_id, settings.robot_id,
                 settings.supervised ? std::string("the supervisor assigns (waiting for a role)")
                 : settings.role == robot_node::Role::kLeader
                     ? std::string("leader")
                     : "follower of robot " + std::to_string(settings.leader_robot_id),
                 lockstep ? "lockstep" : "real-time");
    const int code = lockstep ? RunLockstep(core, *bus) : RunRealTime(core);
    const auto& d = core.status().dropped;
    spdlog::info("stopping after {} control cycles; dropped inputs: {} non-finite, {} out of range, "
                 "{} wrong size, {} stale, {} out of order",
                 core.status().control_cycles, d.non_finite, d.out_of_range, d.wrong_size, d.stale,
                 d.out_of_order);
    return code;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitRuntime;
  }
}
