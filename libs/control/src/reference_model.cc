#include "swarmcare/control/reference_model.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::control {

ReferenceState StepReferenceModel(const ReferenceState& state, double torque_nm, double force_n,
                                  double inertia_kgm2, double mass_kg,
                                  const ReferenceModelParams& p, const MotionLimits& limits,
                                  double dt_s) {
  // x' = (u − c·x)/m  ⇒  x(t+dt) = u/c + (x − u/c)·exp(−c·dt/m)
  const double turn_ss = torque_nm / p.c_phi_nms_per_rad;
  const double speed_ss = force_n / p.c_v_ns_per_m;
  ReferenceState next;
  next.turn_rate_radps =
      turn_ss + (state.turn_rate_radps - turn_ss) *
                    std::exp(-p.c_phi_nms_per_rad * dt_s / inertia_kgm2);
  next.speed_mps =
      speed_ss + (state.speed_mps - speed_ss) * std::exp(-p.c_v_ns_per_m * dt_s / mass_kg);
  next.speed_mps = std::clamp(next.speed_mps, 0.0, limits.max_speed_mps);
  next.turn_rate_radps =
      std::clamp(next.turn_rate_radps, -limits.max_turn_rate_radps, limits.max_turn_rate_radps);
  return next;
}

}  // namespace swarmcare::control
