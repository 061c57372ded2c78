#include "swarmcare/control/controller.h"

namespace swarmcare::control {

Controller::Controller(const ControllerParams& params)
    : params_(params),
      shape_(params.shape),
      pi_(params.pi, params.body.motor_gain_nm_per_v, params.limits.max_voltage_v) {}

void Controller::Reset() {
  pi_.Reset();
  reference_ = {};
}

ControlOutputs Controller::Step(const ControlInputs& in, ControlMode mode) {
  ControlOutputs out;
  for (int i = 0; i < 4; ++i) out.shape_values[i] = shape_.Value(in.obstacle_distance_m[i]);
  out.virtual_forces = ComputeVirtualForces(out.shape_values, in.approach_rate_mps,
                                            reference_.speed_mps, params_.reference);

  if (mode == ControlMode::kProtectiveStop) {
    reference_ = {};
  } else {
    if (mode == ControlMode::kFollow) {
      out.following = ComputeFollowingInputs(in.pose, in.target, params_.following,
                                             params_.reference, params_.limits);
    }
    const VirtualForces& vf = out.virtual_forces;
    const double torque = out.following.tau_u_nm + vf.tau1_nm + vf.tau2_nm;  // eq 7
    const double force = out.following.f_u_n - vf.f1_n - vf.f2_n;            // eq 7
    reference_ = StepReferenceModel(reference_, torque, force, params_.body.inertia_kgm2,
                                    params_.body.mass_kg, params_.reference, params_.limits,
                                    params_.control_period_s);
  }
  out.reference = reference_;
  out.wheel_references =
      WheelReferences(reference_.speed_mps, reference_.turn_rate_radps, params_.body);
  out.voltages = pi_.Step(out.wheel_references, in.measured_wheel_rates, params_.control_period_s);
  return out;
}

}  // namespace swarmcare::control
