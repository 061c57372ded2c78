#include "swarmcare/control/wheel_pi.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::control {

WheelRates WheelReferences(double speed_mps, double turn_rate_radps,
                           const dynamics::BodyParams& body) {
  const double L = body.half_track_m, R = body.wheel_radius_m;
  return {(speed_mps + L * turn_rate_radps) / R, (speed_mps - L * turn_rate_radps) / R};
}

WheelPi::WheelPi(const dynamics::PiGains& gains, double motor_gain_nm_per_v, double max_voltage_v,
                 double integration_band_radps)
    : gains_(gains),
      motor_gain_nm_per_v_(motor_gain_nm_per_v),
      max_voltage_v_(max_voltage_v),
      integration_band_radps_(integration_band_radps) {}

void WheelPi::Reset() {
  integral_right_rad_ = 0.0;
  integral_left_rad_ = 0.0;
}

double WheelPi::StepWheel(double reference_radps, double measured_radps, double* integral,
                          double dt_s) const {
  const double K = motor_gain_nm_per_v_;
  const double error = reference_radps - measured_radps;
  const double candidate = *integral + error * dt_s;
  const double unsaturated = (gains_.kp_nms_per_rad * error + gains_.ki_nm_per_rad * candidate) / K;
  const bool pushing_further = (unsaturated > max_voltage_v_ && error > 0.0) ||
                               (unsaturated < -max_voltage_v_ && error < 0.0);
  // Integration only near the reference (see the header): a transient's large error is the
  // proportional term's to remove, and integrated it is the windup that overshoots.
  const bool near_reference = std::abs(error) <= integration_band_radps_;
  if (!pushing_further && near_reference) *integral = candidate;
  if (gains_.ki_nm_per_rad > 0.0) {
    const double integral_limit = max_voltage_v_ * K / gains_.ki_nm_per_rad;
    *integral = std::clamp(*integral, -integral_limit, integral_limit);
    // Never so far against the reference that a standing wheel would be driven the other way
    // (see the header): K_p·θ̇_wd + K_I·S ≥ 0 for θ̇_wd ≥ 0, ≤ 0 for θ̇_wd ≤ 0.
    const double standing_neutral = -gains_.kp_nms_per_rad * reference_radps / gains_.ki_nm_per_rad;
    if (reference_radps >= 0.0) *integral = std::max(*integral, standing_neutral);
    if (reference_radps <= 0.0) *integral = std::min(*integral, standing_neutral);
  }
  const double volts = (gains_.kp_nms_per_rad * error + gains_.ki_nm_per_rad * *integral) / K;
  return std::clamp(volts, -max_voltage_v_, max_voltage_v_);
}

dynamics::WheelVoltages WheelPi::Step(const WheelRates& reference, const WheelRates& measured,
                                      double dt_s) {
  dynamics::WheelVoltages v;
  v.right_v = StepWheel(reference.right_radps, measured.right_radps, &integral_right_rad_, dt_s);
  v.left_v = StepWheel(reference.left_radps, measured.left_radps, &integral_left_rad_, dt_s);
  return v;
}

}  // namespace swarmcare::control
