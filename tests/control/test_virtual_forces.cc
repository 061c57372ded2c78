// Eq 8 with E2.
#include "swarmcare/control/virtual_forces.h"

#include <gtest/gtest.h>

namespace swarmcare::control {
namespace {

const ReferenceModelParams kGains{2.0, 20.0, 4.0, 1.0, 20.0, 20.0};

TEST(VirtualForces, ObstacleOnTheRightTurnsLeft) {
  // Right side sensor 0 sees something close; τ1 + τ2 > 0 is a counter-clockwise (left) torque.
  const VirtualForces f = ComputeVirtualForces({0.8, 0.0, 0.0, 0.0}, {0.0, 0.0}, 0.5, kGains);
  EXPECT_GT(f.tau1_nm + f.tau2_nm, 0.0);
  const VirtualForces g = ComputeVirtualForces({0.0, 0.0, 0.0, 0.8}, {0.0, 0.0}, 0.5, kGains);
  EXPECT_LT(g.tau1_nm + g.tau2_nm, 0.0);
}

TEST(VirtualForces, Tau1SwapsSignWhenReversing) {
  const VirtualForces f = ComputeVirtualForces({0.8, 0.0, 0.0, 0.0}, {0.0, 0.0}, -0.3, kGains);
  EXPECT_DOUBLE_EQ(f.tau1_nm, -4.0 * 0.8);
}

TEST(VirtualForces, ObstacleAheadBrakes) {
  const VirtualForces f = ComputeVirtualForces({0.0, 0.5, 0.5, 0.0}, {0.0, 0.0}, 0.5, kGains);
  EXPECT_DOUBLE_EQ(f.f1_n, 20.0 * 1.0);
  EXPECT_DOUBLE_EQ(f.tau1_nm + f.tau2_nm, 0.0);  // symmetric: no turn
}

TEST(VirtualForces, E2ApproachingObstacleBrakesRecedingDoesNot) {
  const VirtualForces approaching =
      ComputeVirtualForces({0, 0, 0, 0}, {-0.5, -0.3}, 0.5, kGains);
  EXPECT_DOUBLE_EQ(approaching.f2_n, 20.0 * 0.8);  // −β2·(−0.5 − 0.3) > 0
  const VirtualForces receding = ComputeVirtualForces({0, 0, 0, 0}, {0.5, 0.3}, 0.5, kGains);
  EXPECT_DOUBLE_EQ(receding.f2_n, 0.0);
}

TEST(VirtualForces, Eq8Coefficients) {
  const VirtualForces f = ComputeVirtualForces({0.1, 0.2, 0.3, 0.4}, {0, 0}, 1.0, kGains);
  EXPECT_DOUBLE_EQ(f.tau1_nm, 4.0 * (0.1 + 0.2 - 0.3 - 0.4));
  EXPECT_DOUBLE_EQ(f.tau2_nm, 1.0 * (0.1 + 0.3 - 0.2 - 0.4));
  EXPECT_DOUBLE_EQ(f.f1_n, 20.0 * (0.2 + 0.3));
}

}  // namespace
}  // namespace swarmcare::control
