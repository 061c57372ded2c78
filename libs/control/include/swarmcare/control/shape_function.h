// Shape function of the virtual forces, eq 9-10 with erratum E1:
//   s(d) = 1                                         d ≤ d̄
//   s(d) = (exp(−(d − d̄)²/(2σ²)) − b) / a            d̄ < d < d_max
//   s(d) = 0                                         d ≥ d_max     (E1: printed as 1)
//   b = exp(−(d_max − d̄)²/(2σ²)),  a = 1 − b         (10)
// so s is continuous, 1 at d̄, 0 at d_max and decreasing in between.
// Slope(d) = −ds/dd = (d − d̄)/(a·σ²)·exp(−(d − d̄)²/(2σ²)) on the band, the p_W / p_D of eq 16/18.
#pragma once

#include "swarmcare/control/params.h"

namespace swarmcare::control {

class ShapeFunction {
 public:
  // Requires 0 ≤ d̄ < d_max and σ > 0 (validated at configuration load).
  explicit ShapeFunction(const ShapeParams& params);

  // s(d). A NaN distance counts as touching (s = 1): unknown is treated as near, never as free.
  double Value(double distance_m) const;
  // −ds/dd, ≥ 0; 0 outside (d̄, d_max).
  double Slope(double distance_m) const;

  const ShapeParams& params() const { return params_; }

 private:
  ShapeParams params_;
  double a_ = 1.0;
  double b_ = 0.0;
  double inv_two_sigma_sq_ = 1.0;
};

}  // namespace swarmcare::control
