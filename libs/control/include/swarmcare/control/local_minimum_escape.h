// Local-minimum escape for the reference-model law (paper-setups.md, "Known weakness"): an
// extension of this project, not part of the paper, switched by EscapeParams::method.
//
// The problem. The law is purely reactive. An obstacle lying symmetrically across the way to the
// slot (setup d's low table) gives s1 = s2, so τ1 = α1·(s1 − s2) = 0 and τ2 = α2·(s2 − s1) = 0
// (eq 8), the slot lies straight ahead (τ_u = k_θ·e_θ = 0) and eq 7 settles where F_u = F1: the
// robot stands in front of the obstacle for ever while the person walks on.
//
// The method: boundary following, the "Bug" family of sensor-based planners (Lumelsky & Stepanov,
// Algorithmica 2, 1987; Kamon & Rivlin's range-sensor TangentBug, IJRR 17, 1998), chosen because
// it needs nothing but the four ranges the law already has, is deterministic, and is provably
// complete for a static goal; the moving slot only changes the leave rule (below). It engages
// only in a detected local minimum, so everywhere else the output is the printed law, bit for bit.
//
//   direct    the printed law (E11 following law τ_u, F_u into eq 7). A blocked timer runs:
//             mode follow, an obstacle ahead (min(d1, d2) < d_max, so F1 > 0), the slot farther
//             than min_slot_distance_m, and progress towards it v_d·cos e_θ below
//             blocked_speed_mps, continuously for blocked_time_s → detour.
//   detour    pick a side σ (+1: turn left and keep the obstacle on the right, sensor 0; −1: the
//             mirror, sensor 3): the side used within side_memory_s of the last detour, else the
//             side whose side sensor is free if only one is, else the side of the slot's bearing
//             (|e_θ| > side_bearing_deadband_rad), else the nearer front reading's far side
//             (|d1 − d2| > side_range_deadband_m: sensor noise must not decide), else
//             default_side. Then τ_u and F_u of eq 7 come from a boundary-following law; τ1, τ2,
//             F1, F2 (eq 8), the reference model and its saturation (eq 7) and the wheel PI are
//             unchanged, so the virtual forces keep the body off the obstacle exactly as before:
//               turn away   at the start, until min(d1, d2) ≥ front_clear_m, and again when
//                           min(d1, d2) < wall_distance_m or the robot has been slower than
//                           blocked_speed_mps along the boundary for blocked_time_s with
//                           min(d1, d2) < front_clear_m (a concave corner ahead: F1 and F2 can
//                           hold it just outside wall_distance_m):
//                           e = σ·turn_away_rad, v = 0 (turn in place)
//               follow      else e = −σ·clamp(k_wall·(d_side − wall_distance_m), ±max_correction)
//                           with d_side = +∞ (no echo, a convex corner) giving −σ·max_correction:
//                           the robot arcs round the corner towards the boundary;
//                           v = detour_speed_mps·max(cos e, 0)
//               τ_u = k_θ·e,  F_u = C_v·v   (the following law's gains: same stiffness, E11)
//             leave (back to direct) when the way to the slot is open: |e_θ| ≤ leave_bearing_rad
//             and min(d1, d2) ≥ front_clear_m (nothing ahead within the braking band, or the slot
//             nearer than the nearest reading), or the slot came within min_slot_distance_m.
//             Bug2's "closer to the goal than at the hit point" does not fit a slot that walks
//             away during the detour; requiring the slot to be in view along the heading with the
//             front free plays its part (no leaving while still facing the obstacle).
//             Going round the other way: switch_side_after_turns turns away along the boundary
//             (the first, at the detour's start, not counted) on one side while
//             the robot is still within progress_distance_m of where it began going round on
//             it (a corner too close to arc round: every arc towards the boundary turns the
//             front into it; Bug's other direction) flip σ and start again with a turn away.
//             After max_detour_s without that (the slot is unreachable along this boundary, e.g.
//             inside an obstacle) the robot gives up: back to the printed law, which waits at the
//             obstacle, and no new detour until the slot has moved retry_slot_motion_m.
//   Protective stop freezes the state (the reference model is held at rest anyway); hold (no
//   target) and Reset() return to direct.
//
// Where the analysis of section 3.3 holds. The stability tool linearises the printed law around
// steady driving at ν0 > 0 (corridor, wall ahead). A robot driving at ν0 ≥ blocked_speed_mps
// makes progress, the blocked timer never completes and the escape never changes the output:
// the analysed closed loop is the closed loop that runs (tests/control checks outputs equal to
// 1e-12 in open space and corridors with the escape on and off).
#pragma once

