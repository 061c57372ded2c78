// Stability of the reference model near walls: section 3.3 of the paper with errata E4-E9.
//
// Closed form (the paper's front-corner layout only):
//   s_W, p_W, s_D, p_D                      eq 15, 16, 18 (p = −ds/dd at W and D)
//   Q = L·[sgn(ν0)·α1·(p_W − p_D) + α2·(p_W + p_D)]                      (23, E6)
//   A_φ = [[0, 1, 0], [−2Q/I, −C_φ/I, 2p_W(sgn(ν0)α1 + α2)/I], [−ν0, 0, 0]]  (27, E4, E5)
//   |sI − A_φ| = s³ + (C_φ/I)s² + (2Q/I)s + 2p_W(α1|ν0| + α2ν0)/I          (28, E7)
//   Routh-Hurwitz: a2 > 0, a1 > 0, a0 > 0, a2·a1 > a0                      (29, E8)
//   A_v = [[0, 1], [−2β1p_D/M, −(C_v + 2β2)/M]], stable iff p_D, β1 > 0 and C_v + 2β2 > 0 (34, 35)
// Numeric (any sensor layout): the finite-difference Jacobian of the nonlinear wall model
// (wall_model.h) with ray-cast distances; its heading block replaces A_φ and its translational
// block A_v (ERRATA.md, last section).
//
// Where the analysis says nothing it says so: side walls outside the sensing band (d̄, d_max)
// give kNotApplicable; no wall ahead in the band (p_D = 0) makes A_v neutral (a zero eigenvalue),
// and a wall ahead closer than d̄ saturates s (kNotApplicable). Overall verdict:
//   kUnstable      any loop has an eigenvalue with positive real part;
//   kNotApplicable the operating point is outside the band where the linearisation holds;
//   kNeutral       the heading loop is marginal (e.g. ν0 = 0);
//   kStable        the heading loop is stable and the translational loop is stable, or neutral
//                  only because there is no wall ahead to regulate the distance to.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "swarmcare/stability/wall_model.h"

namespace swarmcare::stability {

enum class Verdict { kStable, kUnstable, kNeutral, kNotApplicable };
const char* ToString(Verdict verdict);

enum class Method { kClosedForm, kNumeric };
const char* ToString(Method method);

// One Routh-Hurwitz inequality "value > 0".
struct Condition {
  std::string name;
  double value = 0.0;
  bool holds() const { return value > 0.0; }
};

struct LoopAnalysis {
  Eigen::MatrixXd A;
  Eigen::VectorXcd eigenvalues;
  std::vector<double> characteristic;  // monic polynomial coefficients, highest power first
  std::vector<Condition> routh_hurwitz;
  Verdict eigen_verdict = Verdict::kNotApplicable;
  Verdict routh_hurwitz_verdict = Verdict::kNotApplicable;
  Verdict verdict = Verdict::kNotApplicable;
  double eigen_margin = 0.0;  // −max Re(λ): > 0 means stable, in 1/s
  std::string note;
};

struct Analysis {
  Method method = Method::kClosedForm;
  OperatingPoint point;
  double s_W = 0.0, p_W = 0.0, s_D = 0.0, p_D = 0.0, Q = 0.0;
  LoopAnalysis heading;      // z = [φ_s, φ̇_s, x_s]
  LoopAnalysis translation;  // z = [y_s, ẏ_s]
  Verdict verdict = Verdict::kNotApplicable;
  std::string reason;
  bool verdicts_agree = true;  // eigenvalues and Routh-Hurwitz gave the same answer
};

// True when the layout is the paper's front-corner layout for half-track L (within 1 mm / 0.1°).
bool IsPaperLayout(const ProximityLayout& layout, double half_track_m);

Analysis AnalyzeClosedForm(const StabilityParams& params, const OperatingPoint& point);
Analysis AnalyzeNumeric(const StabilityParams& params, const OperatingPoint& point);
// Closed form for the paper's layout, numeric otherwise.
Analysis Analyze(const StabilityParams& params, const OperatingPoint& point);

// Classifies eigenvalues: max Re < −tol stable, > tol unstable, else neutral.
Verdict ClassifyEigenvalues(const Eigen::VectorXcd& eigenvalues, double tolerance, double* margin);

// A grid sweep over W × ν0 (and a fixed D or none).
struct GridSpec {
  double width_min_m = 0.0, width_max_m = 0.0;
  int width_steps = 1;
  double speed_min_mps = 0.0, speed_max_mps = 0.0;
  int speed_steps = 1;
  std::optional<double> wall_ahead_m;
};
struct GridResult {
  std::vector<double> widths_m, speeds_mps;
  std::vector<std::vector<Analysis>> cells;  // [width][speed]
  int stable = 0, unstable = 0, neutral = 0, not_applicable = 0;
};
GridResult AnalyzeGrid(const StabilityParams& params, const GridSpec& grid);

// The whole envelope where the analysis applies: W strictly inside (d̄, d_max), no wall ahead or
// D strictly inside the same band, ν0 in (0, v_max]; a grid of each.
struct EnvelopeSpec {
  double max_speed_mps = 0.8;
  int width_steps = 20;
  int speed_steps = 16;
  int wall_ahead_steps = 8;  // plus "no wall ahead"
};
struct EnvelopeResult {
  std::vector<std::optional<double>> walls_ahead_m;  // first: none
  std::vector<GridResult> grids;                     // one per wall-ahead value
  int stable = 0, unstable = 0, no_verdict = 0;
  Analysis least_stable;  // smallest heading margin
  bool all_stable() const { return unstable == 0 && no_verdict == 0 && stable > 0; }
};
EnvelopeResult AnalyzeEnvelope(const StabilityParams& params, const EnvelopeSpec& spec);

}  // namespace swarmcare::stability
