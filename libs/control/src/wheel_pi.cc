#include "swarmcare/control/wheel_pi.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::control {

WheelRates WheelReferences(double speed_mps, double turn_rate_radps,
                           const dynamics::BodyParams& body) {
  const double L = body.half_track_m, R = body.wheel_radius_m;
  return {(speed_mps + L * turn_rate_radps) / R, (speed_mps - L * turn_rate_radps) / R};
}

WheelPi::WheelPi(const dynamics::PiGains& gains, double motor_gain_nm_per_v, double max_voltage_v)
    : gains_(gains), motor_gain_nm_per_v_(motor_gain_nm_per_v), max_voltage_v_(max_voltage_v) {}

void WheelPi::Reset() {
  integral_right_rad_ = 0.0;
  integral_left_rad_ = 0.0;
}

double WheelPi::StepWheel(double error, double* integral, double dt_s) const {
  const double K = motor_gain_nm_per_v_;
  const double candidate = *integral + error * dt_s;
  const double unsaturated = (gains_.kp_nms_per_rad * error + gains_.ki_nm_per_rad * candidate) / K;
  const bool pushing_further = (unsaturated > max_voltage_v_ && error > 0.0) ||
                               (unsaturated < -max_voltage_v_ && error < 0.0);
  if (!pushing_further) *integral = candidate;
  if (gains_.ki_nm_per_rad > 0.0) {
    const double integral_limit = max_voltage_v_ * K / gains_.ki_nm_per_rad;
    *integral = std::clamp(*integral, -integral_limit, integral_limit);
  }
  const double volts = (gains_.kp_nms_per_rad * error + gains_.ki_nm_per_rad * *integral) / K;
  return std::clamp(volts, -max_voltage_v_, max_voltage_v_);
}

double WheelPi::BrakeWheel(double rate_radps, double* integral_rad, double dt_s) const {
  const double before = *integral_rad;
  StepWheel(-rate_radps, integral_rad, dt_s);  // the PI's integral update towards a zero rate ...
  // ... which may unwind the integral to zero but not wind it past. That update freezes while the
  // P term saturates and cannot move an integral already wound against the motion (a stop begun
  // while decelerating): standing, the wheel has nothing to be held against on a flat floor, so
  // there the integral is cleared and the robot drives off from a clean state.
  *integral_rad = before >= 0.0 ? std::clamp(*integral_rad, 0.0, before) : std::clamp(*integral_rad, before, 0.0);
  constexpr double kStandingRadps = 0.2;  // 1 cm/s at the rim of a 5 cm wheel
  if (std::abs(rate_radps) < kStandingRadps) *integral_rad = 0.0;
  const double K = motor_gain_nm_per_v_;
  const double proportional_v = -gains_.kp_nms_per_rad * rate_radps / K;
  const double volts = std::clamp(proportional_v + gains_.ki_nm_per_rad * *integral_rad / K, -max_voltage_v_,
                                  max_voltage_v_);
  // Only against the rate, never more than the proportional term: nothing pushes at zero rate.
  return proportional_v >= 0.0 ? std::clamp(volts, 0.0, proportional_v) : std::clamp(volts, proportional_v, 0.0);
}

dynamics::WheelVoltages WheelPi::Brake(const WheelRates& measured, double dt_s) {
  return {BrakeWheel(measured.right_radps, &integral_right_rad_, dt_s),
          BrakeWheel(measured.left_radps, &integral_left_rad_, dt_s)};
}

dynamics::WheelVoltages WheelPi::Step(const WheelRates& reference, const WheelRates& measured,
                                      double dt_s) {
  dynamics::WheelVoltages v;
  v.right_v = StepWheel(reference.right_radps - measured.right_radps, &integral_right_rad_, dt_s);
  v.left_v = StepWheel(reference.left_radps - measured.left_radps, &integral_left_rad_, dt_s);
  return v;
}

}  // namespace swarmcare::control
