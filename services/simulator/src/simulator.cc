#include "swarmcare/simulator/simulator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>
#include <utility>

#include "swarmcare/report/report.h"
#include "swarmcare/services/lockstep.h"

namespace swarmcare::simulator {

namespace {

using services::IsDue;
using services::LockstepInput;
using SteadyClock = std::chrono::steady_clock;

// The plant runs at 1 kHz: ten RK4 steps per 10 ms tick.
constexpr int kPlantStepsPerTick = 10;
constexpr double kPlantStepS = 1e-3;
// RK4's stability limit on the negative real axis is λ·h ≈ 2.785; kept a margin below it.
constexpr double kMaxPoleTimesPlantStep = 2.5;
constexpr double kTickPeriodS = static_cast<double>(services::kTickPeriodNs) * 1e-9;
constexpr std::int64_t kPlantStepNs = 1'000'000;
// Real time: Kinect at its nominal 30 Hz (lockstep uses every third tick instead).
constexpr std::int64_t kKinectRateHz = 30;

bool IsPowerOfTen(std::uint64_t n) {
  while (n >= 10 && n % 10 == 0) n /= 10;
  return n == 1;
}

std::string RobotName(std::uint32_t team_id, std::uint32_t robot_id) {
  return "team " + std::to_string(team_id) + " robot " + std::to_string(robot_id);
}

std::int64_t ToNs(SteadyClock::duration d) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(d).count();
}

}  // namespace

const char* OutcomeName(RunResult::Outcome outcome) {
  switch (outcome) {
    case RunResult::Outcome::kCompleted: return "completed";
    case RunResult::Outcome::kStopped: return "stopped";
    case RunResult::Outcome::kReplyTimeout: return "reply-timeout";
  }
  return "?";
}

struct Simulator::TeamWriters {  // team-scoped topics
  std::unique_ptr<transport::Writer<msgs::PersonPose>> person_pose;
  std::unique_ptr<transport::Writer<msgs::RfidFix>> rfid;
  std::uint32_t robot_count = 0;
};

struct Simulator::RobotWriters {  // robot-scoped topics (the robot's own partition)
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  std::unique_ptr<transport::Writer<msgs::WheelEncoders>> encoders;
  std::unique_ptr<transport::Writer<msgs::ProximityRanges>> proximity;
  std::unique_ptr<transport::Writer<msgs::DepthFrame>> depth;
};

