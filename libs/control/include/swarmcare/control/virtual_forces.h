// Virtual torques and forces of eq 8 with erratum E2, for the sensor index order of eq 8
// (0 right, 1 front-right looking ahead, 2 front-left looking ahead, 3 left):
//   τ1 = sgn(v)·α1·(s0 + s1 − s2 − s3)     turns away from obstacles (right → left)
//   τ2 = α2·(s0 + s2 − s1 − s3)            turns parallel to walls
//   F1 = β1·(s1 + s2)                      brakes for obstacles ahead
//   F2 = −β2·(min(ḋ1, 0) + min(ḋ2, 0))     brakes for approaching obstacles (E2: ≥ 0)
// They enter eq 7 as +τ1 + τ2 and −F1 − F2.
#pragma once

#include <array>

#include "swarmcare/control/params.h"

namespace swarmcare::control {

struct VirtualForces {
  double tau1_nm = 0.0;
  double tau2_nm = 0.0;
  double f1_n = 0.0;
  double f2_n = 0.0;
};

// shape_values: s(d_i), i = 0..3. approach_rates_mps: ḋ1, ḋ2 (negative = approaching).
// sgn(v) takes +1 at v = 0: the robot drives forwards only, and a robot that stopped at an
// obstacle must still be turned away from it.
VirtualForces ComputeVirtualForces(const std::array<double, 4>& shape_values,
                                   const std::array<double, 2>& approach_rates_mps,
                                   double speed_mps, const ReferenceModelParams& gains);

}  // namespace swarmcare::control
