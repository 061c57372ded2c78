// Eq 11 (E3) and eq 12, saturation and anti-windup.
#include "swarmcare/control/wheel_pi.h"

#include <gtest/gtest.h>

namespace swarmcare::control {
namespace {

const dynamics::BodyParams kBody{10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5};

TEST(WheelReferences, Eq12) {
  const WheelRates r = WheelReferences(0.5, 1.0, kBody);
  EXPECT_DOUBLE_EQ(r.right_radps, (0.5 + 0.14) / 0.05);
  EXPECT_DOUBLE_EQ(r.left_radps, (0.5 - 0.14) / 0.05);
}

TEST(WheelPi, E3LeftWheelUsesTheLeftWheelRate) {
  WheelPi a({1.0, 20.0}, 0.5, 24.0), b({1.0, 20.0}, 0.5, 24.0);
  // Same left reference and left measurement, very different right measurement.
  const auto va = a.Step({5.0, 5.0}, {0.0, 4.0}, 0.01);
  const auto vb = b.Step({5.0, 5.0}, {9.0, 4.0}, 0.01);
  EXPECT_DOUBLE_EQ(va.left_v, vb.left_v);
  EXPECT_NE(va.right_v, vb.right_v);
  // K·V = K_p·e + K_I·e·dt  ⇒  V = (1·1 + 20·1·0.01)/0.5 = 2.4 V
  EXPECT_NEAR(va.left_v, 2.4, 1e-12);
}

TEST(WheelPi, SaturatesAndDoesNotWindUp) {
  WheelPi pi({1.0, 20.0}, 0.5, 24.0);
  for (int i = 0; i < 1000; ++i) {
    const auto v = pi.Step({100.0, -100.0}, {0.0, 0.0}, 0.01);
    EXPECT_LE(v.right_v, 24.0);
    EXPECT_GE(v.left_v, -24.0);
  }
  // The integral alone never asks for more than V_max: |K_I·S/K| ≤ 24 V.
  EXPECT_LE(20.0 * pi.integral_right_rad() / 0.5, 24.0 + 1e-9);
  // When the error reverses, the output leaves saturation at once instead of unwinding for
  // seconds: one step with error −1 rad/s gives (−1 + 20·S)/0.5 < 24 V.
  const auto v = pi.Step({-1.0, 1.0}, {0.0, 0.0}, 0.01);
  EXPECT_LT(v.right_v, 24.0);
  EXPECT_GT(v.left_v, -24.0);
}

// Braking for a protective stop: each wheel's voltage opposes its rate and is at most the
// proportional term's; the integral unwinds towards zero and stops there.
TEST(WheelPi, BrakingOpposesTheRateNoMoreThanTheProportionalTermAndUnwindsTheIntegralToZero) {
  WheelPi pi({1.0, 20.0}, 0.5, 24.0);
  for (int i = 0; i < 50; ++i) pi.Step({10.0, -4.0}, {9.0, -3.5}, 0.01);  // driving, integrals built up
  ASSERT_GT(pi.integral_right_rad(), 0.0);
  ASSERT_LT(pi.integral_left_rad(), 0.0);
  for (const double rate : {9.0, 3.0, 0.5, 0.0}) {
    const auto v = pi.Brake({rate, -rate}, 0.01);
    const double proportional_v = 1.0 * rate / 0.5;
    EXPECT_LE(v.right_v, 0.0) << rate;
    EXPECT_GE(v.right_v, -proportional_v) << rate;
    EXPECT_GE(v.left_v, 0.0) << rate;
    EXPECT_LE(v.left_v, proportional_v) << rate;
    EXPECT_GE(pi.integral_right_rad(), 0.0) << rate;
    EXPECT_LE(pi.integral_left_rad(), 0.0) << rate;
  }
  for (int i = 0; i < 100; ++i) pi.Brake({2.0, -2.0}, 0.01);
  EXPECT_EQ(pi.integral_right_rad(), 0.0);
  EXPECT_EQ(pi.integral_left_rad(), 0.0);
  const auto standing = pi.Brake({0.0, 0.0}, 0.01);
  EXPECT_EQ(standing.right_v, 0.0);
  EXPECT_EQ(standing.left_v, 0.0);
}

// Whatever the integral holds when the stop begins, none of it is left once the wheel stands: one
// wound against the motion (a stop begun while decelerating), and one near its limit that the
// saturated braking does not unwind (conditional integration freezes it). Left over, either would
// move the robot as it drives off: back, or forward at up to V_max.
TEST(WheelPi, BrakingToAStandLeavesNoIntegralWhateverItHeldAtTheStart) {
  for (const bool against_the_motion : {true, false}) {
    WheelPi pi({1.0, 20.0}, 0.5, 24.0);
    // Right wheel at 10 rad/s: commanded down to 2 rad/s (the integral goes negative), or held just
    // short of 10.5 rad/s (it winds up to where it saturates the output, near its limit).
    const double reference = against_the_motion ? 2.0 : 10.5;
    for (int i = 0; i < 200; ++i) pi.Step({reference, reference}, {10.0, 10.0}, 0.01);
    ASSERT_TRUE(against_the_motion ? pi.integral_right_rad() < -0.1 : pi.integral_right_rad() > 0.5)
        << pi.integral_right_rad();
    // The wheel coasts down to a stand as the brake acts (a stand-in for the plant).
    double rate = 10.0;
    for (int i = 0; i < 100 && rate > 0.0; ++i) {
      const auto v = pi.Brake({rate, rate}, 0.01);
      EXPECT_LE(v.right_v, 0.0);
      EXPECT_GE(v.right_v, -1.0 * rate / 0.5);
      rate = std::max(0.0, rate - 0.5);
    }
    pi.Brake({0.0, 0.0}, 0.01);
    EXPECT_EQ(pi.integral_right_rad(), 0.0) << (against_the_motion ? "wound against the motion" : "near its limit");
    // Driving off: the first step's voltage is the proportional term's alone.
    const auto v = pi.Step({2.0, 2.0}, {0.0, 0.0}, 0.01);
    EXPECT_NEAR(v.right_v, (1.0 * 2.0 + 20.0 * 2.0 * 0.01) / 0.5, 1e-12);
  }
}

}  // namespace
}  // namespace swarmcare::control