Simulator::Simulator(const SimulationSetup& setup, transport::Bus& bus, SimulatorOptions options)
    : world_(setup), bus_(bus), options_(options) {
  // RK4 is stable on a decaying mode e^(−λt) only while λ·h < 2.78: a robot configuration whose
  // motor damping is large against its inertias makes eq 5 stiffer than the 1 ms plant step can
  // follow, and the wheel speeds blow up (a fuzzed configuration at the damping rule's maximum
  // did). Refused here, naming the file.
  for (std::size_t i = 0, k = 0; k < world_.setup().teams.size(); ++k) {
    for (const RobotSetup& robot : world_.setup().teams[k].robots) {
      const Eigen::Matrix3d a = dynamics::Eq5(world_.robot(i++).body).A;
      const double fastest = std::max(std::abs(a(0, 0)), std::abs(a(2, 2)));  // the decay rates of v and φ̇
      if (!(fastest * kPlantStepS <= kMaxPoleTimesPlantStep)) {
        std::ostringstream what;
        what << robot.config_path << ": eq 5 is too stiff for the simulator's 1 ms plant step (its fastest mode decays at "
             << std::llround(fastest) << " 1/s, at most " << std::llround(kMaxPoleTimesPlantStep / kPlantStepS)
             << " 1/s): lower body.motor_damping_nms_per_rad or raise the inertias";
        throw std::invalid_argument(what.str());
      }
    }
  }
  const bool lockstep = setup.mode == SimulationMode::kLockstep;
  transport::WriterOptions depth_options;
  // Lockstep: a depth frame of tick k must arrive (the node waits for its scan); reliable and
  // keep-last-1 cannot queue stale frames, since the next one is published only after tick k.
  if (lockstep) depth_options.reliability = transport::Reliability::kReliable;
  for (const TeamSetup& team : world_.setup().teams) {
    auto writers = std::make_unique<TeamWriters>();
    const transport::Partition partition = transport::Partition::Team(team.team_id);
    writers->person_pose = bus_.CreateWriter<msgs::PersonPose>(partition);
    writers->rfid = bus_.CreateWriter<msgs::RfidFix>(partition);
    writers->robot_count = static_cast<std::uint32_t>(team.robots.size());
    team_writers_.push_back(std::move(writers));
    // World robot index order: team by team, robot by robot (SimulatedWorld).
    for (const RobotSetup& robot : team.robots) {
      auto own = std::make_unique<RobotWriters>();
      const transport::Partition robot_partition = transport::Partition::Robot(team.team_id, robot.robot_id);
      own->team_id = team.team_id;
      own->robot_id = robot.robot_id;
      own->encoders = bus_.CreateWriter<msgs::WheelEncoders>(robot_partition);
      own->proximity = bus_.CreateWriter<msgs::ProximityRanges>(robot_partition);
      own->depth = bus_.CreateWriter<msgs::DepthFrame>(robot_partition, depth_options);
      robot_writers_.push_back(std::move(own));
    }
  }
  for (std::size_t t = 0; t < world_.setup().teams.size(); ++t) {
    for (std::size_t r = 0; r < world_.setup().teams[t].robots.size(); ++r) {
      team_index_of_robot_.push_back(t);
    }
  }
  if (lockstep) tick_writer_ = bus_.CreateWriter<msgs::SimTick>(transport::Partition::Simulation());

  transport::ReaderOptions reader_options;
  reader_options.history_depth = 16;
  if (lockstep) {
    // Simulated time is not wall time: no wall-clock deadline or lease (bus.h).
    reader_options.deadline = transport::kInfinite;
    reader_options.liveliness_lease = transport::kInfinite;
  }
  command_reader_ =
      bus_.CreateReader<msgs::WheelCommand>(transport::Partition::AllTeams(), reader_options);
  status_reader_ =
      bus_.CreateReader<msgs::RobotStatus>(transport::Partition::AllTeams(), reader_options);
  pending_status_.resize(world_.robot_count());
  recorded_status_.resize(world_.robot_count());

  const std::size_t robots = world_.robot_count();
  replied_.assign(robots, true);  // tick 0 needs no reply
  last_stamp_ns_.assign(robots, std::numeric_limits<std::int64_t>::min());
  last_accept_steady_ns_.assign(robots, 0);
  ground_truth_every_ticks_ =
      static_cast<std::uint64_t>(std::llround(100.0 / world_.setup().ground_truth_rate_hz));
  ground_truth_.rate_hz = world_.setup().ground_truth_rate_hz;
  Record(0, 0.0);
}

Simulator::~Simulator() = default;

std::string Simulator::WaitForNodes(std::chrono::nanoseconds timeout, bool expect_perception) {
  const auto deadline = SteadyClock::now() + timeout;
  auto remaining = [&] {
    return std::max(std::chrono::nanoseconds(0),
                    std::chrono::duration_cast<std::chrono::nanoseconds>(deadline -
                                                                         SteadyClock::now()));
  };
  std::string missing;
  const auto robots = static_cast<std::uint32_t>(world_.robot_count());
  if (!command_reader_->WaitForWriters(robots, remaining())) {
    missing += "WheelCommand writers: " + std::to_string(command_reader_->Status().matched_writers) +
               " of " + std::to_string(robots) + "; ";
  }
  for (std::size_t t = 0; t < team_writers_.size(); ++t) {
    TeamWriters& w = *team_writers_[t];
    const std::string team = "team " + std::to_string(world_.setup().teams[t].team_id);
    if (!w.rfid->WaitForReaders(w.robot_count, remaining())) {
      missing += team + " RfidFix readers: " + std::to_string(w.rfid->MatchedReaders()) + " of " +
                 std::to_string(w.robot_count) + "; ";
    }
  }
  for (const auto& own : robot_writers_) {
    const std::string robot =
        "robot " + std::to_string(own->team_id) + "-" + std::to_string(own->robot_id);
    auto check = [&](transport::WriterBase& writer, const char* topic) {
      if (!writer.WaitForReaders(1, remaining())) missing += robot + " " + topic + " has no reader; ";
    };
    check(*own->encoders, "WheelEncoders");
    check(*own->proximity, "ProximityRanges");
    if (expect_perception && world_.setup().kinect_enabled) check(*own->depth, "DepthFrame");
  }
  return missing;
}

