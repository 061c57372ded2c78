// The following law that supplies τ_u and F_u of eq 7 (ERRATA.md E11; the printed eq 6 is
// circular). The robot is pulled towards a slot near its target — the rehabilitee for the leader,
// the leader plus a formation offset for a follower:
//   ρ    = |slot − robot|,   e_θ = bearing of the slot in the robot frame, wrapped to (−π, π]
//   Δψ   = target heading − robot heading (wrapped)
//   below the blend radius the bearing is undefined: e = w·e_θ + (1 − w)·Δψ, w = min(ρ/r_blend, 1)
//   τ_u  = k_θ·e
//   v_cmd = clip((v_target·cos Δψ + k_ρ·ρ·cos e_θ)·max(cos e, 0), 0, v_max)
//   F_u  = C_v·v_cmd
// With no obstacle, eq 7 then settles at v_d = v_cmd: at the slot (ρ = 0) the robot moves with the
// target's speed (the C_v·v_target feed-forward leaves no steady lag), behind it it closes in at
// k_ρ·ρ, ahead of it (cos e_θ < 0) it slows down. This is the law of PARAMETERS.md with the
// signed along-track error ρ·cos e_θ in place of (ρ − ρ_ref), so that the slot is the equilibrium.
#pragma once

#include <array>

#include "swarmcare/common/types.h"
#include "swarmcare/control/params.h"

namespace swarmcare::control {

struct FollowTarget {
  Vec2 slot;                 // where the robot should be (world frame)
  double heading_rad = 0.0;  // the target's heading
  double speed_mps = 0.0;    // the target's speed (feed-forward)
};

struct FollowingInputs {
  double tau_u_nm = 0.0;
  double f_u_n = 0.0;
  double slot_distance_m = 0.0;   // ρ
  double slot_bearing_rad = 0.0;  // e_θ
  double speed_command_mps = 0.0; // v_cmd
};

FollowingInputs ComputeFollowingInputs(const Pose2D& robot, const FollowTarget& target,
                                       const FollowingParams& following,
                                       const ReferenceModelParams& reference,
                                       const MotionLimits& limits);

// The pull towards the slot yields to what the side sensor on the side it turns towards sees
// (this project's addition to E11): τ_u·(1 − side_yield·s), s the shape value (eq 9–10) of d_0
// (right) for a right turn, of d_3 (left) for a left turn. Why: τ_u = k_θ·e reaches k_θ·π ≈ 19 N·m
// for a slot behind the robot, while that side sensor's own torque τ1 + τ2 (eq 8) is at most
// α1 + α2 = 5 N·m. A robot whose slot lies beyond a table it is passing turned into the table's side
// and drove on into it, as the front sensors (F1, the only braking) never saw it. With the yield
// the turn towards that side fades out as the side sensor closes in, to nothing at d ≤ d̄, and
// the robot keeps driving along the obstacle until the way to the slot opens. The stability
// analysis (section 3.3) leaves τ_u out, so it holds as before.
double YieldToSideObstacle(double tau_u_nm, const std::array<double, 4>& shape_values, double side_yield);

// A slot `distance_m` behind a target along its heading (a column follower's default slot).
Vec2 SlotBehind(const Pose2D& target, double distance_m);

// A slot `distance_m` from the target on the line towards the robot: keeps the distance without
// needing the target's heading (the leader's slot near a person who may stand still or turn).
Vec2 SlotOnLineOfSight(Vec2 target, Vec2 robot, double distance_m);

// `slot`, or, when it lies nearer than `min_distance_m` to the target, the point at that distance
// from the target in the slot's direction (on the line of sight to the robot when the slot is
// within 5 cm of the target). The leader's slot on the person's trail: a trail that curls (she
// turned back, or walked a tight loop) puts the point one following distance along it much nearer
// to her, even inside the allowed distance.
Vec2 SlotOutside(Vec2 slot, Vec2 target, Vec2 robot, double min_distance_m);

// A slot at `offset` in the target's frame (x forward, y left): formation slots.
Vec2 SlotAtOffset(const Pose2D& target, Vec2 offset);

}  // namespace swarmcare::control
