// Wheel references (eq 12) and the wheel-rate PI (eq 11 with erratum E3):
//   θ̇_rd = (v_d + L·φ̇_d)/R,   θ̇_ld = (v_d − L·φ̇_d)/R                    (12)
//   K·V_w = K_p·(θ̇_wd − θ̇_w) + K_I·∫(θ̇_wd − θ̇_w)dt,  w ∈ {r, l}          (11, E3: θ̇_l on the left)
// The voltage is saturated at ±V_max; anti-windup by conditional integration (the integral is
// frozen while the output is saturated in the direction the error pushes) and by clamping the
// integral so that its share alone never exceeds V_max (PARAMETERS.md: "integrator clamped at
// saturation"). The integral uses the discrete sum over control periods.
#pragma once

#include "swarmcare/control/params.h"
#include "swarmcare/dynamics/plant.h"

namespace swarmcare::control {

struct WheelRates {
  double right_radps = 0.0;
  double left_radps = 0.0;
};

// Eq 12.
WheelRates WheelReferences(double speed_mps, double turn_rate_radps,
                           const dynamics::BodyParams& body);

class WheelPi {
 public:
  WheelPi() = default;
  WheelPi(const dynamics::PiGains& gains, double motor_gain_nm_per_v, double max_voltage_v);

  // One control period: returns the voltages to hold until the next call.
  dynamics::WheelVoltages Step(const WheelRates& reference, const WheelRates& measured,
                               double dt_s);
  // A protective stop's braking, towards a zero rate. The PI run to a zero reference backed the
  // robot up (to -0.06 m/s at the rims): its integral, wound up against the motion while the
  // saturated P term braked, drove the wheels backwards once they stood. Here each wheel's
  // voltage only opposes its rate and is at most the proportional term's (zero at standstill),
  // and the integral unwinds towards zero but not past it, and is cleared once the wheel stands
  // (below 0.2 rad/s), so driving off after the stop starts from a clean state. Every stop of the
  // node brakes so, the stop for the rehabilitee (Figure 6) included.
  dynamics::WheelVoltages Brake(const WheelRates& measured, double dt_s);
  void Reset();

  double integral_right_rad() const { return integral_right_rad_; }  // S_r (A.3)
  double integral_left_rad() const { return integral_left_rad_; }    // S_l (A.6)

 private:
  double StepWheel(double error_radps, double* integral_rad, double dt_s) const;
  double BrakeWheel(double rate_radps, double* integral_rad, double dt_s) const;

  dynamics::PiGains gains_;
  double motor_gain_nm_per_v_ = 1.0;
  double max_voltage_v_ = 0.0;
  double integral_right_rad_ = 0.0;
  double integral_left_rad_ = 0.0;
};

}  // namespace swarmcare::control