// ---- publishing -------------------------------------------------------------------------------

void Simulator::PublishEncoders(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns,
                                double stamp_s) {
  msgs::WheelEncoders m = world_.ReadEncoders(index, stamp_s, kTickPeriodS);
  m.stamp_ns = stamp_ns;
  m.sim_tick = tick;
  robot_writers_[index]->encoders->Write(m);
}

void Simulator::PublishProximity(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns) {
  msgs::ProximityRanges m = world_.ReadProximity(index);
  m.stamp_ns = stamp_ns;
  m.sim_tick = tick;
  robot_writers_[index]->proximity->Write(m);
}

void Simulator::PublishRfid(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns,
                            double stamp_s) {
  TeamWriters& writers = *team_writers_[team_index_of_robot_[index]];
  msgs::RfidFix self = world_.ReadRfidSelf(index, stamp_s);
  self.stamp_ns = stamp_ns;
  self.sim_tick = tick;
  writers.rfid->Write(self);
  msgs::RfidFix person = world_.ReadRfidPerson(index, stamp_s);
  person.stamp_ns = stamp_ns;
  person.sim_tick = tick;
  writers.rfid->Write(person);
}

void Simulator::PublishDepth(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns,
                             double stamp_s) {
  world_.RenderDepth(index, stamp_s, &depth_message_);
  depth_message_.stamp_ns = stamp_ns;
  depth_message_.sim_tick = tick;
  // Given up to the bus: in-process the frame moves to its perception service instead of being
  // copied (RenderDepth refills the message's buffer next time).
  robot_writers_[index]->depth->Write(std::move(depth_message_));
}

void Simulator::PublishPersonPoses(std::uint64_t tick, std::int64_t stamp_ns) {
  for (std::size_t t = 0; t < team_writers_.size(); ++t) {
    msgs::PersonPose m = world_.PersonPoseOf(t);
    m.stamp_ns = stamp_ns;
    m.sim_tick = tick;
    team_writers_[t]->person_pose->Write(m);
  }
}

void Simulator::PublishDueSamples(std::uint64_t tick, std::int64_t stamp_ns, double stamp_s) {
  const bool kinect_enabled = world_.setup().kinect_enabled;
  for (std::size_t i = 0; i < world_.robot_count(); ++i) {
    if (IsDue(LockstepInput::kWheelEncoders, tick)) PublishEncoders(i, tick, stamp_ns, stamp_s);
    if (IsDue(LockstepInput::kProximity, tick)) PublishProximity(i, tick, stamp_ns);
    if (IsDue(LockstepInput::kRfid, tick)) PublishRfid(i, tick, stamp_ns, stamp_s);
    if (kinect_enabled && IsDue(LockstepInput::kDepthFrame, tick)) {
      PublishDepth(i, tick, stamp_ns, stamp_s);
    }
  }
  if (IsDue(LockstepInput::kPersonPose, tick)) PublishPersonPoses(tick, stamp_ns);
}

// MetricsRecording converts the recorded enums by number.
static_assert(static_cast<int>(msgs::kRobotModeCount) == metrics::kRobotModeCount);
static_assert(static_cast<int>(msgs::kStopCauseCount) == metrics::kStopCauseCount);
static_assert(static_cast<int>(msgs::StopCause::kKinectSector) == static_cast<int>(metrics::StopCause::kKinectSector));

