#include "swarmcare/stability/wall_model.h"

#include <cmath>
#include <limits>

#include "swarmcare/control/shape_function.h"
#include "swarmcare/control/virtual_forces.h"

namespace swarmcare::stability {

namespace {
constexpr double kNoWall = std::numeric_limits<double>::infinity();
}

std::array<double, 4> Eq13Distances(double L, const OperatingPoint& op, double x_s, double y_s,
                                    double phi_s) {
  const double W = op.corridor_half_width_m;
  const double c = std::cos(phi_s), t = std::tan(phi_s);
  std::array<double, 4> d;
  d[0] = (W + L - x_s) / c - L + L * t;  // eq 13
  d[3] = (W + L + x_s) / c - L - L * t;
  if (op.wall_ahead_m) {
    const double D = *op.wall_ahead_m;
    d[1] = (D + L - y_s) / c - L * t - L;
    d[2] = (D + L - y_s) / c + L * t - L;
  } else {
    d[1] = d[2] = kNoWall;
  }
  return d;
}

std::array<double, 4> RayCastDistances(const ProximityLayout& layout, double L,
                                       const OperatingPoint& op, double x_s, double y_s,
                                       double phi_s) {
  // Figure 4 frame: x right, y forward. Robot forward f and left l unit vectors.
  const double sp = std::sin(phi_s), cp = std::cos(phi_s);
  const Vec2 forward{-sp, cp}, left{-cp, -sp};
  const double wall_x = op.corridor_half_width_m + L;
  std::array<double, 4> d;
  for (int i = 0; i < 4; ++i) {
    const ProximityMount& m = layout[i];
    const Vec2 origin{x_s + m.x_m * forward.x + m.y_m * left.x,
                      y_s + m.x_m * forward.y + m.y_m * left.y};
    const double ch = std::cos(m.heading_rad), sh = std::sin(m.heading_rad);
    const Vec2 dir{ch * forward.x + sh * left.x, ch * forward.y + sh * left.y};
    double best = kNoWall;
    if (dir.x > 1e-12) best = std::min(best, (wall_x - origin.x) / dir.x);
    if (dir.x < -1e-12) best = std::min(best, (-wall_x - origin.x) / dir.x);
    if (op.wall_ahead_m && dir.y > 1e-12)
      best = std::min(best, (*op.wall_ahead_m + L - origin.y) / dir.y);
    d[i] = best >= 0.0 ? best : kNoWall;
  }
  return d;
}

WallState WallModelDerivatives(const StabilityParams& p, const OperatingPoint& op,
                               const WallState& z, DistanceModel model) {
  const double phi = z[0], phi_rate = z[1], x_s = z[2], y_s = z[3], y_rate = z[4];
  const double nu0 = op.speed_mps;
  const double L = p.half_track_m;
  auto distances = [&](double xs, double ys, double ph) {
    return model == DistanceModel::kEq13 ? Eq13Distances(L, op, xs, ys, ph)
                                         : RayCastDistances(p.layout, L, op, xs, ys, ph);
  };
  const std::array<double, 4> d = distances(x_s, y_s, phi);
  const control::ShapeFunction shape(p.shape);
  std::array<double, 4> s;
  for (int i = 0; i < 4; ++i) s[i] = shape.Value(d[i]);

  // ḋ_i along the motion: ∇d_i · (ẋ, ẏ, φ̇), with ẋ from (25) and the gradient by central
  // differences of the (smooth) distance function.
  const double x_rate = -nu0 * std::sin(phi);
  const double h = 1e-5;
  const auto dxp = distances(x_s + h, y_s, phi), dxm = distances(x_s - h, y_s, phi);
  const auto dyp = distances(x_s, y_s + h, phi), dym = distances(x_s, y_s - h, phi);
  const auto dpp = distances(x_s, y_s, phi + h), dpm = distances(x_s, y_s, phi - h);
  std::array<double, 2> approach{};
  for (int k = 0; k < 2; ++k) {
    const int i = k + 1;
    if (!std::isfinite(d[i])) continue;
    approach[k] = (dxp[i] - dxm[i]) / (2 * h) * x_rate + (dyp[i] - dym[i]) / (2 * h) * y_rate +
                  (dpp[i] - dpm[i]) / (2 * h) * phi_rate;
  }
  const control::VirtualForces vf = control::ComputeVirtualForces(s, {0.0, 0.0}, nu0, p.reference);
  // F2 on its approaching branch: −β2·(ḋ1 + ḋ2) (E2), so that its linearisation is 2β2·ẏ (eq 31).
  const double f2 = -p.reference.beta2_ns_per_m * (approach[0] + approach[1]);

  WallState dz;
  dz[0] = phi_rate;
  dz[1] = (vf.tau1_nm + vf.tau2_nm - p.reference.c_phi_nms_per_rad * phi_rate) / p.inertia_kgm2;
  dz[2] = x_rate;
  dz[3] = y_rate;
  dz[4] = (-p.reference.c_v_ns_per_m * y_rate - vf.f1_n - f2) / p.mass_kg;
  return dz;
}

Eigen::Matrix<double, 5, 5> WallModelJacobian(const StabilityParams& p, const OperatingPoint& op,
                                              DistanceModel model) {
  Eigen::Matrix<double, 5, 5> jac;
  const WallState zero = WallState::Zero();
  const double h = 1e-6;
  for (int j = 0; j < 5; ++j) {
    WallState plus = zero, minus = zero;
    if (j == 4) {
      // ẏ > 0 is approaching the wall ahead: one-sided difference on that branch.
      plus[j] = h;
      jac.col(j) = (WallModelDerivatives(p, op, plus, model) -
                    WallModelDerivatives(p, op, zero, model)) / h;
    } else {
      plus[j] = h;
      minus[j] = -h;
      jac.col(j) = (WallModelDerivatives(p, op, plus, model) -
                    WallModelDerivatives(p, op, minus, model)) / (2.0 * h);
    }
  }
  return jac;
}

}  // namespace swarmcare::stability
