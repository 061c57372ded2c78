// Verdicts of the stability analysis: the ERRATA worked example, agreement of eigenvalues and
// Routh-Hurwitz, the sensing band, numeric vs closed form, and the shipped default's envelope.
#include "swarmcare/stability/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "swarmcare/config/robot_config.h"

namespace swarmcare::stability {
namespace {

// ERRATA.md, last section: I = 0.3, L = 0.15, C_φ = 1, α1 = 2, α2 = 0.5, d̄ = 0.3, σ = 0.25,
// d_max = 1.2, W = D = 0.7, ν0 = 0.5: E8 fails (0.89 < 2.2); C_φ = 3 passes.
StabilityParams WorkedExample(double c_phi) {
  StabilityParams p;
  p.inertia_kgm2 = 0.3;
  p.half_track_m = 0.15;
  p.layout = PaperProximityLayout(0.15);
  p.reference = {c_phi, 20.0, 2.0, 0.5, 20.0, 20.0};
  p.shape = {0.3, 0.25, 1.2};
  return p;
}

TEST(Analysis, ErrataWorkedExampleFailsE8AndPassesWithLargerCPhi) {
  const OperatingPoint op{0.7, 0.7, 0.5};
  const Analysis weak = AnalyzeClosedForm(WorkedExample(1.0), op);
  const double lhs = 1.0 * weak.Q / 0.3;                   // C_φ·Q/I
  const double rhs = weak.p_W * (2.0 + 0.5) * 0.5;         // p_W·(α1 + α2)·ν0
  EXPECT_NEAR(lhs, 0.89, 0.01);
  EXPECT_NEAR(rhs, 2.2, 0.05);
  EXPECT_EQ(weak.heading.routh_hurwitz_verdict, Verdict::kUnstable);
  EXPECT_EQ(weak.heading.eigen_verdict, Verdict::kUnstable);
  EXPECT_EQ(weak.verdict, Verdict::kUnstable);

  const Analysis strong = AnalyzeClosedForm(WorkedExample(3.0), op);
  EXPECT_EQ(strong.verdict, Verdict::kStable) << strong.reason;
  EXPECT_TRUE(strong.verdicts_agree);
}

TEST(Analysis, EigenvaluesAndRouthHurwitzAgreeOnThousandsOfRandomParameterSets) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int stable = 0, unstable = 0, on_boundary = 0;
  for (int i = 0; i < 5000; ++i) {
    StabilityParams p;
    p.inertia_kgm2 = 0.05 + 1.0 * u(rng);
    p.mass_kg = 2 + 30 * u(rng);
    p.half_track_m = 0.05 + 0.3 * u(rng);
    p.layout = PaperProximityLayout(p.half_track_m);
    p.reference = {0.1 + 5 * u(rng), 1 + 50 * u(rng), 10 * u(rng), 10 * u(rng), 50 * u(rng), 50 * u(rng)};
    p.shape.d_bar_m = 0.05 + 0.3 * u(rng);
    p.shape.d_max_m = p.shape.d_bar_m + 0.1 + u(rng);
    p.shape.sigma_m = 0.05 + 0.5 * u(rng);
    // Walls where the sensors see them: within 3σ of d̄ (further out exp(−(d − d̄)²/2σ²)
    // underflows and p ≈ 0: no stiffness, no verdict) and inside the band.
    auto in_band = [&] {
      const double band = p.shape.d_max_m - p.shape.d_bar_m;
      return p.shape.d_bar_m + std::min(band, 3 * p.shape.sigma_m) * (0.02 + 0.96 * u(rng));
    };
    const OperatingPoint op{in_band(), in_band(), -1.0 + 2.5 * u(rng)};
    const Analysis a = AnalyzeClosedForm(p, op);
    // On the stability boundary itself (an eigenvalue within 1e-6 of the imaginary axis, where a
    // multiple root makes both answers a matter of rounding) the two verdicts may differ.
    auto near_boundary = [](const LoopAnalysis& loop) {
      double smallest_condition = std::numeric_limits<double>::infinity();
      for (const auto& c : loop.routh_hurwitz) smallest_condition = std::min(smallest_condition, std::abs(c.value));
      return std::abs(loop.eigen_margin) < 1e-6 * (1 + loop.A.norm()) || smallest_condition < 1e-9;
    };
    if (near_boundary(a.heading) || near_boundary(a.translation)) {
      ++on_boundary;
      continue;
    }
    EXPECT_EQ(a.heading.eigen_verdict, a.heading.routh_hurwitz_verdict)
        << "set " << i << ": A_phi =\n" << a.heading.A << "\neigenvalues " << a.heading.eigenvalues.transpose();
    EXPECT_EQ(a.translation.eigen_verdict, a.translation.routh_hurwitz_verdict) << "set " << i;
    (a.verdict == Verdict::kStable ? stable : unstable)++;
  }
  // Both outcomes are exercised.
  EXPECT_GT(stable, 500);
  EXPECT_GT(unstable, 500);
  EXPECT_LT(on_boundary, 100) << on_boundary << " of 5000 sets on the boundary";
}

TEST(Analysis, OutsideTheSensingBandThereIsNoVerdictNeverStable) {
  const StabilityParams p = WorkedExample(3.0);
  EXPECT_EQ(AnalyzeClosedForm(p, {0.2, 0.7, 0.5}).verdict, Verdict::kNotApplicable);  // W < d̄
  EXPECT_EQ(AnalyzeClosedForm(p, {1.5, 0.7, 0.5}).verdict, Verdict::kNotApplicable);  // W > d_max
  EXPECT_EQ(AnalyzeClosedForm(p, {0.7, 0.1, 0.5}).verdict, Verdict::kNotApplicable);  // D < d̄
}

TEST(Analysis, NoWallAheadLeavesTheTranslationalLoopNeutral) {
  const Analysis a = AnalyzeClosedForm(WorkedExample(3.0), {0.7, std::nullopt, 0.5});
  EXPECT_EQ(a.translation.verdict, Verdict::kNeutral);
  EXPECT_EQ(a.heading.verdict, Verdict::kStable);
  EXPECT_EQ(a.verdict, Verdict::kStable);
  // With no wall ahead the heading condition reduces to C_φ·L/I > ν0 (ERRATA.md).
  const double critical = 0.3 * 0.5 / 0.15;  // C_φ = I·ν0/L = 1.0
  EXPECT_EQ(AnalyzeClosedForm(WorkedExample(critical * 1.05), {0.7, std::nullopt, 0.5}).verdict,
            Verdict::kStable);
  EXPECT_EQ(AnalyzeClosedForm(WorkedExample(critical * 0.95), {0.7, std::nullopt, 0.5}).verdict,
            Verdict::kUnstable);
}

TEST(Analysis, StandingStillIsNeutral) {
  EXPECT_EQ(AnalyzeClosedForm(WorkedExample(3.0), {0.7, 0.7, 0.0}).verdict, Verdict::kNeutral);
}

TEST(Analysis, NumericLinearisationOfThePaperLayoutAgreesWithTheClosedForm) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    StabilityParams p = WorkedExample(0.5 + 3 * u(rng));
    p.reference.alpha1_nm = 5 * u(rng);
    p.reference.alpha2_nm = 5 * u(rng);
    const OperatingPoint op{0.35 + 0.8 * u(rng), 0.35 + 0.8 * u(rng), 0.1 + u(rng)};
    const Analysis closed = AnalyzeClosedForm(p, op);
    const Analysis numeric = AnalyzeNumeric(p, op);
    EXPECT_EQ(closed.verdict, numeric.verdict) << "set " << i;
    EXPECT_NEAR(closed.Q, numeric.Q, 1e-5 * (1 + std::abs(closed.Q)));
    EXPECT_NEAR(closed.heading.eigen_margin, numeric.heading.eigen_margin, 1e-4);
  }
  EXPECT_EQ(Analyze(WorkedExample(3.0), {0.7, 0.7, 0.5}).method, Method::kClosedForm);
}

