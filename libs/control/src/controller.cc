#include "swarmcare/control/controller.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::control {

Controller::Controller(const ControllerParams& params)
    : params_(params),
      shape_(params.shape),
      pi_(params.pi, params.body.motor_gain_nm_per_v, params.limits.max_voltage_v,
          params.pi_integration_band_radps),
      escape_(params),
      swept_path_(params.swept_path, params.proximity, params.control_period_s) {}

void Controller::Reset() {
  pi_.Reset();
  reference_ = {};
  escape_.Reset();
  swept_path_.Reset();
}

ControlOutputs Controller::Step(const ControlInputs& raw, ControlMode mode) {
  // Non-finite inputs never reach the integrators: an unknown distance counts as touching (the
  // shape function's rule for NaN), an unknown approach rate as no approach, a broken pose or
  // wheel rate as a reason to stop.
  ControlInputs in = raw;
  for (double& rate : in.approach_rate_mps)
    if (!std::isfinite(rate)) rate = 0.0;
  const bool feedback_ok = std::isfinite(in.measured_wheel_rates.right_radps) &&
                           std::isfinite(in.measured_wheel_rates.left_radps) &&
                           std::isfinite(in.pose.x_m) && std::isfinite(in.pose.y_m) &&
                           std::isfinite(in.pose.heading_rad) && std::isfinite(in.target.slot.x) &&
                           std::isfinite(in.target.slot.y) && std::isfinite(in.target.heading_rad) &&
                           std::isfinite(in.target.speed_mps);
  if (!feedback_ok) {
    Reset();
    return {};  // zero volts
  }
  ControlOutputs out;
  // Wheel odometry over the last period, for the swept-path limiter's memory.
  const dynamics::BodyVelocity own = dynamics::BodyVelocityFromWheels(
      in.measured_wheel_rates.right_radps, in.measured_wheel_rates.left_radps, params_.body);
  const double swept_limit_mps = swept_path_.Step(in.obstacle_distance_m, own.speed_mps * params_.control_period_s,
                                                  own.turn_rate_radps * params_.control_period_s, in.keep_range);
  for (int i = 0; i < 4; ++i) out.shape_values[i] = shape_.Value(in.obstacle_distance_m[i]);
  out.virtual_forces = ComputeVirtualForces(out.shape_values, in.approach_rate_mps,
                                            reference_.speed_mps, params_.reference);

  if (mode == ControlMode::kProtectiveStop) {
    reference_ = {};
  } else {
    if (mode == ControlMode::kFollow) {
      out.following = ComputeFollowingInputs(in.pose, in.target, params_.following,
                                             params_.reference, params_.limits);
      if (in.detour_allowed)
        out.following = escape_.Step({in.pose, in.target, out.following, in.obstacle_distance_m,
                                      reference_.speed_mps});
      else
        escape_.ReturnToDirect();
      // The detour law steers along the obstacle on purpose; only the direct pull yields.
      if (!escape_.status().detouring())
        out.following.tau_u_nm = YieldToSideObstacle(out.following.tau_u_nm, out.shape_values,
                                                     params_.following.side_yield);
    } else {
      escape_.ReturnToDirect();  // hold: no slot to detour towards
    }
    const VirtualForces& vf = out.virtual_forces;
    const double torque = out.following.tau_u_nm + vf.tau1_nm + vf.tau2_nm;  // eq 7
    const double force = out.following.f_u_n - vf.f1_n - vf.f2_n;            // eq 7
    reference_ = StepReferenceModel(reference_, torque, force, params_.body.inertia_kgm2,
                                    params_.body.mass_kg, params_.reference, params_.limits,
                                    params_.control_period_s);
    // The safety layer under eq 7: never faster than the robot can stop in before what it senses
    // (or sensed within memory_s) in its path (swept_path.h), nor than the node's cap
    // (ControlInputs::max_forward_speed_mps).
    reference_.speed_mps = std::min({reference_.speed_mps, swept_limit_mps, in.max_forward_speed_mps});
  }
  out.escape = escape_.status();  // protective stop: kept as it was (frozen)
  out.reference = reference_;
  out.wheel_references =
      WheelReferences(reference_.speed_mps, reference_.turn_rate_radps, params_.body);
  // A protective stop's zero reference brakes without backing up: a robot stopped for someone must
  // not roll into whoever is behind it (the standing bound in wheel_pi.h).
  out.voltages = pi_.Step(out.wheel_references, in.measured_wheel_rates, params_.control_period_s);
  if (!std::isfinite(out.voltages.right_v) || !std::isfinite(out.voltages.left_v)) {
    Reset();
    out.voltages = {};
  }
  return out;
}

}  // namespace swarmcare::control
