#include "swarmcare/dynamics/plant.h"

#include <cmath>

#include "swarmcare/dynamics/rk4.h"

namespace swarmcare::dynamics {

PlantState operator+(const PlantState& a, const PlantState& b) {
  return {a.x_m + b.x_m,
          a.y_m + b.y_m,
          a.heading_rad + b.heading_rad,
          a.wheel_rate_right_radps + b.wheel_rate_right_radps,
          a.wheel_rate_left_radps + b.wheel_rate_left_radps,
          a.wheel_angle_right_rad + b.wheel_angle_right_rad,
          a.wheel_angle_left_rad + b.wheel_angle_left_rad};
}

PlantState operator*(double k, const PlantState& a) {
  return {k * a.x_m,
          k * a.y_m,
          k * a.heading_rad,
          k * a.wheel_rate_right_radps,
          k * a.wheel_rate_left_radps,
          k * a.wheel_angle_right_rad,
          k * a.wheel_angle_left_rad};
}

BodyVelocity BodyVelocityFromWheels(double wheel_rate_right_radps, double wheel_rate_left_radps,
                                    const BodyParams& p) {
  const double R = p.wheel_radius_m, L = p.half_track_m;
  return {R / 2.0 * (wheel_rate_right_radps + wheel_rate_left_radps),
          R / (2.0 * L) * (wheel_rate_right_radps - wheel_rate_left_radps)};
}

PlantState PlantDerivatives(const PlantState& s, const WheelVoltages& u, const BodyParams& p) {
  const double M = p.mass_kg, I = p.inertia_kgm2, L = p.half_track_m, R = p.wheel_radius_m;
  const double J = p.motor_inertia_kgm2, C = p.motor_damping_nms_per_rad,
               K = p.motor_gain_nm_per_v;

  // Sum and difference of eq 4 for the two wheels, with D_r ± D_l from eq 2 and eq 1 and the
  // wheel accelerations from eq 3:
  //   (M·R/2 + J/R)·(θ̈_r + θ̈_l)     = (K·(V_r + V_l) − C·(θ̇_r + θ̇_l)) / R
  //   (I·R/(2L) + J·L/R)·(θ̈_r − θ̈_l) = L·(K·(V_r − V_l) − C·(θ̇_r − θ̇_l)) / R
  const double rate_sum = s.wheel_rate_right_radps + s.wheel_rate_left_radps;
  const double rate_diff = s.wheel_rate_right_radps - s.wheel_rate_left_radps;
  const double accel_sum =
      (K * (u.right_v + u.left_v) - C * rate_sum) / R / (M * R / 2.0 + J / R);
  const double accel_diff =
      L * (K * (u.right_v - u.left_v) - C * rate_diff) / R / (I * R / (2.0 * L) + J * L / R);

  const BodyVelocity body = BodyVelocityFromWheels(s.wheel_rate_right_radps,
                                                   s.wheel_rate_left_radps, p);
  PlantState d;
  d.x_m = body.speed_mps * std::cos(s.heading_rad);
  d.y_m = body.speed_mps * std::sin(s.heading_rad);
  d.heading_rad = body.turn_rate_radps;
  d.wheel_rate_right_radps = 0.5 * (accel_sum + accel_diff);
  d.wheel_rate_left_radps = 0.5 * (accel_sum - accel_diff);
  d.wheel_angle_right_rad = s.wheel_rate_right_radps;
  d.wheel_angle_left_rad = s.wheel_rate_left_radps;
  return d;
}

PlantState StepPlant(const PlantState& state, const WheelVoltages& input, const BodyParams& params,
                     double dt_s) {
  return Rk4Step(state, dt_s,
                 [&](const PlantState& s) { return PlantDerivatives(s, input, params); });
}

Eq5Matrices Eq5(const BodyParams& p) {
  const double M = p.mass_kg, I = p.inertia_kgm2, L = p.half_track_m, R = p.wheel_radius_m;
  const double J = p.motor_inertia_kgm2, C = p.motor_damping_nms_per_rad,
               K = p.motor_gain_nm_per_v;
  const double m_eff = M * R * R + 2.0 * J;
  const double i_eff = I * R * R + 2.0 * J * L * L;
  Eq5Matrices m;
  m.A << -2.0 * C / m_eff, 0.0, 0.0,  //
      0.0, 0.0, 1.0,                  //
      0.0, 0.0, -2.0 * C * L * L / i_eff;
  m.B << K * R / m_eff, K * R / m_eff,  //
      0.0, 0.0,                         //
      K * L * R / i_eff, -K * L * R / i_eff;
  return m;
}

Vec2 DisplacementAlongArc(const BodyVelocity& velocity, double t_s) {
  const double turn_rad = velocity.turn_rate_radps * t_s;
  // Below 1e-6 rad of turn, straight along the start's heading: the arc's sideways part is under
  // 5e-7 of the distance (0.1 µm at 0.18 m).
  if (std::abs(turn_rad) < 1e-6) return {velocity.speed_mps * t_s, 0.0};
  const double radius_m = velocity.speed_mps / velocity.turn_rate_radps;
  return {radius_m * std::sin(turn_rad), radius_m * (1.0 - std::cos(turn_rad))};
}

BodyVelocity Eq5SteadyState(const WheelVoltages& u, const BodyParams& p) {
  const double R = p.wheel_radius_m, L = p.half_track_m, C = p.motor_damping_nms_per_rad,
               K = p.motor_gain_nm_per_v;
  // v̇ = 0: 2C·v = K·R·(V_r + V_l);  φ̈ = 0: 2C·L²·φ̇ = K·L·R·(V_r − V_l)
  return {K * R * (u.right_v + u.left_v) / (2.0 * C),
          K * R * (u.right_v - u.left_v) / (2.0 * C * L)};
}

}  // namespace swarmcare::dynamics
