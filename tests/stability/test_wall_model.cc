// The nonlinear wall model of Figure 4 and its linearisation (eq 13-35 with E4-E9).
#include "swarmcare/stability/wall_model.h"

#include <gtest/gtest.h>

#include <random>

#include "swarmcare/stability/analysis.h"

namespace swarmcare::stability {
namespace {

StabilityParams Paper() {
  StabilityParams p;
  p.half_track_m = 0.15;
  p.layout = PaperProximityLayout(0.15);
  p.reference = {2.0, 20.0, 4.0, 1.0, 20.0, 20.0};
  p.shape = {0.1, 0.2, 0.6};
  return p;
}

TEST(WallModel, RayCastOfThePaperLayoutIsEq13) {
  // Figure 4: side walls at ±(W + L), wall ahead at D + L; sensors at the front corners.
  const StabilityParams p = Paper();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-0.1, 0.1), ang(-0.3, 0.3);
  const OperatingPoint op{0.35, 0.4, 0.5};
  for (int i = 0; i < 500; ++i) {
    const double x = pos(rng), y = pos(rng), phi = ang(rng);
    const auto eq13 = Eq13Distances(p.half_track_m, op, x, y, phi);
    const auto ray = RayCastDistances(p.layout, p.half_track_m, op, x, y, phi);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(ray[k], eq13[k], 1e-12) << "sensor " << k;
  }
}

TEST(WallModel, DistancesAtTheCentreAreWAndD) {
  const auto d = Eq13Distances(0.15, {0.35, 0.45, 0.5}, 0, 0, 0);
  EXPECT_DOUBLE_EQ(d[0], 0.35);
  EXPECT_DOUBLE_EQ(d[3], 0.35);
  EXPECT_DOUBLE_EQ(d[1], 0.45);
  EXPECT_DOUBLE_EQ(d[2], 0.45);
}

// The closed-form A_φ (eq 27, E4-E6, E9) and A_v (eq 34) against a finite-difference Jacobian of
// the nonlinear model (eq 13, 21, 25, 30), at random operating points inside the sensing band.
TEST(WallModel, ClosedFormLinearisationMatchesFiniteDifferenceJacobian) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    StabilityParams p = Paper();
    p.reference.alpha1_nm = 0.5 + 5 * u(rng);
    p.reference.alpha2_nm = 0.5 + 5 * u(rng);
    p.reference.c_phi_nms_per_rad = 0.5 + 3 * u(rng);
    p.reference.beta1_n = 1 + 40 * u(rng);
    p.reference.beta2_ns_per_m = 1 + 40 * u(rng);
    const double band = p.shape.d_max_m - p.shape.d_bar_m;
    const OperatingPoint op{p.shape.d_bar_m + band * (0.05 + 0.9 * u(rng)),
                            p.shape.d_bar_m + band * (0.05 + 0.9 * u(rng)), 0.05 + 0.8 * u(rng)};
    const Analysis a = AnalyzeClosedForm(p, op);
    for (DistanceModel model : {DistanceModel::kEq13, DistanceModel::kRayCast}) {
      const auto J = WallModelJacobian(p, op, model);
      const Eigen::Matrix3d heading = J.block<3, 3>(0, 0);
      const Eigen::Matrix2d translation = J.block<2, 2>(3, 3);
      EXPECT_LT((heading - a.heading.A).norm(), 1e-5 * (1 + a.heading.A.norm()))
          << "A_phi closed form:\n" << a.heading.A << "\nfinite differences:\n" << heading;
      EXPECT_LT((translation - a.translation.A).norm(), 1e-5 * (1 + a.translation.A.norm()))
          << "A_v closed form:\n" << a.translation.A << "\nfinite differences:\n" << translation;
      // The paper's layout decouples heading from forward motion.
      const double coupling = J.block<3, 2>(0, 3).norm() + J.block<2, 3>(3, 0).norm();
      EXPECT_LT(coupling, 1e-5);
    }
  }
}

}  // namespace
}  // namespace swarmcare::stability
