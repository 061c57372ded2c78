// The world simulator service core: a SimulatedWorld wired to a transport::Bus.
//
// Topics (names, keys, QoS: libs/transport/topics.h; writers offer the table's deadlines):
//   writes, per team in Partition::Team(team_id):
//     WheelEncoders (per robot, 100 Hz), ProximityRanges (per robot, 50 Hz), RfidFix (per robot
//     kRobotSelf and kPersonTag, 10 Hz, valid = false on a miss), DepthFrame (per robot, 30 Hz;
//     33.3 Hz in lockstep), PersonPose (ground truth, 10 Hz);
//   writes SimTick in Partition::Simulation() (lockstep only);
//   reads WheelCommand from Partition::AllTeams() (keep-last 16 per robot so a burst of garbage
//     cannot push a valid reply out; lockstep: no deadline, infinite lease);
//   reads RobotStatus from Partition::AllTeams(), only to record each robot's mode and role in
//     the ground truth (never acted on).
//
// Lockstep (services/common lockstep.h, followed step by step): AdvanceTick() performs steps 1-4
// for tick k = last + 1 — integrates every plant from t_{k-1} to t_k at 1 kHz holding the command
// of tick k-1 (zero before the first), moves the people, publishes every sample due at k with
// sim_tick = k and stamp_ns = t_k, then SimTick k; AwaitReplies() is step 5. No wall clock is
// read, except for the reply timeout that catches a hung node.
//
// Real time: RunRealTime() integrates at 1 kHz on the steady clock (sleeping to the schedule,
// catching up without sleeping when late) and publishes each sensor at its nominal rate
// (encoders 100 Hz, proximity 50 Hz, RFID and PersonPose 10 Hz, Kinect 30 Hz; robot i's frames
// shifted by i/N of a frame period to spread the renders), stamped with CLOCK_REALTIME ns of the
// sample's scheduled instant, sim_tick = 0. It holds each robot's
// newest valid command; a robot without a valid command for command_timeout gets zero volts (the
// motor driver's watchdog).
//
// Every WheelCommand is checked before it is acted on: unknown (team, robot), NaN/Inf voltages,
// |voltage| above the robot's limits.max_voltage_v, or out of order (lockstep: sim_tick other
// than the tick awaited, or a second reply for it; real time: stamp_ns not newer than the last
// accepted one) → dropped, counted (CommandCounters), logged rate-limited (the 1st, 10th,
// 100th, ... drop of each reason), never acted on.
//
// Not thread-safe: one thread drives a Simulator (RequestStop may be called from anywhere).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarmcare/metrics/recording.h"
#include "swarmcare/msgs/messages.h"
#include "swarmcare/simulator/ground_truth.h"
#include "swarmcare/simulator/setup.h"
#include "swarmcare/simulator/simulated_world.h"
#include "swarmcare/transport/bus.h"

namespace swarmcare::simulator {

struct SimulatorOptions {
  // Lockstep: how long (wall clock) to wait for the replies of one tick before giving up on a
  // hung node. Generous: a loaded 2-core machine running 35 processes must never trip it.
  std::chrono::nanoseconds reply_timeout = std::chrono::seconds(20);
  // Real time: zero volts for a robot whose last valid command is older than this.
  std::chrono::nanoseconds command_timeout = std::chrono::milliseconds(500);
  bool record_ground_truth = true;
  // Polled by the run loops (e.g. services::StopRequested, set by SIGINT/SIGTERM); a true
  // answer ends the run with kStopped, as RequestStop() does.
  std::function<bool()> stop_requested;
};

struct CommandCounters {
  std::uint64_t accepted = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t unknown_robot = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t dropped() const { return non_finite + out_of_range + unknown_robot + out_of_order; }
  bool operator==(const CommandCounters&) const = default;
};

struct ReplyWait {
  bool complete = false;
  std::vector<std::string> missing;  // "team 1 robot 2" for each robot without a reply
};

struct RunResult {
  enum class Outcome : std::uint8_t { kCompleted, kStopped, kReplyTimeout };
  Outcome outcome = Outcome::kCompleted;
  std::uint64_t ticks = 0;       // lockstep ticks completed (real time: 100 Hz periods)
  double simulated_s = 0.0;
  std::string message;           // what went wrong, naming the robots (kReplyTimeout)
  // Real time only: 10 ms ticks whose integration started more than 1 ms late, and the worst lag.
  std::uint64_t late_steps = 0;
  double max_lag_s = 0.0;
};

const char* OutcomeName(RunResult::Outcome outcome);

class Simulator {
 public:
  // Builds the world (throws as SimulatedWorld does) and creates every endpoint on `bus`
  // (throws transport errors). The bus must outlive the Simulator.
  Simulator(const SimulationSetup& setup, transport::Bus& bus, SimulatorOptions options = {});
  ~Simulator();

  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // ---- start-up (DDS runs) ----
  // Waits until every robot's node has a WheelCommand writer matched and, per team, the sensor
  // writers have at least as many matched readers as the team has robots (encoders, proximity,
  // RFID; depth frames too when expect_perception). Samples of tick 1 are volatile, so a node
  // must be listening before AdvanceTick() publishes them. Returns "" on success, else what is
  // still missing after timeout.
  std::string WaitForNodes(std::chrono::nanoseconds timeout, bool expect_perception);

