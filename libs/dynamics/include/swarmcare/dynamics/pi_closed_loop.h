// Appendix A.9: the linear closed loop of the wheel PI (eq 11 with E3) and the plant (eq 5),
//   ẋ = A·x + B·u,  x = [v, φ̇, S_r, S_l],  u = [v_d, φ̇_d],
// S_w = ∫(θ̇_wd − θ̇_w)dt the integrated wheel-rate errors (A.3, A.6), coefficients A.10 with R the
// wheel radius throughout (E10). The disturbance term D of A.9 is omitted (no external forces).
// Valid while the voltages stay below saturation.
#pragma once

#include <Eigen/Core>

#include "swarmcare/dynamics/plant.h"

namespace swarmcare::dynamics {

struct PiGains {
  double kp_nms_per_rad = 1.0;  // K_p
  double ki_nm_per_rad = 20.0;  // K_I
};

struct PiClosedLoop {
  Eigen::Matrix4d A;
  Eigen::Matrix<double, 4, 2> B;
};

PiClosedLoop PiClosedLoopA9(const BodyParams& params, const PiGains& gains);

}  // namespace swarmcare::dynamics
