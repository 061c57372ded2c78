#include "swarmcare/control/shape_function.h"

#include <cmath>

namespace swarmcare::control {

ShapeFunction::ShapeFunction(const ShapeParams& params) : params_(params) {
  inv_two_sigma_sq_ = 1.0 / (2.0 * params.sigma_m * params.sigma_m);
  const double span = params.d_max_m - params.d_bar_m;
  b_ = std::exp(-span * span * inv_two_sigma_sq_);  // eq 10
  a_ = 1.0 - b_;
}

double ShapeFunction::Value(double d) const {
  if (!(d > params_.d_bar_m)) return 1.0;  // also NaN
  if (d >= params_.d_max_m) return 0.0;    // E1
  const double e = d - params_.d_bar_m;
  return (std::exp(-e * e * inv_two_sigma_sq_) - b_) / a_;
}

double ShapeFunction::Slope(double d) const {
  if (!(d > params_.d_bar_m) || d >= params_.d_max_m) return 0.0;
  const double e = d - params_.d_bar_m;
  return e / (a_ * params_.sigma_m * params_.sigma_m) * std::exp(-e * e * inv_two_sigma_sq_);
}

}  // namespace swarmcare::control
