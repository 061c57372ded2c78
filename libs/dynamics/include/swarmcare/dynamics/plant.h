// The two-wheeled differential-drive robot of the paper, section 2.
//
//   I·φ̈ = (D_r − D_l)·L                      (1)  body rotation
//   M·v̇ = D_r + D_l                          (2)  body translation
//   v = R/2·(θ̇_r + θ̇_l),  φ̇ = R/(2L)·(θ̇_r − θ̇_l)   (3)  rolling without slip
//   J·θ̈_w + C·θ̇_w = K·V_w − R·D_w,  w ∈ {r, l}  (4)  motors (J, C at the wheel)
//   ẋ = v·cos φ,  ẏ = v·sin φ                       kinematics (ERRATA.md, "The plant")
//
// The state is the pose plus the wheel rates and angles (the wheel rates fix v and φ̇ through
// eq 3); the driving forces D_r, D_l are eliminated by solving eq 1, 2 and 4 together. Eq 5 is
// the same system written for [v, φ, φ̇]; Eq5 below states it separately so tests can check one
// against the other. Pure functions of state, input and parameters: no clock, no I/O.
#pragma once

#include <Eigen/Core>

#include "swarmcare/common/types.h"

namespace swarmcare::dynamics {

// Physical parameters of body and motors, paper notation (E10: R is the wheel radius).
struct BodyParams {
  double mass_kg = 10.0;                   // M
  double inertia_kgm2 = 0.2;               // I, about the centre of gravity (= axle centre)
  double half_track_m = 0.15;              // L
  double wheel_radius_m = 0.05;            // R
  double motor_inertia_kgm2 = 0.005;       // J, reflected to the wheel
  double motor_damping_nms_per_rad = 0.05; // C
  double motor_gain_nm_per_v = 0.5;        // K
};

struct PlantState {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;                // φ
  double wheel_rate_right_radps = 0.0;     // θ̇_r
  double wheel_rate_left_radps = 0.0;      // θ̇_l
  double wheel_angle_right_rad = 0.0;      // θ_r (for encoders)
  double wheel_angle_left_rad = 0.0;       // θ_l
};

PlantState operator+(const PlantState& a, const PlantState& b);
PlantState operator*(double k, const PlantState& a);

struct WheelVoltages {
  double right_v = 0.0;  // V_r
  double left_v = 0.0;   // V_l
};

struct BodyVelocity {
  double speed_mps = 0.0;      // v
  double turn_rate_radps = 0.0;  // φ̇
};

// Where a body moving at `velocity` (held constant) is after t_s, in its own frame at the start
// (x ahead, y to the left): the arc of radius v/φ̇, or the straight line when it does not turn.
// Exact, for look-aheads (over 0.3 s at 1.5 rad/s the midpoint form of common's AdvanceAlongArc,
// made for one odometry step, is 1.5 mm off at 0.6 m/s).
Vec2 DisplacementAlongArc(const BodyVelocity& velocity, double t_s);

// Eq 3.
BodyVelocity BodyVelocityFromWheels(double wheel_rate_right_radps, double wheel_rate_left_radps,
                                    const BodyParams& params);

// Time derivative of the plant state (eq 1-4 + kinematics).
PlantState PlantDerivatives(const PlantState& state, const WheelVoltages& input,
                            const BodyParams& params);

// One fixed RK4 step of the plant with the voltages held constant (zero-order hold).
PlantState StepPlant(const PlantState& state, const WheelVoltages& input,
                     const BodyParams& params, double dt_s);

// Eq 5 as printed: d/dt [v, φ, φ̇] = A·[v, φ, φ̇] + B·[V_r, V_l].
struct Eq5Matrices {
  Eigen::Matrix3d A;
  Eigen::Matrix<double, 3, 2> B;
};
Eq5Matrices Eq5(const BodyParams& params);

// Steady state of eq 5 under constant voltages: v = K·R·(V_r + V_l)/(2C), φ̇ = K·R·(V_r − V_l)/(2CL).
// Requires C > 0.
BodyVelocity Eq5SteadyState(const WheelVoltages& input, const BodyParams& params);

}  // namespace swarmcare::dynamics
