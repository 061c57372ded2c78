// Eq 9-10 with E1.
#include "swarmcare/control/shape_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarmcare::control {
namespace {

const ShapeParams kShape{0.1, 0.2, 0.6};

TEST(ShapeFunction, IsOneAtDBarAndZeroAtDMax) {
  const ShapeFunction s(kShape);
  EXPECT_DOUBLE_EQ(s.Value(0.1), 1.0);
  EXPECT_DOUBLE_EQ(s.Value(0.0), 1.0);
  EXPECT_DOUBLE_EQ(s.Value(0.6), 0.0);
}

TEST(ShapeFunction, E1IsZeroBeyondDMaxNotOne) {
  const ShapeFunction s(kShape);
  EXPECT_DOUBLE_EQ(s.Value(0.61), 0.0);
  EXPECT_DOUBLE_EQ(s.Value(5.0), 0.0);
  EXPECT_DOUBLE_EQ(s.Value(std::numeric_limits<double>::infinity()), 0.0);
}

TEST(ShapeFunction, IsContinuousAtBothEnds) {
  const ShapeFunction s(kShape);
  const double eps = 1e-9;
  EXPECT_NEAR(s.Value(0.1 + eps), 1.0, 1e-8);
  EXPECT_NEAR(s.Value(0.6 - eps), 0.0, 1e-8);
}

TEST(ShapeFunction, DecreasesMonotonicallyInTheBand) {
  const ShapeFunction s(kShape);
  double previous = s.Value(0.1);
  for (int i = 1; i <= 1000; ++i) {
    const double d = 0.1 + 0.5 * i / 1000.0;
    const double v = s.Value(d);
    EXPECT_LT(v, previous) << "at d = " << d;
    EXPECT_GE(v, 0.0);
    previous = v;
  }
}

TEST(ShapeFunction, MatchesEq10Midband) {
  const ShapeFunction s(kShape);
  const double b = std::exp(-0.25 / (2 * 0.04)), a = 1 - b;
  const double d = 0.35;
  EXPECT_NEAR(s.Value(d), (std::exp(-0.0625 / 0.08) - b) / a, 1e-15);
}

TEST(ShapeFunction, SlopeIsMinusTheDerivative) {
  const ShapeFunction s(kShape);
  for (double d = 0.12; d < 0.59; d += 0.01) {
    const double h = 1e-6;
    const double numeric = -(s.Value(d + h) - s.Value(d - h)) / (2 * h);
    EXPECT_NEAR(s.Slope(d), numeric, 1e-6) << "at d = " << d;
  }
  EXPECT_EQ(s.Slope(0.05), 0.0);
  EXPECT_EQ(s.Slope(0.7), 0.0);
}

TEST(ShapeFunction, NanCountsAsNear) {
  const ShapeFunction s(kShape);
  EXPECT_EQ(s.Value(std::numeric_limits<double>::quiet_NaN()), 1.0);
}

}  // namespace
}  // namespace swarmcare::control
