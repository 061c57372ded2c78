// Eq 11 (E3) and eq 12, saturation and anti-windup.
#include "swarmcare/control/wheel_pi.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "swarmcare/dynamics/plant.h"

namespace swarmcare::control {
namespace {

const dynamics::BodyParams kBody{10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5};
constexpr double kNoBand = std::numeric_limits<double>::infinity();  // integrating at any error
constexpr double kShippedBand = 1.0;                                 // robot_default.pbtxt

TEST(WheelReferences, Eq12) {
  const WheelRates r = WheelReferences(0.5, 1.0, kBody);
  EXPECT_DOUBLE_EQ(r.right_radps, (0.5 + 0.14) / 0.05);
  EXPECT_DOUBLE_EQ(r.left_radps, (0.5 - 0.14) / 0.05);
}

TEST(WheelPi, E3LeftWheelUsesTheLeftWheelRate) {
  WheelPi a({1.0, 20.0}, 0.5, 24.0, kNoBand), b({1.0, 20.0}, 0.5, 24.0, kNoBand);
  // Same left reference and left measurement, very different right measurement.
  const auto va = a.Step({5.0, 5.0}, {0.0, 4.0}, 0.01);
  const auto vb = b.Step({5.0, 5.0}, {9.0, 4.0}, 0.01);
  EXPECT_DOUBLE_EQ(va.left_v, vb.left_v);
  EXPECT_NE(va.right_v, vb.right_v);
  // K·V = K_p·e + K_I·e·dt  ⇒  V = (1·1 + 20·1·0.01)/0.5 = 2.4 V
  EXPECT_NEAR(va.left_v, 2.4, 1e-12);
}

TEST(WheelPi, SaturatesAndDoesNotWindUp) {
  WheelPi pi({1.0, 20.0}, 0.5, 24.0, kNoBand);
  for (int i = 0; i < 1000; ++i) {
    const auto v = pi.Step({100.0, -100.0}, {0.0, 0.0}, 0.01);
    EXPECT_LE(v.right_v, 24.0);
    EXPECT_GE(v.left_v, -24.0);
  }
  // The integral alone never asks for more than V_max: |K_I·S/K| ≤ 24 V.
  EXPECT_LE(20.0 * pi.integral_right_rad() / 0.5, 24.0 + 1e-9);
  // When the error reverses, the output leaves saturation at once instead of unwinding for
  // seconds: one step with error −1 rad/s gives (−1 + 20·S)/0.5 < 24 V.
  const auto v = pi.Step({99.0, -99.0}, {100.0, -100.0}, 0.01);
  EXPECT_LT(v.right_v, 24.0);
  EXPECT_GT(v.left_v, -24.0);
}

// The integral builds only while the wheel is within integration_band_radps of its reference;
// outside, it holds what it had.
TEST(WheelPi, IntegratesOnlyNearTheReference) {
  WheelPi pi({1.0, 20.0}, 0.5, 24.0, 1.0);
  pi.Step({10.0, 10.0}, {9.5, 9.0}, 0.01);  // errors 0.5 and 1.0: inside
  EXPECT_DOUBLE_EQ(pi.integral_right_rad(), 0.005);
  EXPECT_DOUBLE_EQ(pi.integral_left_rad(), 0.01);
  const auto v = pi.Step({10.0, 10.0}, {7.0, 13.0}, 0.01);  // errors ±3: outside
  EXPECT_DOUBLE_EQ(pi.integral_right_rad(), 0.005);
  EXPECT_DOUBLE_EQ(pi.integral_left_rad(), 0.01);
  EXPECT_DOUBLE_EQ(v.right_v, (1.0 * 3.0 + 20.0 * 0.005) / 0.5);
  EXPECT_DOUBLE_EQ(v.left_v, (1.0 * -3.0 + 20.0 * 0.01) / 0.5);
}

// The integral never winds so far against its wheel's reference that the wheel, standing, would
// be driven the other way: K_p·θ̇_wd + K_I·S has the sign of θ̇_wd, and S is zero for a zero reference.
TEST(WheelPi, NeverWindsSoFarAgainstTheReferenceThatAStandingWheelWouldBeDrivenBack) {
  WheelPi pi({1.0, 20.0}, 0.5, 24.0, 1.0);
  for (int i = 0; i < 50; ++i) pi.Step({10.0, -4.0}, {9.5, -3.5}, 0.01);  // driving, integrals built up
  ASSERT_GT(pi.integral_right_rad(), 0.0);
  ASSERT_LT(pi.integral_left_rad(), 0.0);
  // Braking towards a slow reference of the same sign: the integral winds against the motion,
  // down to the neutral value −K_p·θ̇_wd/K_I and no further.
  for (int i = 0; i < 200; ++i) {
    pi.Step({1.0, -1.0}, {1.8, -1.8}, 0.01);
    EXPECT_GE(pi.integral_right_rad(), -1.0 * 1.0 / 20.0 - 1e-15) << i;
    EXPECT_LE(pi.integral_left_rad(), 1.0 * 1.0 / 20.0 + 1e-15) << i;
  }
  EXPECT_DOUBLE_EQ(pi.integral_right_rad(), -0.05);
  EXPECT_DOUBLE_EQ(pi.integral_left_rad(), 0.05);
  // So a standing wheel gets no voltage against its reference ...
  const auto standing = pi.Step({1.0, -1.0}, {0.0, 0.0}, 0.01);
  EXPECT_GE(standing.right_v, 0.0);
  EXPECT_LE(standing.left_v, 0.0);
  // ... while a reference that reverses takes the integral with it.
  for (int i = 0; i < 20; ++i) pi.Step({-0.5, 0.5}, {0.0, 0.0}, 0.01);
  EXPECT_LT(pi.integral_right_rad(), 0.0);
  EXPECT_GT(pi.integral_left_rad(), 0.0);
  // A zero reference (every stop of the node): no integral at all, the proportional term alone,
  // which opposes the rate and is zero at a stand.
  for (const double rate : {16.0, 3.0, 0.5, 0.0}) {
    const auto v = pi.Step({0.0, 0.0}, {rate, -rate}, 0.01);
    EXPECT_EQ(pi.integral_right_rad(), 0.0) << rate;
    EXPECT_EQ(pi.integral_left_rad(), 0.0) << rate;
    EXPECT_DOUBLE_EQ(v.right_v, std::max(-24.0, -1.0 * rate / 0.5)) << rate;
    EXPECT_DOUBLE_EQ(v.left_v, std::min(24.0, 1.0 * rate / 0.5)) << rate;
  }
}

// Both wheels in closed loop with the plant (eq 1-4): the PI at 100 Hz, the plant RK4 at 1 kHz.
struct WheelLoop {
  explicit WheelLoop(double band_radps = kShippedBand) : pi({1.0, 20.0}, 0.5, 24.0, band_radps) {}
  void Step(double speed_mps, double turn_rate_radps) {
    const WheelRates reference = WheelReferences(speed_mps, turn_rate_radps, kBody);
    const auto v = pi.Step(reference, {plant.wheel_rate_right_radps, plant.wheel_rate_left_radps}, 0.01);
    for (int i = 0; i < 10; ++i) plant = dynamics::StepPlant(plant, v, kBody, 0.001);
  }
  dynamics::BodyVelocity Body() const {
    return dynamics::BodyVelocityFromWheels(plant.wheel_rate_right_radps, plant.wheel_rate_left_radps, kBody);
  }
  WheelPi pi;
  dynamics::PlantState plant;
};

// h_family seed 90: eq 7's virtual forces for a passer-by cut a leader's reference from 0.53 m/s
// to 0 within 0.2 s; the integral, wound against the motion, drove the wheels on through it, and
// the robot backed into the passer-by at 0.042 m/s. Here the reference is cut from 0.3-0.8 m/s,
// at once or over up to 0.5 s, to a stand or to 0.05 m/s, straight or turning in place:
// - braking straight to a stand never reverses (the standing bound: exact);
// - a cut at once never undershoots by more than 2 mm/s (the band);
// - a ramp's end still undershoots, by up to 0.026 m/s (the integral holds the ramp's braking
//   inside the band), and when the stop ends turning in place, that is the body backing up.
// Without the two rules, straight cuts went down to −0.078 m/s; the worst undershoots are in
// the lab notebook (deploy/scenarios/EXPERIMENTS.md, "Safety").
TEST(WheelPi, BrakingStraightToAStandNeverReversesAndOtherwiseUndershootsLittle) {
  double worst_undershoot_mps = 0.0;
  for (const double from_mps : {0.3, 0.53, 0.8})
    for (const double to_mps : {0.0, 0.05})
      for (const double turn_radps : {0.0, -0.5, -1.0, -1.5})
        for (const double ramp_s : {0.0, 0.1, 0.2, 0.5}) {
          WheelLoop loop;
          for (int k = 0; k < 300; ++k) loop.Step(from_mps, 0.0);
          ASSERT_NEAR(loop.Body().speed_mps, from_mps, 1e-3);
          double slowest_mps = from_mps;
          for (int k = 1; k <= 200; ++k) {
            const double to = std::min(1.0, ramp_s > 0.0 ? k * 0.01 / ramp_s : 1.0);
            loop.Step(from_mps + (to_mps - from_mps) * to, turn_radps * to);
            slowest_mps = std::min(slowest_mps, loop.Body().speed_mps);
          }
          const std::string where = std::to_string(from_mps) + " -> " + std::to_string(to_mps) +
                                    " m/s, turning " + std::to_string(turn_radps) + " rad/s, over " +
                                    std::to_string(ramp_s) + " s";
          if (to_mps == 0.0 && turn_radps == 0.0)
            EXPECT_GE(slowest_mps, -1e-4) << where;
          else if (ramp_s == 0.0)
            EXPECT_GE(slowest_mps, to_mps - 0.002) << where;
          else
            EXPECT_GE(slowest_mps, to_mps - 0.03) << where;
          worst_undershoot_mps = std::max(worst_undershoot_mps, to_mps - slowest_mps);
          EXPECT_NEAR(loop.Body().speed_mps, to_mps, 1e-4) << where;  // and settles on it
          EXPECT_NEAR(loop.Body().turn_rate_radps, turn_radps, 1e-3) << where;
        }
  std::printf("braking: worst undershoot of the body's speed reference %.4f m/s\n", worst_undershoot_mps);
}

// The integral still does its job: steady rates are held without offset, forwards, backwards and
// slowly, ramps are tracked as closely as without the band, and a reference that reverses is
// followed through zero.
TEST(WheelPi, HoldsSteadyRatesAndTracksRampsAsWithoutTheBand) {
  for (const double speed_mps : {0.5, -0.3, 0.05}) {
    WheelLoop loop;
    for (int k = 0; k < 300; ++k) loop.Step(speed_mps, 0.0);
    EXPECT_NEAR(loop.Body().speed_mps, speed_mps, 1e-4) << speed_mps;
    // The steady voltage is the integral's: C·θ̇/K on this plant.
    EXPECT_NEAR(20.0 * loop.pi.integral_right_rad() / 0.5,
                kBody.motor_damping_nms_per_rad * speed_mps / kBody.wheel_radius_m / 0.5, 1e-3)
        << speed_mps;
  }
  // Up to 0.8 m/s and down to a stand at 0.4 / 1 / 2 m/s², weaving: the worst speed lag is that of
  // the PI integrating at any error (0.0057 / 0.0109 / 0.0217 m/s, printed).
  for (const double accel_mps2 : {0.4, 1.0, 2.0}) {
    WheelLoop loop, unbounded(kNoBand);
    double lag_mps = 0.0, unbounded_lag_mps = 0.0;
    for (int k = 0; k < 600; ++k) {
      const double t = k * 0.01;
      const double top_mps = std::min(0.8, 2.0 * accel_mps2);
      const double speed_mps =
          t < 2.0 ? std::min(top_mps, accel_mps2 * t) : std::max(0.0, top_mps - accel_mps2 * (t - 2.0));
      loop.Step(speed_mps, 0.3 * std::sin(t));
      unbounded.Step(speed_mps, 0.3 * std::sin(t));
      if (k <= 10) continue;
      lag_mps = std::max(lag_mps, std::abs(loop.Body().speed_mps - speed_mps));
      unbounded_lag_mps = std::max(unbounded_lag_mps, std::abs(unbounded.Body().speed_mps - speed_mps));
    }
    std::printf("ramps at %.1f m/s²: worst lag %.4f m/s, %.4f without the band\n", accel_mps2, lag_mps,
                unbounded_lag_mps);
    EXPECT_LE(lag_mps, unbounded_lag_mps + 1e-4) << accel_mps2;
    EXPECT_LT(lag_mps, 0.003 + 0.011 * accel_mps2) << accel_mps2;
  }
  WheelLoop loop;
  double worst_lag_mps = 0.0;
  for (int k = 0; k < 400; ++k) {  // 0.4 m/s forwards to 0.4 m/s backwards over 2 s, and hold
    const double reference_mps = std::max(-0.4, 0.4 - 0.4 * k * 0.01);
    loop.Step(reference_mps, 0.0);
    if (k > 10) worst_lag_mps = std::max(worst_lag_mps, std::abs(loop.Body().speed_mps - reference_mps));
  }
  EXPECT_LT(worst_lag_mps, 0.006);
  EXPECT_NEAR(loop.Body().speed_mps, -0.4, 1e-4);
}

}  // namespace
}  // namespace swarmcare::control