void Simulator::Record(std::uint64_t tick, double time_s) {
  if (!options_.record_ground_truth) return;
  GroundTruthFrame frame = world_.Snapshot(tick, time_s);
  if (status_reader_) {
    for (const auto& sample : status_reader_->Take()) {
      const msgs::RobotStatus& st = sample.data;
      if (static_cast<std::uint32_t>(st.mode) >= msgs::kRobotModeCount ||
          static_cast<std::uint32_t>(st.role) >= msgs::kRobotRoleCount ||
          static_cast<std::uint32_t>(st.stop_reason) >= msgs::kStopReasonCount ||
          static_cast<std::uint32_t>(st.stop_cause) >= msgs::kStopCauseCount) {
        if (IsPowerOfTen(++dropped_statuses_))
          spdlog::warn("dropped RobotStatus from {} (sim_tick {}): an unknown mode, role, stop reason or "
                       "stop cause [{} dropped]",
                       RobotName(st.team_id, st.robot_id), st.sim_tick, dropped_statuses_);
        continue;
      }
      const int index = world_.RobotIndex(sample.data.team_id, sample.data.robot_id);
      if (index >= 0) pending_status_[static_cast<std::size_t>(index)].push_back(sample.data);
    }
  }
  const bool lockstep = world_.setup().mode == SimulationMode::kLockstep;
  for (std::size_t i = 0; i < pending_status_.size(); ++i) {
    // Lockstep: a status of tick j is published before the reply of tick j, but over DDS on
    // another writer, which orders nothing across writers; it is used from frame j + 10 on (the
    // status period: ten more round trips later it is certainly here), so the recorded modes are
    // the same in every run, as processes or in one process.
    auto& pending = pending_status_[i];
    const std::uint64_t delay = TicksPerSample(LockstepInput::kRobotStatus);
    auto usable = [&](const msgs::RobotStatus& st) { return !lockstep || st.sim_tick + delay <= tick; };
    for (const msgs::RobotStatus& st : pending) {
      if (usable(st) && (!recorded_status_[i] || st.sim_tick >= recorded_status_[i]->sim_tick)) {
        recorded_status_[i] = st;
      }
    }
    pending.erase(std::remove_if(pending.begin(), pending.end(), usable), pending.end());
    if (recorded_status_[i]) {
      RobotTruth& truth = frame.robots[i];
      truth.status_known = true;
      truth.mode = recorded_status_[i]->mode;
      truth.role = recorded_status_[i]->role;
      truth.stop_reason = recorded_status_[i]->stop_reason;
      truth.stop_cause = recorded_status_[i]->stop_cause;
    }
  }
  ground_truth_.frames.push_back(std::move(frame));
}

// ---- commands ---------------------------------------------------------------------------------

void Simulator::CountDrop(DropReason reason, const msgs::WheelCommand& command,
                          const char* detail) {
  std::uint64_t* counter = nullptr;
  switch (reason) {
    case DropReason::kNonFinite: counter = &counters_.non_finite; break;
    case DropReason::kOutOfRange: counter = &counters_.out_of_range; break;
    case DropReason::kUnknownRobot: counter = &counters_.unknown_robot; break;
    case DropReason::kOutOfOrder: counter = &counters_.out_of_order; break;
  }
  ++*counter;
  // Rate limit without a clock (lockstep reads none): the 1st, 10th, 100th, ... of each reason.
  if (IsPowerOfTen(*counter)) {
    spdlog::warn("dropped WheelCommand from {} (sim_tick {}): {} [{} dropped for this reason]",
                 RobotName(command.team_id, command.robot_id), command.sim_tick, detail, *counter);
  }
}

int Simulator::CheckCommand(const msgs::WheelCommand& command) {
  const int index = world_.RobotIndex(command.team_id, command.robot_id);
  if (index < 0) {
    CountDrop(DropReason::kUnknownRobot, command, "no such robot in this simulation");
    return -1;
  }
  if (!std::isfinite(command.left_voltage_v) || !std::isfinite(command.right_voltage_v)) {
    CountDrop(DropReason::kNonFinite, command, "non-finite voltage");
    return -1;
  }
  const double limit_v = world_.robot(static_cast<std::size_t>(index)).max_voltage_v;
  if (std::abs(command.left_voltage_v) > limit_v || std::abs(command.right_voltage_v) > limit_v) {
    CountDrop(DropReason::kOutOfRange, command, "voltage beyond limits.max_voltage_v");
    return -1;
  }
  const auto i = static_cast<std::size_t>(index);
  if (world_.setup().mode == SimulationMode::kLockstep) {
    if (command.sim_tick != tick_ || replied_[i]) {
      CountDrop(DropReason::kOutOfOrder, command,
                replied_[i] ? "not the awaited tick or a repeated reply" : "not the awaited tick");
      return -1;
    }
  } else if (command.stamp_ns <= last_stamp_ns_[i]) {
    CountDrop(DropReason::kOutOfOrder, command, "stamp_ns not newer than the last command");
    return -1;
  }
  return index;
}

