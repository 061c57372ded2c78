#include "swarmcare/control/virtual_forces.h"

#include <algorithm>

namespace swarmcare::control {

VirtualForces ComputeVirtualForces(const std::array<double, 4>& s,
                                   const std::array<double, 2>& ddot, double speed_mps,
                                   const ReferenceModelParams& g) {
  const double sgn_v = speed_mps < 0.0 ? -1.0 : 1.0;
  VirtualForces f;
  f.tau1_nm = sgn_v * g.alpha1_nm * (s[0] + s[1] - s[2] - s[3]);
  f.tau2_nm = g.alpha2_nm * (s[0] + s[2] - s[1] - s[3]);
  f.f1_n = g.beta1_n * (s[1] + s[2]);
  f.f2_n = -g.beta2_ns_per_m * (std::min(ddot[0], 0.0) + std::min(ddot[1], 0.0));  // E2
  return f;
}

}  // namespace swarmcare::control