#include <array>
#include <cstdint>

#include "swarmcare/common/types.h"
#include "swarmcare/control/following_law.h"
#include "swarmcare/control/params.h"
#include "swarmcare/control/reference_model.h"

namespace swarmcare::control {

enum class EscapePhase : std::uint8_t {
  kDirect,    // the printed law
  kTurnAway,  // detour: obstacle ahead, turning in place away from it
  kFollow,    // detour: driving along the boundary (or round a convex corner of it)
};
const char* EscapePhaseName(EscapePhase phase);

// What the escape did this step (ControlOutputs::escape): a robot node reports a detour as its
// own mode, also in the corner phase where no shape value is > 0.
struct EscapeStatus {
  EscapePhase phase = EscapePhase::kDirect;
  int side = 0;                // σ: +1 boundary on the right (turned left), −1 on the left, 0 direct
  double blocked_s = 0.0;      // how long the blocked condition has held (direct)
  double detour_s = 0.0;       // time since the detour began (detour)
  int detours_started = 0;     // since construction / Reset
  int detours_given_up = 0;    // ended by max_detour_s
  int side_switches = 0;       // went round the other way (switch_side_after_turns)
  bool detouring() const { return phase != EscapePhase::kDirect; }
};

// What the escape needs each follow step, all already computed by the controller.
struct EscapeInputs {
  Pose2D pose;
  FollowTarget target;
  FollowingInputs printed;                      // the E11 law's output (ρ, e_θ, τ_u, F_u)
  std::array<double, 4> obstacle_distance_m{};  // d_0..d_3, +∞ = nothing sensed, NaN = touching
  double reference_speed_mps = 0.0;             // v_d before this step
};

class LocalMinimumEscape {
 public:
  // Params as validated by libs/config (robot.proto, LocalMinimumEscape); the following law's
  // k_θ and the reference model's C_v and d_max come from the same ControllerParams.
  explicit LocalMinimumEscape(const ControllerParams& params);

  // One follow step. Returns the (τ_u, F_u) to use in eq 7: `in.printed` unchanged while direct.
  FollowingInputs Step(const EscapeInputs& in);
  // Hold (no target) or a controller reset: back to the printed law, timers cleared; the side
  // memory and the counters survive a hold but not a reset.
  void ReturnToDirect();
  void Reset();

  const EscapeStatus& status() const { return status_; }
  bool enabled() const { return params_.method != EscapeMethod::kNone; }

 private:
  bool Blocked(const EscapeInputs& in) const;
  int ChooseSide(const EscapeInputs& in) const;
  bool WayToSlotOpen(const EscapeInputs& in) const;
  FollowingInputs BoundaryFollowing(const EscapeInputs& in);
  void Leave();

  EscapeParams params_;
  double k_theta_nm_per_rad_;
  double c_v_ns_per_m_;
  double d_max_m_;
  double dt_s_;

  EscapeStatus status_;
  double since_last_detour_s_ = 0.0;  // for the side memory
  int last_side_ = 0;
  bool waiting_for_slot_motion_ = false;
  Vec2 slot_at_give_up_;
  double follow_stalled_s_ = 0.0;  // along the boundary below blocked_speed_mps (a corner)
  Vec2 side_start_m_;              // where the robot began going round on this side
  int turns_on_side_ = 0;          // turns away since then (concave corners)
};

}  // namespace swarmcare::control