bool Simulator::PollReplies() {
  for (const auto& sample : command_reader_->Take()) {
    const msgs::WheelCommand& command = sample.data;
    const int index = CheckCommand(command);
    if (index < 0) continue;
    const auto i = static_cast<std::size_t>(index);
    ++counters_.accepted;
    world_.SetVoltages(i, {command.right_voltage_v, command.left_voltage_v});
    replied_[i] = true;
    last_stamp_ns_[i] = command.stamp_ns;
    last_accept_steady_ns_[i] = realtime_now_steady_ns_;
  }
  return std::all_of(replied_.begin(), replied_.end(), [](bool r) { return r; });
}

ReplyWait Simulator::AwaitReplies(std::chrono::nanoseconds timeout) {
  const auto deadline = SteadyClock::now() + timeout;
  ReplyWait wait;
  while (true) {
    if (PollReplies()) {
      wait.complete = true;
      return wait;
    }
    const auto now = SteadyClock::now();
    if (Stopping() || now >= deadline) break;
    // Short slices so a stop request is seen promptly.
    const auto slice = std::min<std::chrono::nanoseconds>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now),
        std::chrono::milliseconds(100));
    command_reader_->WaitForData(slice);
  }
  for (std::size_t i = 0; i < replied_.size(); ++i) {
    if (!replied_[i]) {
      const SimulatedRobot& robot = world_.robot(i);
      wait.missing.push_back(RobotName(robot.team_id, robot.robot_id));
    }
  }
  return wait;
}

bool Simulator::Stopping() const {
  return stop_requested_.load() || (options_.stop_requested && options_.stop_requested());
}

// ---- lockstep ---------------------------------------------------------------------------------

std::uint64_t Simulator::AdvanceTick() {
  if (world_.setup().mode != SimulationMode::kLockstep) {
    throw std::logic_error("AdvanceTick: the simulation is not in lockstep mode");
  }
  if (!std::all_of(replied_.begin(), replied_.end(), [](bool r) { return r; })) {
    throw std::logic_error("AdvanceTick: tick " + std::to_string(tick_) +
                           " still awaits WheelCommands");
  }
  // 1. Plants from t_{k-1} to t_k at 1 kHz, holding the commands of tick k-1.
  for (int step = 0; step < kPlantStepsPerTick; ++step) world_.StepPlants(kPlantStepS);
  // 2. People to t_k.
  world_.StepPeople(kTickPeriodS);
  const std::uint64_t k = ++tick_;
  std::fill(replied_.begin(), replied_.end(), false);
  const std::int64_t stamp_ns = services::TickTimeNs(k);
  const double stamp_s = static_cast<double>(stamp_ns) * 1e-9;
  if (k % ground_truth_every_ticks_ == 0) Record(k, stamp_s);
  // 3. The samples due at k; 4. SimTick k.
  PublishDueSamples(k, stamp_ns, stamp_s);
  msgs::SimTick tick;
  tick.simulation_id = world_.setup().simulation_id;
  tick.stamp_ns = stamp_ns;
  tick.sim_tick = k;
  tick.sim_time_ns = stamp_ns;
  tick.tick_period_ns = services::kTickPeriodNs;
  tick_writer_->Write(tick);
  return k;
}