  // ---- lockstep, one tick at a time (tests, the batch runner) ----
  // Steps 1-4 of lockstep.h for the next tick; returns k. Throws std::logic_error if the replies
  // of the previous tick are not complete, or in real-time mode.
  std::uint64_t AdvanceTick();
  // Step 5 without blocking: takes and checks the WheelCommands received; true once every robot
  // has replied for the current tick (also true before the first tick).
  bool PollReplies();
  // Step 5: PollReplies until complete, the wall-clock timeout passes, or a stop is requested.
  ReplyWait AwaitReplies(std::chrono::nanoseconds timeout);

  // ---- whole runs ----
  // Lockstep for setup().duration_s (or until RequestStop); stops at a reply timeout.
  RunResult RunLockstep();
  // Real time for setup().duration_s (or until RequestStop).
  RunResult RunRealTime();
  // Runs the setup's mode.
  RunResult Run();
  // Thread- and signal-safe: makes a running loop return kStopped soon.
  void RequestStop() { stop_requested_.store(true); }

  // ---- results ----
  std::uint64_t current_tick() const { return tick_; }
  const CommandCounters& command_counters() const { return counters_; }
  std::uint64_t dropped_statuses() const { return dropped_statuses_; }
  const GroundTruthRecord& ground_truth() const { return ground_truth_; }
  const SimulatedWorld& world() const { return world_; }
  // Before the first tick: every Kinect renders only the pixels its perception reads (an
  // in-process run, where nothing else sees the frames; SimulatedWorld::SetDepthPixelSubset).
  void SetDepthPixelSubset(const std::optional<world::DepthRenderer::PixelSubset>& subset) {
    world_.SetDepthPixelSubset(subset);
  }
  const SimulationSetup& setup() const { return world_.setup(); }

  // The ground truth of team `team_index` (setup order) as libs/metrics' Recording: poses,
  // speeds, the person, every passer-by, modes and roles from RobotStatus; target: the person
  // for a robot reporting the leader role, the team's leader (by its reported role) for a
  // follower. Slots are not known to the simulator: has_slot stays false, the caller fills
  // slot_m/has_slot (e.g. from the formation) before metrics::ComputeMetrics.
  metrics::Recording MetricsRecording(std::size_t team_index) const;

  // Writes ground truth (WriteGroundTruthCsv) and <dir>/summary.json (setup name, mode, seed,
  // outcome, ticks, command counters, robot_statuses_dropped, per robot minimum clearance and
  // collision count).
  void WriteResults(const std::filesystem::path& dir, const RunResult& result) const;

 private:
  struct TeamWriters;
  struct RobotWriters;
  enum class DropReason : std::uint8_t { kNonFinite, kOutOfRange, kUnknownRobot, kOutOfOrder };

  void PublishDueSamples(std::uint64_t tick, std::int64_t stamp_ns, double stamp_s);
  void PublishEncoders(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns,
                       double stamp_s);
  void PublishProximity(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns);
  void PublishRfid(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns, double stamp_s);
  void PublishDepth(std::size_t index, std::uint64_t tick, std::int64_t stamp_ns, double stamp_s);
  void PublishPersonPoses(std::uint64_t tick, std::int64_t stamp_ns);
  void Record(std::uint64_t tick, double time_s);
  // Checks one command; on acceptance returns the robot index, else counts and returns -1.
  int CheckCommand(const msgs::WheelCommand& command);
  void CountDrop(DropReason reason, const msgs::WheelCommand& command, const char* detail);
  bool Stopping() const;

  SimulatedWorld world_;
  transport::Bus& bus_;
  SimulatorOptions options_;
  std::vector<std::unique_ptr<TeamWriters>> team_writers_;
  std::vector<std::unique_ptr<RobotWriters>> robot_writers_;  // by world robot index
  std::unique_ptr<transport::Writer<msgs::SimTick>> tick_writer_;
  std::unique_ptr<transport::Reader<msgs::WheelCommand>> command_reader_;
  std::unique_ptr<transport::Reader<msgs::RobotStatus>> status_reader_;
  std::vector<std::vector<msgs::RobotStatus>> pending_status_;  // per robot, arrival order
  std::vector<std::optional<msgs::RobotStatus>> recorded_status_;  // per robot
  // RobotStatus samples not recorded because an enum field had no known value (a forged or
  // mismatched writer): the metrics index tables by them.
  std::uint64_t dropped_statuses_ = 0;
  std::vector<std::size_t> team_index_of_robot_;

  std::uint64_t tick_ = 0;
  std::uint64_t ground_truth_every_ticks_ = 1;
  std::vector<bool> replied_;          // lockstep: reply for tick_ received, per robot
  std::vector<std::int64_t> last_stamp_ns_;  // real time: newest accepted stamp, per robot
  std::vector<std::int64_t> last_accept_steady_ns_;  // real time: when, on the steady clock
  std::int64_t realtime_now_steady_ns_ = 0;
  CommandCounters counters_;
  GroundTruthRecord ground_truth_;
  msgs::DepthFrame depth_message_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace swarmcare::simulator
