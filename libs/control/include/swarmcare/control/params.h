// Parameters of the controller, in the paper's notation (values: deploy/config/robot_default.pbtxt;
// schema and allowed ranges: libs/config/proto/swarmcare/config/robot.proto).
#pragma once

#include "swarmcare/common/types.h"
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
};

struct MotionLimits {
  double max_speed_mps = 0.8;
  double max_turn_rate_radps = 1.5;
  double max_voltage_v = 24.0;
};

struct ControllerParams {
  dynamics::BodyParams body;
  ShapeParams shape;
  ReferenceModelParams reference;
  FollowingParams following;
  dynamics::PiGains pi;
  MotionLimits limits;
  ProximityLayout proximity = PaperProximityLayout(0.15);
  double control_period_s = 0.01;
};

}  // namespace swarmcare::control