RunResult Simulator::RunLockstep() {
  RunResult result;
  const auto total_ticks =
      static_cast<std::uint64_t>(std::llround(world_.setup().duration_s / kTickPeriodS));
  spdlog::info("lockstep run '{}': {} ticks ({} s simulated), {} robots", world_.setup().name,
               total_ticks, world_.setup().duration_s, world_.robot_count());
  while (tick_ < total_ticks) {
    if (Stopping()) {
      result.outcome = RunResult::Outcome::kStopped;
      break;
    }
    const std::uint64_t k = AdvanceTick();
    const ReplyWait wait = AwaitReplies(options_.reply_timeout);
    if (!wait.complete) {
      if (Stopping()) {
        result.outcome = RunResult::Outcome::kStopped;
      } else {
        result.outcome = RunResult::Outcome::kReplyTimeout;
        std::string names;
        for (const auto& name : wait.missing) names += (names.empty() ? "" : ", ") + name;
        result.message = "no WheelCommand for tick " + std::to_string(k) + " within " +
                         std::to_string(std::chrono::duration<double>(options_.reply_timeout).count()) +
                         " s from " + names;
        spdlog::error("{}", result.message);
      }
      break;
    }
    if (k % 1000 == 0) spdlog::debug("tick {} ({} s simulated)", k, static_cast<double>(k) * kTickPeriodS);
  }
  // Ticks whose replies all arrived.
  result.ticks = std::all_of(replied_.begin(), replied_.end(), [](bool r) { return r; })
                     ? tick_
                     : tick_ - 1;
  result.simulated_s = static_cast<double>(tick_) * kTickPeriodS;
  return result;
}

// ---- real time --------------------------------------------------------------------------------

RunResult Simulator::RunRealTime() {
  if (world_.setup().mode != SimulationMode::kRealTime) {
    throw std::logic_error("RunRealTime: the simulation is not in real-time mode");
  }
  RunResult result;
  const auto total_steps =
      static_cast<std::int64_t>(std::llround(world_.setup().duration_s / kPlantStepS));
  const auto start = SteadyClock::now();
  const std::int64_t realtime_origin_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::system_clock::now().time_since_epoch())
          .count();
  const std::int64_t command_timeout_ns = options_.command_timeout.count();
  std::vector<bool> watchdog_tripped(world_.robot_count(), false);
  // 30 Hz Kinect frames, robot i's shifted by i/robots of a frame period so that the renders
  // (the dominant cost) spread over the period instead of stalling one 1 ms step.
  const auto robot_count = static_cast<std::int64_t>(world_.robot_count());
  std::vector<std::int64_t> frame_offset_steps(world_.robot_count());
  std::vector<std::int64_t> next_frame(world_.robot_count(), 0);
  std::vector<std::int64_t> next_frame_step(world_.robot_count());
  for (std::int64_t i = 0; i < robot_count; ++i) {
    frame_offset_steps[static_cast<std::size_t>(i)] =
        10 + i * (1000 / kKinectRateHz) / std::max<std::int64_t>(robot_count, 1);
    next_frame_step[static_cast<std::size_t>(i)] = frame_offset_steps[static_cast<std::size_t>(i)];
  }
  spdlog::info("real-time run '{}': {} s, {} robots", world_.setup().name,
               world_.setup().duration_s, world_.robot_count());

  std::int64_t n = 1;
  for (; n <= total_steps; ++n) {
    if (Stopping()) {
      result.outcome = RunResult::Outcome::kStopped;
      break;
    }
    // Step n integrates ((n-1) ms, n ms]. The ten 1 kHz steps of a 10 ms tick run together once
    // the tick's end has come (one wake-up per tick instead of per step: on a shared 2-core
    // machine the 1 kHz wake-ups left the simulator queued behind the nodes for a third of the
    // time, bench/scale). Commands are held over the tick (zero-order hold, as in lockstep); the
    // nodes' PI runs at 100 Hz, so no command is lost.
    const std::int64_t tick_end_ms = ((n - 1) / kPlantStepsPerTick + 1) * kPlantStepsPerTick;
    const auto due = start + std::chrono::milliseconds(tick_end_ms);
    if ((n - 1) % kPlantStepsPerTick == 0) {
      std::this_thread::sleep_until(due);
      const double lag_s = std::chrono::duration<double>(SteadyClock::now() - due).count();
      if (lag_s > 1e-3) ++result.late_steps;
      result.max_lag_s = std::max(result.max_lag_s, lag_s);
      PollReplies();
    }

    realtime_now_steady_ns_ = ToNs(start + std::chrono::milliseconds(n) - start);
    for (std::size_t i = 0; i < world_.robot_count(); ++i) {
      const bool stale = realtime_now_steady_ns_ - last_accept_steady_ns_[i] > command_timeout_ns;
      if (stale && !watchdog_tripped[i]) {
        const SimulatedRobot& robot = world_.robot(i);
        if (robot.held_voltages.left_v != 0.0 || robot.held_voltages.right_v != 0.0) {
          spdlog::warn("{}: no valid WheelCommand for {} ms, motors off",
                       RobotName(robot.team_id, robot.robot_id), command_timeout_ns / 1'000'000);
        }
        world_.SetVoltages(i, {});
      }
      watchdog_tripped[i] = stale;
    }
    world_.StepPlants(kPlantStepS);

    const std::int64_t stamp_ns = realtime_origin_ns + n * kPlantStepNs;
    const double time_s = static_cast<double>(n) * kPlantStepS;
    if (n % kPlantStepsPerTick == 0) {
      const auto k = static_cast<std::uint64_t>(n / kPlantStepsPerTick);
      world_.StepPeople(kTickPeriodS);
      for (std::size_t i = 0; i < world_.robot_count(); ++i) {
        PublishEncoders(i, 0, stamp_ns, time_s);
        if (IsDue(LockstepInput::kProximity, k)) PublishProximity(i, 0, stamp_ns);
        if (IsDue(LockstepInput::kRfid, k)) PublishRfid(i, 0, stamp_ns, time_s);
      }
      if (IsDue(LockstepInput::kPersonPose, k)) PublishPersonPoses(0, stamp_ns);
      if (k % ground_truth_every_ticks_ == 0) Record(k, time_s);
      result.ticks = k;
    }
    for (std::size_t i = 0; i < world_.robot_count() && world_.setup().kinect_enabled; ++i) {
      if (n < next_frame_step[i]) continue;
      PublishDepth(i, 0, stamp_ns, time_s);
      ++next_frame[i];
      next_frame_step[i] = frame_offset_steps[i] + next_frame[i] * 1000 / kKinectRateHz;
    }
  }
  result.simulated_s = static_cast<double>(std::min(n - 1, total_steps)) * kPlantStepS;
  if (result.late_steps > 0) {
    spdlog::info("real-time run: {} of {} steps started more than 1 ms late (worst {:.1f} ms)",
                 result.late_steps, n - 1, result.max_lag_s * 1e3);
  }
  return result;
}