TEST(Analysis, OtherLayoutsAreLinearisedNumerically) {
  StabilityParams p = WorkedExample(3.0);
  // Side sensors moved back towards the axle: less lever arm, less heading stiffness.
  p.layout[0].x_m = 0.03;
  p.layout[3].x_m = 0.03;
  const OperatingPoint op{0.7, std::nullopt, 0.5};
  const Analysis a = Analyze(p, op);
  EXPECT_EQ(a.method, Method::kNumeric);
  const Analysis paper = AnalyzeClosedForm(WorkedExample(3.0), op);
  EXPECT_LT(a.Q, paper.Q);  // Q ∝ lever arm of the side sensors
  EXPECT_NEAR(a.Q / paper.Q, 0.03 / 0.15, 1e-3);
  // Sensors at the axle give no heading stiffness at all: never "stable".
  p.layout[0].x_m = 0.0;
  p.layout[3].x_m = 0.0;
  EXPECT_NE(Analyze(p, op).verdict, Verdict::kStable);
}

TEST(Analysis, ShippedDefaultIsStableOverTheWholeEnvelope) {
  const auto config = config::LoadRobotConfig(config::DefaultRobotConfigPath());
  const StabilityParams p = config::ToStabilityParams(config);
  const double d_bar = p.shape.d_bar_m, d_max = p.shape.d_max_m;
  const double v_max = config.limits().max_speed_mps();
  int cells = 0;
  for (int i = 1; i < 40; ++i) {
    const double W = d_bar + (d_max - d_bar) * i / 40.0;
    for (int k = 0; k < 40; ++k) {
      std::optional<double> D;
      if (k > 0) D = d_bar + (d_max - d_bar) * k / 40.0;
      for (int j = 1; j <= 20; ++j) {
        const double v = v_max * j / 20.0;
        const Analysis a = Analyze(p, {W, D, v});
        ASSERT_EQ(a.verdict, Verdict::kStable) << "W " << W << " D " << (D ? *D : -1) << " v " << v
                                               << ": " << a.reason;
        ++cells;
      }
    }
  }
  EXPECT_EQ(cells, 39 * 40 * 20);
}

}  // namespace
}  // namespace swarmcare::stability
