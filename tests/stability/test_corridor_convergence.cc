// The verdict predicts behaviour: a robot started 5° off in a corridor converges when the tool
// says stable and does not when it says unstable (PARAMETERS.md: W = 0.35 m, ν0 = 0.5 m/s; the
// critical damping is C_φ = I·ν0/L ≈ 0.67 there).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "swarmcare/dynamics/rk4.h"
#include "swarmcare/stability/analysis.h"

namespace swarmcare::stability {
namespace {

StabilityParams Corridor(double c_phi) {
  StabilityParams p;
  p.inertia_kgm2 = 0.2;
  p.half_track_m = 0.15;
  p.layout = PaperProximityLayout(0.15);
  p.reference = {c_phi, 20.0, 4.0, 1.0, 20.0, 20.0};
  p.shape = {0.1, 0.2, 0.6};
  return p;
}

// Integrates the nonlinear wall model (ray-cast distances, eq 21 and 25) for `t_s` seconds from a
// 5° heading error and returns the largest |φ| over the last `window_s` seconds.
double LateHeadingAmplitude(const StabilityParams& p, const OperatingPoint& op, double t_s,
                            double window_s) {
  WallState z = WallState::Zero();
  z[0] = 5.0 * std::numbers::pi / 180.0;
  const double dt = 0.001;
  double amplitude = 0.0;
  const int steps = static_cast<int>(t_s / dt);
  for (int k = 0; k < steps; ++k) {
    z = dynamics::Rk4Step(z, dt, [&](const WallState& s) {
      WallState d = WallModelDerivatives(p, op, s, DistanceModel::kRayCast);
      d[3] = d[4] = 0.0;  // hold the forward offset: no wall ahead, the speed is ν0
      return d;
    });
    if (k * dt > t_s - window_s) amplitude = std::max(amplitude, std::abs(z[0]));
  }
  return amplitude;
}

TEST(CorridorConvergence, StableVerdictConvergesUnstableDoesNot) {
  const OperatingPoint op{0.35, std::nullopt, 0.5};
  const double five_degrees = 5.0 * std::numbers::pi / 180.0;
  for (double c_phi : {1.0, 1.5, 2.0}) {
    const StabilityParams p = Corridor(c_phi);
    ASSERT_EQ(Analyze(p, op).verdict, Verdict::kStable) << "C_phi " << c_phi;
    EXPECT_LT(LateHeadingAmplitude(p, op, 40.0, 5.0), 0.02 * five_degrees) << "C_phi " << c_phi;
  }
  for (double c_phi : {0.3, 0.5}) {
    const StabilityParams p = Corridor(c_phi);
    ASSERT_EQ(Analyze(p, op).verdict, Verdict::kUnstable) << "C_phi " << c_phi;
    EXPECT_GT(LateHeadingAmplitude(p, op, 40.0, 5.0), five_degrees) << "C_phi " << c_phi;
  }
}

}  // namespace
}  // namespace swarmcare::stability
