// Appendix A.9: the simulated PI (eq 11, E3) + plant (eq 1-4) against the linear closed loop
// integrated exactly with the matrix exponential.
#include <gtest/gtest.h>

#include <limits>

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "swarmcare/control/wheel_pi.h"
#include "swarmcare/dynamics/pi_closed_loop.h"
#include "swarmcare/dynamics/plant.h"
#include "swarmcare/dynamics/rk4.h"

namespace swarmcare::dynamics {
namespace {

BodyParams Params() { return BodyParams{10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5}; }

// Exact response of ẋ = A x + B u to a step u from x(0) = 0, at time t: the augmented matrix
// exponential exp([[A, B u], [0, 0]]·t).
Eigen::Vector4d ExactStep(const PiClosedLoop& m, const Eigen::Vector2d& u, double t) {
  Eigen::Matrix<double, 5, 5> aug = Eigen::Matrix<double, 5, 5>::Zero();
  aug.topLeftCorner<4, 4>() = m.A;
  aug.topRightCorner<4, 1>() = m.B * u;
  const Eigen::Matrix<double, 5, 5> e = (aug * t).exp();
  return e.topRightCorner<4, 1>();
}

struct StepErrors {
  double max_speed_error = 0.0;
  double max_turn_error = 0.0;
  double late_speed_error = 0.0;  // after t = 1 s
  double late_turn_error = 0.0;
};

// PI at period `pi_period_s` (zero-order hold), plant integrated by RK4 at 1 kHz.
StepErrors CompareStepResponse(double pi_period_s) {
  const BodyParams p = Params();
  const PiGains gains{1.0, 20.0};
  const PiClosedLoop m = PiClosedLoopA9(p, gains);
  const Eigen::Vector2d u(0.4, 0.5);  // step in (v_d, φ̇_d), small enough to stay unsaturated
  // A.9 is the linear loop: no saturation, and integrating at any error (no band).
  control::WheelPi pi(gains, p.motor_gain_nm_per_v, 1e6, std::numeric_limits<double>::infinity());
  const control::WheelRates reference = control::WheelReferences(u[0], u[1], p);
  PlantState s;
  WheelVoltages volts;
  const double plant_dt = 0.001;
  const int per_pi = static_cast<int>(std::lround(pi_period_s / plant_dt));
  StepErrors run;
  for (int k = 0; k < 3000; ++k) {  // 3 s
    if (k % per_pi == 0)
      volts = pi.Step(reference, {s.wheel_rate_right_radps, s.wheel_rate_left_radps}, pi_period_s);
    s = StepPlant(s, volts, p, plant_dt);
    const double t = (k + 1) * plant_dt;
    const Eigen::Vector4d exact = ExactStep(m, u, t);
    const BodyVelocity v = BodyVelocityFromWheels(s.wheel_rate_right_radps, s.wheel_rate_left_radps, p);
    run.max_speed_error = std::max(run.max_speed_error, std::abs(v.speed_mps - exact[0]));
    run.max_turn_error = std::max(run.max_turn_error, std::abs(v.turn_rate_radps - exact[1]));
    if (t > 1.0) {
      run.late_speed_error = std::max(run.late_speed_error, std::abs(v.speed_mps - exact[0]));
      run.late_turn_error = std::max(run.late_turn_error, std::abs(v.turn_rate_radps - exact[1]));
    }
  }
  return run;
}

TEST(PiClosedLoop, A9IsExactlyTheContinuousPiAndPlantOfEq1To4And11) {
  // The PI of eq 11 in continuous time (its integrals S_r, S_l as states) with the plant of
  // eq 1-4, integrated by RK4 at 0.1 ms: A.9 must reproduce it to integration accuracy.
  const BodyParams p = Params();
  const PiGains g{1.0, 20.0};
  const PiClosedLoop m = PiClosedLoopA9(p, g);
  const Eigen::Vector2d u(0.4, 0.5);
  const control::WheelRates ref = control::WheelReferences(u[0], u[1], p);
  using X = Eigen::Matrix<double, 4, 1>;  // [θ̇_r, θ̇_l, S_r, S_l]
  auto derivative = [&](const X& x) {
    PlantState s;
    s.wheel_rate_right_radps = x[0];
    s.wheel_rate_left_radps = x[1];
    const double er = ref.right_radps - x[0], el = ref.left_radps - x[1];
    const WheelVoltages v{(g.kp_nms_per_rad * er + g.ki_nm_per_rad * x[2]) / p.motor_gain_nm_per_v,
                          (g.kp_nms_per_rad * el + g.ki_nm_per_rad * x[3]) / p.motor_gain_nm_per_v};
    const PlantState d = PlantDerivatives(s, v, p);
    return X(d.wheel_rate_right_radps, d.wheel_rate_left_radps, er, el);
  };
  X x = X::Zero();
  double max_error = 0.0;
  for (int k = 1; k <= 20000; ++k) {  // 2 s
    x = Rk4Step(x, 1e-4, derivative);
    if (k % 100 != 0) continue;
    const Eigen::Vector4d exact = ExactStep(m, u, k * 1e-4);
    const BodyVelocity v = BodyVelocityFromWheels(x[0], x[1], p);
    max_error = std::max({max_error, std::abs(v.speed_mps - exact[0]),
                          std::abs(v.turn_rate_radps - exact[1]), std::abs(x[2] - exact[2]),
                          std::abs(x[3] - exact[3])});
  }
  EXPECT_LT(max_error, 1e-8);
}

TEST(PiClosedLoop, A9MatchesTheDiscretePiAt1kHz) {
  // The only difference is the PI's 1 ms zero-order hold against a wheel time constant of
  // (M R² + 2J)/(2(C + K_p)) ≈ 17 ms: within 2.5 % of the 0.4 m/s and 0.5 rad/s steps.
  const StepErrors run = CompareStepResponse(0.001);
  EXPECT_LT(run.max_speed_error, 0.025 * 0.4);
  EXPECT_LT(run.max_turn_error, 0.025 * 0.5);
}

TEST(PiClosedLoop, A9MatchesTheDiscretePiAt100HzOnceTheTransientIsOver) {
  // At the robots' 10 ms period the hold is comparable to the wheel time constant: the transient
  // lags (up to 25 % of the step during the first 0.1 s), the response after 1 s matches to 0.5 %.
  const StepErrors run = CompareStepResponse(0.01);
  EXPECT_LT(run.max_speed_error, 0.25 * 0.4);
  EXPECT_LT(run.max_turn_error, 0.25 * 0.5);
  EXPECT_LT(run.late_speed_error, 0.005 * 0.4);
  EXPECT_LT(run.late_turn_error, 0.005 * 0.5);
}

TEST(PiClosedLoop, A9IsStableAndSettlesAtTheReference) {
  const PiClosedLoop m = PiClosedLoopA9(Params(), {1.0, 20.0});
  Eigen::EigenSolver<Eigen::Matrix4d> solver(m.A);
  for (const auto& l : solver.eigenvalues()) EXPECT_LT(l.real(), 0.0);
  const Eigen::Vector4d late = ExactStep(m, Eigen::Vector2d(0.4, 0.5), 30.0);
  EXPECT_NEAR(late[0], 0.4, 1e-6);  // integral action: no steady-state error
  EXPECT_NEAR(late[1], 0.5, 1e-6);
}

}  // namespace
}  // namespace swarmcare::dynamics
