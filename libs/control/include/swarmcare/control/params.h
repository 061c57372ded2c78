// Parameters of the controller, in the paper's notation (values: deploy/config/robot_default.pbtxt;
// schema and allowed ranges: libs/config/proto/swarmcare/config/robot.proto).
#pragma once

#include <cstdint>

#include "swarmcare/common/types.h"
#include "swarmcare/control/swept_path.h"
#include "swarmcare/dynamics/pi_closed_loop.h"
#include "swarmcare/dynamics/plant.h"

namespace swarmcare::control {

// Eq 9-10.
struct ShapeParams {
  double d_bar_m = 0.1;   // d̄: s = 1 at and below
  double sigma_m = 0.2;   // σ
  double d_max_m = 0.6;   // d_max: s = 0 at and beyond (E1)
};

// Eq 7 (virtual damping) and eq 8 (gains of the virtual torques and forces).
struct ReferenceModelParams {
  double c_phi_nms_per_rad = 2.0;  // C_φ
  double c_v_ns_per_m = 20.0;      // C_v
  double alpha1_nm = 2.5;          // α1: avoidance torque τ1
  double alpha2_nm = 2.5;          // α2: wall-parallel torque τ2
  double beta1_n = 20.0;           // β1: distance braking F1
  double beta2_ns_per_m = 20.0;    // β2: approach-rate braking F2
};

// E11 following law (see following_law.h).
struct FollowingParams {
  double k_rho_per_s = 3.0;
  double k_theta_nm_per_rad = 6.0;
  double following_distance_m = 1.0;
  double heading_blend_radius_m = 0.15;
  // How far the pull towards the slot yields to the side sensor on the side it turns towards
  // (YieldToSideObstacle, following_law.h); 0: E11 as printed in ERRATA.md.
  double side_yield = 1.0;
};

struct MotionLimits {
  double max_speed_mps = 0.8;
  double max_turn_rate_radps = 1.5;
  double max_voltage_v = 24.0;
};

// Local-minimum escape (local_minimum_escape.h; this project's extension, not the paper's).
enum class EscapeMethod : std::uint8_t {
  kNone,               // the law as printed
  kBoundaryFollowing,  // Bug-style detour along the obstacle when blocked
};

struct EscapeParams {
  EscapeMethod method = EscapeMethod::kBoundaryFollowing;
  // Blocked: obstacle ahead, slot farther than min_slot_distance_m, v_d·cos e_θ below
  // blocked_speed_mps for blocked_time_s.
  double blocked_speed_mps = 0.05;
  double blocked_time_s = 0.5;
  double min_slot_distance_m = 0.3;
  // Boundary following.
  double front_clear_m = 0.6;            // min(d1, d2) below this: turn away in place
  double wall_distance_m = 0.4;          // side-sensor range kept along the boundary
  double wall_gain_rad_per_m = 8.0;      // steering per metre of side-range error
  double max_correction_rad = 0.6;       // steering limit; also the corner arc's steering
  double turn_away_rad = 0.8;            // steering while turning away in place
  double detour_speed_mps = 0.5;
  // Leaving and side choice.
  double leave_bearing_rad = 0.35;       // slot within this of the heading, front free: leave
  double side_bearing_deadband_rad = 0.1;
  double side_range_deadband_m = 0.05;   // front readings closer than this count as symmetric
  double side_memory_s = 10.0;           // a new detour this soon after the last keeps its side
  int default_side = +1;                 // +1: turn left (boundary on the right), −1: right
  double max_detour_s = 30.0;
  double retry_slot_motion_m = 1.0;      // after giving up: the slot must move this far first
  // Going round the other way: this many turns away along the boundary (the detour's first turn
  // not counted) without the robot getting progress_distance_m from where it began going round on
  // this side (0: never switch).
  int switch_side_after_turns = 3;
  double progress_distance_m = 0.3;
};

struct ControllerParams {
  dynamics::BodyParams body;
  ShapeParams shape;
  ReferenceModelParams reference;
  FollowingParams following;
  dynamics::PiGains pi;
  // The wheel PI integrates only while its error is within this (wheel_pi.h; not in the paper,
  // whose A.9 is the loop inside the band).
  double pi_integration_band_radps = 1.0;
  MotionLimits limits;
  ProximityLayout proximity = PaperProximityLayout(0.15);
  double control_period_s = 0.01;
  EscapeParams escape;
  SweptPathParams swept_path;  // swept_path.h; deceleration_mps2 = 0: off
};

}  // namespace swarmcare::control