RunResult Simulator::Run() {
  return world_.setup().mode == SimulationMode::kLockstep ? RunLockstep() : RunRealTime();
}

// ---- results ----------------------------------------------------------------------------------

metrics::Recording Simulator::MetricsRecording(std::size_t team_index) const {
  const SimulationSetup& setup = world_.setup();
  const TeamSetup& team = setup.teams.at(team_index);
  std::vector<std::size_t> members;  // robot indices of this team, in team order
  for (std::size_t i = 0; i < world_.robot_count(); ++i) {
    if (team_index_of_robot_[i] == team_index) members.push_back(i);
  }
  metrics::Recording recording;
  metrics::RecordingInfo& info = recording.info;
  info.name = setup.name + " (seed " + std::to_string(setup.seed) + ", team " +
              std::to_string(team.team_id) + ")";
  info.robot_radius_m = world_.robot(members.front()).body_radius_m;
  info.robot_height_m = world_.robot(members.front()).body_height_m;
  info.person_radius_m = team.person_radius_m;
  for (const world::PedestrianSpec& spec : setup.passers_by) {
    info.passer_by_radius_m.push_back(spec.radius_m);
    info.passer_by_inattentive.push_back(spec.inattentive);
  }
  info.robot_count = static_cast<int>(members.size());
  info.passer_by_count = static_cast<int>(setup.passers_by.size());

  for (const GroundTruthFrame& frame : ground_truth_.frames) {
    metrics::Sample sample;
    sample.time_s = frame.time_s;
    for (const PersonTruth& p : frame.people) {
      if (p.passer_by_index >= 0) {
        sample.passers_by.push_back({{p.x_m, p.y_m}, {p.vx_mps, p.vy_mps}});
      } else if (p.team_id == team.team_id) {
        sample.person = {p.x_m, p.y_m, p.heading_rad};
        sample.person_velocity_mps = {p.vx_mps, p.vy_mps};
      }
    }
    int leader = metrics::kNoTarget;
    for (std::size_t m = 0; m < members.size(); ++m) {
      const RobotTruth& r = frame.robots[members[m]];
      if (r.status_known && r.role == msgs::RobotRole::kLeader) leader = static_cast<int>(m);
    }
    for (std::size_t m = 0; m < members.size(); ++m) {
      const RobotTruth& r = frame.robots[members[m]];
      metrics::RobotSample robot;
      robot.pose = {r.x_m, r.y_m, r.heading_rad};
      robot.speed_mps = r.speed_mps;
      robot.mode = static_cast<metrics::RobotMode>(static_cast<std::uint32_t>(r.mode));
      robot.role = static_cast<metrics::RobotRole>(static_cast<std::uint32_t>(r.role));
      robot.stop_cause = static_cast<metrics::StopCause>(static_cast<std::uint32_t>(r.stop_cause));
      if (r.status_known && r.role == msgs::RobotRole::kLeader) {
        robot.target = metrics::kTargetPerson;
      } else if (r.status_known && r.role == msgs::RobotRole::kFollower) {
        robot.target = leader;
      }
      robot.target_lost = r.status_known && r.stop_reason == msgs::StopReason::kTargetStale;
      sample.robots.push_back(robot);
    }
    recording.samples.push_back(std::move(sample));
  }
  return recording;
}

