// Wheel references (eq 12) and the wheel-rate PI (eq 11 with erratum E3):
//   θ̇_rd = (v_d + L·φ̇_d)/R,   θ̇_ld = (v_d − L·φ̇_d)/R                    (12)
//   K·V_w = K_p·(θ̇_wd − θ̇_w) + K_I·∫(θ̇_wd − θ̇_w)dt,  w ∈ {r, l}          (11, E3: θ̇_l on the left)
// The voltage is saturated at ±V_max; anti-windup by conditional integration (the integral is
// frozen while the output is saturated in the direction the error pushes) and by clamping the
// integral so that its share alone never exceeds V_max (PARAMETERS.md: "integrator clamped at
// saturation"). The integral uses the discrete sum over control periods.
//
// Braking towards a reference wound the integral up against the motion, and when the wheel got
// there the integral drove it on through. In h_family seed 90, eq 7's virtual forces for a
// passer-by cut a leader's reference from 0.53 m/s to 0 within 0.2 s, and it backed into the
// passer-by at 0.042 m/s; from 0.8 m/s a wheel went to −0.08 m/s at the rim. Two rules keep a
// wheel from passing its reference:
// - The integral builds only while the error is within integration_band_radps (1 rad/s, 5 cm/s at
//   the rim). A transient's large error is the proportional term's to remove; the integral is for
//   the steady voltage a rate needs, and for ramps, whose lag stays inside the band up to about
//   4 m/s² (0.2 rad/s at 1 m/s²). Outside the band the error is not integrated (the bound below
//   may still move the integral). The band must exceed the proportional term's steady error,
//   (C·θ̇_w + load)/(K_p + C): 0.96 rad/s at the shipped robot's top speed and turn rate together
//   (20 rad/s at the wheel), so the margin there is thin; beyond it that wheel keeps that error.
// - It never winds so far against its wheel's reference that the wheel, standing, would be driven
//   the other way: K_p·θ̇_wd + K_I·S keeps the sign of θ̇_wd, and S is zero for a zero reference.
//   So a wheel braking towards a forward reference never gets less than −K_p·θ̇_w/K, under which
//   it comes to rest without passing zero while K_p·T/J_eff < 1, J_eff = (M·R² + 2J)/2 ≈
//   0.0175 kg·m² with the shipped body (K_p < 1.75 at 100 Hz; shipped 1.0); and a zero reference
//   (every stop of the node) is held by the proportional term alone. A stop that ends turning in
//   place still undershoots: the wheel turning backwards is driven past its reference, and the
//   body backs up by up to 0.026 m/s (test_wheel_pi.cc).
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
  WheelPi(const dynamics::PiGains& gains, double motor_gain_nm_per_v, double max_voltage_v,
          double integration_band_radps);

  // One control period: returns the voltages to hold until the next call.
  dynamics::WheelVoltages Step(const WheelRates& reference, const WheelRates& measured,
                               double dt_s);
  void Reset();

  double integral_right_rad() const { return integral_right_rad_; }  // S_r (A.3)
  double integral_left_rad() const { return integral_left_rad_; }    // S_l (A.6)

 private:
  double StepWheel(double reference_radps, double measured_radps, double* integral_rad, double dt_s) const;

  dynamics::PiGains gains_;
  double motor_gain_nm_per_v_ = 1.0;
  double max_voltage_v_ = 0.0;
  double integration_band_radps_ = 1.0;
  double integral_right_rad_ = 0.0;
  double integral_left_rad_ = 0.0;
};

}  // namespace swarmcare::control
