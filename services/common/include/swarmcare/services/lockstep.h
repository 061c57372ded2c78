// The lockstep protocol between the world simulator and the nodes (DESIGN.md, "Time and
// determinism"). Shared by the simulator, the robot node, the perception service and the
// in-process batch runner, so all of them agree on which samples exist at which tick.
//
// Ticks k = 1, 2, ... are kTickPeriod apart; tick k stands for simulated time t_k = k·kTickPeriod.
// For each tick k the simulator:
//   1. integrates every robot's plant (eq 1-4, RK4 at 1 kHz) from t_{k-1} to t_k, holding the
//      wheel command each robot node sent for tick k-1 (zero before the first);
//   2. moves the people to t_k;
//   3. publishes every sensor sample DUE at k (IsDue below), each with sim_tick = k and
//      stamp_ns = t_k. A due sample is ALWAYS published: a sensor that has nothing to report
//      (an RFID miss, a proximity beam without echo, a frame without valid pixels) publishes a
//      sample that says so through its validity fields, so that a node can wait for exactly the
//      due samples;
//   4. publishes SimTick k;
//   5. waits until a WheelCommand with sim_tick = k arrived from every robot node, then k+1.
// A perception service answers each DepthFrame of tick k with an ObstacleScan of tick k.
// A robot node, on SimTick k, waits until it holds every input due at k for its robot: the
// simulator's samples of tick k, its perception service's scan of tick k when a frame was due,
// and, from other robots (a follower's leader), their RobotPose of tick k-1 — never k, so that the
// order in which nodes run within a tick cannot change what they read. It then computes its
// tick-k outputs from, per topic, the newest sample with sim_tick <= k (k-1 for other robots),
// and publishes RobotPose, RobotStatus and WheelCommand with sim_tick = k (WheelCommand last: it
// is the reply the simulator waits for). No wall clock is read anywhere in lockstep mode.
// The same scenario and seed therefore give bit-identical trajectories, as processes over DDS or
// in one process over the in-process bus.
#pragma once

#include <chrono>
#include <cstdint>

namespace swarmcare::services {

inline constexpr std::chrono::nanoseconds kTickPeriod = std::chrono::milliseconds(10);
inline constexpr std::int64_t kTickPeriodNs = 10'000'000;

enum class LockstepInput {
  kWheelEncoders,  // 100 Hz
  kProximity,      // 50 Hz
  kRfid,           // 10 Hz: the robot's own fix and (for every robot) the person's tag
  kDepthFrame,     // 30 Hz (every third tick: 33.3 Hz in lockstep)
  kPersonPose,     // 10 Hz ground truth of the person (tools, metrics; no node reads it)
  kRobotStatus,    // 10 Hz, published by robot nodes
};

// Ticks between samples of each input.
constexpr std::uint64_t TicksPerSample(LockstepInput input) {
  switch (input) {
    case LockstepInput::kWheelEncoders: return 1;
    case LockstepInput::kProximity: return 2;
    case LockstepInput::kRfid: return 10;
    case LockstepInput::kDepthFrame: return 3;
    case LockstepInput::kPersonPose: return 10;
    case LockstepInput::kRobotStatus: return 10;
  }
  return 1;
}

// True when a sample of `input` is published at tick k (k >= 1). Tick 1 has every input, so a
// node has a complete picture from the start.
constexpr bool IsDue(LockstepInput input, std::uint64_t tick) {
  return tick >= 1 && (tick - 1) % TicksPerSample(input) == 0;
}

constexpr std::int64_t TickTimeNs(std::uint64_t tick) {
  return static_cast<std::int64_t>(tick) * kTickPeriodNs;
}

}  // namespace swarmcare::services
