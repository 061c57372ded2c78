// The reference model of eq 7: the desired motion the wheels are asked to follow,
//   I·φ̈_d + C_φ·φ̇_d = τ_u + τ1 + τ2
//   M·v̇_d + C_v·v_d  = F_u − F1 − F2
// Both are first-order in (φ̇_d, v_d); with the inputs held over a step they are integrated
// exactly (exponential decay to the steady state τ/C_φ, F/C_v). Afterwards v_d and φ̇_d are
// saturated to the robot's limits (ERRATA.md, E11): v_d ∈ [0, v_max] — the robot has no rear
// sensors, so the model never asks it to reverse — and |φ̇_d| ≤ max turn rate.
#pragma once

#include "swarmcare/control/params.h"

namespace swarmcare::control {

struct ReferenceState {
  double speed_mps = 0.0;        // v_d
  double turn_rate_radps = 0.0;  // φ̇_d
};

// Advances eq 7 by dt with total torque τ (= τ_u + τ1 + τ2) and total force F (= F_u − F1 − F2).
ReferenceState StepReferenceModel(const ReferenceState& state, double torque_nm, double force_n,
                                  double inertia_kgm2, double mass_kg,
                                  const ReferenceModelParams& params, const MotionLimits& limits,
                                  double dt_s);

}  // namespace swarmcare::control