void Simulator::WriteResults(const std::filesystem::path& dir, const RunResult& result) const {
  if (options_.record_ground_truth) WriteGroundTruthCsv(ground_truth_, dir);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error("cannot create " + dir.string() + ": " + error.message());

  using nlohmann::json;
  json summary;
  const SimulationSetup& setup = world_.setup();
  summary["setup"] = setup.name;
  summary["mode"] = ModeName(setup.mode);
  summary["seed"] = setup.seed;
  summary["duration_s"] = setup.duration_s;
  summary["outcome"] = OutcomeName(result.outcome);
  summary["message"] = result.message;
  summary["ticks"] = result.ticks;
  summary["simulated_s"] = result.simulated_s;
  summary["late_steps"] = result.late_steps;
  summary["max_lag_s"] = result.max_lag_s;
  summary["ground_truth_rate_hz"] = ground_truth_.rate_hz;
  summary["wheel_commands"] = {{"accepted", counters_.accepted},
                               {"dropped_non_finite", counters_.non_finite},
                               {"dropped_out_of_range", counters_.out_of_range},
                               {"dropped_unknown_robot", counters_.unknown_robot},
                               {"dropped_out_of_order", counters_.out_of_order}};
  summary["robot_statuses_dropped"] = dropped_statuses_;
  json robots = json::array();
  for (std::size_t i = 0; i < world_.robot_count(); ++i) {
    double min_clearance_m = std::numeric_limits<double>::infinity();
    double min_people_clearance_m = std::numeric_limits<double>::infinity();
    std::uint64_t collision_frames = 0, collisions = 0;
    bool in_collision = false;
    for (const GroundTruthFrame& frame : ground_truth_.frames) {
      const RobotTruth& r = frame.robots[i];
      min_clearance_m = std::min(min_clearance_m, r.clearance_m);
      min_people_clearance_m = std::min(min_people_clearance_m, r.people_clearance_m);
      if (r.collision) ++collision_frames;
      if (r.collision && !in_collision) ++collisions;
      in_collision = r.collision;
    }
    const SimulatedRobot& robot = world_.robot(i);
    json entry = {{"team_id", robot.team_id},
                  {"robot_id", robot.robot_id},
                  {"collisions", collisions},
                  {"collision_frames", collision_frames}};
    // JSON has no infinity: omit a minimum that never became finite.
    if (std::isfinite(min_clearance_m)) entry["min_clearance_m"] = min_clearance_m;
    if (std::isfinite(min_people_clearance_m)) entry["min_people_clearance_m"] = min_people_clearance_m;
    robots.push_back(entry);
  }
  summary["robots"] = robots;
  const std::filesystem::path path = dir / "summary.json";
  std::ofstream out(path);
  out << report::JsonText(summary) << '\n';
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace swarmcare::simulator
