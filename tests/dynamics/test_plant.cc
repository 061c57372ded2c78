// The plant of eq 1-4: derived form eq 5, steady states, kinematics, integrator order.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swarmcare/dynamics/plant.h"
#include "swarmcare/dynamics/rk4.h"

namespace swarmcare::dynamics {
namespace {

BodyParams Params() { return BodyParams{10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5}; }

PlantState Simulate(PlantState s, const WheelVoltages& u, const BodyParams& p, double t_s,
                    double dt_s = 0.001) {
  const int steps = static_cast<int>(std::lround(t_s / dt_s));
  for (int i = 0; i < steps; ++i) s = StepPlant(s, u, p, dt_s);
  return s;
}

TEST(Plant, SteadyStateSpeedUnderConstantVoltageIsEq5FixedPoint) {
  const BodyParams p = Params();
  const WheelVoltages u{1.2, 0.8};
  // Slowest time constant of eq 5: (M R² + 2J)/(2C) = 0.035/0.1 = 0.35 s; 10 s is ~30 of them.
  const PlantState s = Simulate({}, u, p, 10.0);
  const BodyVelocity v = BodyVelocityFromWheels(s.wheel_rate_right_radps, s.wheel_rate_left_radps, p);
  const BodyVelocity expected = Eq5SteadyState(u, p);
  EXPECT_NEAR(v.speed_mps, expected.speed_mps, 1e-9);
  EXPECT_NEAR(v.turn_rate_radps, expected.turn_rate_radps, 1e-9);
  // v = K R (V_r + V_l)/(2C) = 0.5·0.05·2/0.1 = 0.5 m/s
  EXPECT_NEAR(expected.speed_mps, 0.5, 1e-12);
}

TEST(Plant, DerivativesAgreeWithEq5AtRandomStates) {
  const BodyParams p = Params();
  const Eq5Matrices eq5 = Eq5(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> rate(-20.0, 20.0), volt(-24.0, 24.0), angle(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    PlantState s;
    s.heading_rad = angle(rng);
    s.wheel_rate_right_radps = rate(rng);
    s.wheel_rate_left_radps = rate(rng);
    const WheelVoltages u{volt(rng), volt(rng)};
    const PlantState d = PlantDerivatives(s, u, p);
    // v̇ and φ̈ from the wheel accelerations through eq 3.
    const BodyVelocity accel = BodyVelocityFromWheels(d.wheel_rate_right_radps, d.wheel_rate_left_radps, p);
    const BodyVelocity vel = BodyVelocityFromWheels(s.wheel_rate_right_radps, s.wheel_rate_left_radps, p);
    const Eigen::Vector3d x(vel.speed_mps, s.heading_rad, vel.turn_rate_radps);
    const Eigen::Vector3d xdot = eq5.A * x + eq5.B * Eigen::Vector2d(u.right_v, u.left_v);
    EXPECT_NEAR(accel.speed_mps, xdot[0], 1e-9);
    EXPECT_NEAR(d.heading_rad, xdot[1], 1e-12);
    EXPECT_NEAR(accel.turn_rate_radps, xdot[2], 1e-9);
    // Kinematics: ẋ = v cos φ, ẏ = v sin φ.
    EXPECT_NEAR(d.x_m, vel.speed_mps * std::cos(s.heading_rad), 1e-12);
    EXPECT_NEAR(d.y_m, vel.speed_mps * std::sin(s.heading_rad), 1e-12);
  }
}

TEST(Plant, EqualVoltagesDriveStraightOppositeVoltagesTurnInPlace) {
  const BodyParams p = Params();
  PlantState s = Simulate({}, {1.0, 1.0}, p, 5.0);
  EXPECT_NEAR(s.heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(s.y_m, 0.0, 1e-12);
  EXPECT_GT(s.x_m, 1.0);
  s = Simulate({}, {1.0, -1.0}, p, 2.0);
  EXPECT_NEAR(s.x_m, 0.0, 1e-9);
  EXPECT_NEAR(s.y_m, 0.0, 1e-9);
  EXPECT_GT(s.heading_rad, 0.5);  // right wheel forward turns CCW (left)
}

TEST(Plant, ConstantTurnFollowsACircleOfRadiusVOverOmega) {
  const BodyParams p = Params();
  const WheelVoltages u{1.2, 0.8};
  const BodyVelocity ss = Eq5SteadyState(u, p);
  // Start at the steady wheel rates so the motion is a circle from t = 0.
  PlantState s;
  const double R = p.wheel_radius_m, L = p.half_track_m;
  s.wheel_rate_right_radps = (ss.speed_mps + L * ss.turn_rate_radps) / R;
  s.wheel_rate_left_radps = (ss.speed_mps - L * ss.turn_rate_radps) / R;
  const double radius = ss.speed_mps / ss.turn_rate_radps;
  for (int i = 0; i < 4000; ++i) {
    s = StepPlant(s, u, p, 0.001);
    EXPECT_NEAR(std::hypot(s.x_m, s.y_m - radius), radius, 1e-7);
  }
}

TEST(Plant, DisplacementAlongArcIsWhereTheTurningPlantGoes) {
  const BodyParams p = Params();
  for (const WheelVoltages u : {WheelVoltages{1.2, 0.8}, WheelVoltages{0.6, 1.4}, WheelVoltages{-1.0, -0.6}}) {  // the last backwards
    const BodyVelocity ss = Eq5SteadyState(u, p);
    PlantState s;
    s.heading_rad = 0.7;  // the start's own frame, not the world's
    const double R = p.wheel_radius_m, L = p.half_track_m;
    s.wheel_rate_right_radps = (ss.speed_mps + L * ss.turn_rate_radps) / R;
    s.wheel_rate_left_radps = (ss.speed_mps - L * ss.turn_rate_radps) / R;
    const PlantState end = Simulate(s, u, p, 0.3);
    const Vec2 d = DisplacementAlongArc(ss, 0.3);
    const double c = std::cos(0.7), sn = std::sin(0.7);
    EXPECT_NEAR(c * d.x - sn * d.y, end.x_m, 1e-7) << u.right_v << " " << u.left_v;
    EXPECT_NEAR(sn * d.x + c * d.y, end.y_m, 1e-7) << u.right_v << " " << u.left_v;
  }
  // Not turning: straight ahead; turning left (φ̇ > 0) bends it to the left.
  EXPECT_DOUBLE_EQ(DisplacementAlongArc({0.6, 0.0}, 0.3).x, 0.18);
  EXPECT_DOUBLE_EQ(DisplacementAlongArc({0.6, 0.0}, 0.3).y, 0.0);
  const Vec2 left = DisplacementAlongArc({0.6, 1.5}, 0.3);
  EXPECT_GT(left.y, 0.02);
  EXPECT_LT(left.x, 0.18);
  EXPECT_NEAR(std::hypot(left.x, left.y - 0.4), 0.4, 1e-12);  // on the circle of radius v/φ̇
}

TEST(Rk4, IsFourthOrder) {
  // ẋ = −x: error at t = 1 shrinks 16× when the step halves.
  auto f = [](double x) { return -x; };
  auto error = [&](double dt) {
    double x = 1.0;
    for (int i = 0; i < static_cast<int>(std::lround(1.0 / dt)); ++i) x = Rk4Step(x, dt, f);
    return std::abs(x - std::exp(-1.0));
  };
  const double ratio = error(0.1) / error(0.05);
  EXPECT_NEAR(ratio, 16.0, 1.0);
}

}  // namespace
}  // namespace swarmcare::dynamics
