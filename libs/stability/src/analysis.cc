#include "swarmcare/stability/analysis.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>

#include "swarmcare/control/shape_function.h"

namespace swarmcare::stability {

namespace {

bool InBand(double distance_m, const control::ShapeParams& shape) {
  return distance_m > shape.d_bar_m && distance_m < shape.d_max_m;
}

double Tolerance(const Eigen::MatrixXd& A) { return 1e-9 * (1.0 + A.norm()); }

// Routh-Hurwitz of s³ + a2 s² + a1 s + a0 (E8).
void CubicRouthHurwitz(double a2, double a1, double a0, double tol, LoopAnalysis* loop) {
  loop->characteristic = {1.0, a2, a1, a0};
  loop->routh_hurwitz = {{"a2 = C_phi/I > 0", a2},
                         {"a1 = 2Q/I > 0", a1},
                         {"a0 = 2p_W(a1|v0| + a2 v0)/I > 0", a0},
                         {"a2*a1 - a0 > 0", a2 * a1 - a0}};
  bool all = true, any_negative = false;
  for (const auto& c : loop->routh_hurwitz) {
    if (!(c.value > tol)) all = false;
    if (c.value < -tol) any_negative = true;
  }
  loop->routh_hurwitz_verdict =
      all ? Verdict::kStable : (any_negative ? Verdict::kUnstable : Verdict::kNeutral);
}

// Routh-Hurwitz of s² + b1 s + b0.
void QuadraticRouthHurwitz(double b1, double b0, double tol, LoopAnalysis* loop) {
  loop->characteristic = {1.0, b1, b0};
  loop->routh_hurwitz = {{"b1 = (C_v + 2 beta2)/M > 0", b1}, {"b0 = 2 beta1 p_D/M > 0", b0}};
  const bool all = b1 > tol && b0 > tol;
  const bool any_negative = b1 < -tol || b0 < -tol;
  loop->routh_hurwitz_verdict =
      all ? Verdict::kStable : (any_negative ? Verdict::kUnstable : Verdict::kNeutral);
}

void Eigen(LoopAnalysis* loop) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(loop->A, false);
  loop->eigenvalues = solver.eigenvalues();
  loop->eigen_verdict = ClassifyEigenvalues(loop->eigenvalues, Tolerance(loop->A),
                                            &loop->eigen_margin);
}

// Combines the loops into the overall verdict (header comment).
void Conclude(const StabilityParams& params, Analysis* a) {
  const auto& shape = params.shape;
  const bool side_in_band = InBand(a->point.corridor_half_width_m, shape);
  const bool ahead_in_band = a->point.wall_ahead_m && InBand(*a->point.wall_ahead_m, shape);
  const bool ahead_too_close = a->point.wall_ahead_m && !(*a->point.wall_ahead_m > shape.d_bar_m);

  a->heading.verdict = a->heading.eigen_verdict;
  a->translation.verdict = a->translation.eigen_verdict;
  if (!side_in_band) {
    a->heading.verdict = Verdict::kNotApplicable;
    a->heading.note = "side walls outside the sensing band (d_bar, d_max): p_W = 0";
  }
  if (!ahead_in_band) {
    if (ahead_too_close) {
      a->translation.verdict = Verdict::kNotApplicable;
      a->translation.note = "wall ahead closer than d_bar: the shape function is saturated";
    } else {
      if (a->translation.verdict != Verdict::kUnstable) a->translation.verdict = Verdict::kNeutral;
      a->translation.note = "no wall ahead in the sensing band: p_D = 0, a zero eigenvalue";
    }
  }

  const Verdict h = a->heading.verdict, t = a->translation.verdict;
  if (h == Verdict::kUnstable || t == Verdict::kUnstable) {
    a->verdict = Verdict::kUnstable;
    a->reason = h == Verdict::kUnstable ? "heading loop unstable" : "translational loop unstable";
  } else if (h == Verdict::kNotApplicable || t == Verdict::kNotApplicable) {
    a->verdict = Verdict::kNotApplicable;
    a->reason = !a->heading.note.empty() ? a->heading.note : a->translation.note;
  } else if (h == Verdict::kNeutral) {
    a->verdict = Verdict::kNeutral;
    a->reason = "heading loop marginal (an eigenvalue on the imaginary axis)";
  } else if (t == Verdict::kNeutral) {
    a->verdict = Verdict::kStable;
    a->reason = "heading loop stable; " + a->translation.note;
  } else {
    a->verdict = Verdict::kStable;
    a->reason = "heading and translational loops stable";
  }
}

}  // namespace

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kStable: return "stable";
    case Verdict::kUnstable: return "unstable";
    case Verdict::kNeutral: return "neutral";
    case Verdict::kNotApplicable: return "not applicable";
  }
  return "?";
}

const char* ToString(Method m) {
  return m == Method::kClosedForm ? "closed form (section 3.3, E4-E8)"
                                  : "numeric (finite-difference Jacobian of the ray-cast wall model)";
}

Verdict ClassifyEigenvalues(const Eigen::VectorXcd& eigenvalues, double tolerance,
                            double* margin) {
  double max_re = -std::numeric_limits<double>::infinity();
  for (const auto& l : eigenvalues) max_re = std::max(max_re, l.real());
  if (margin) *margin = -max_re;
  if (max_re < -tolerance) return Verdict::kStable;
  if (max_re > tolerance) return Verdict::kUnstable;
  return Verdict::kNeutral;
}

bool IsPaperLayout(const ProximityLayout& layout, double L) {
  const ProximityLayout paper = PaperProximityLayout(L);
  for (int i = 0; i < 4; ++i) {
    if (std::abs(layout[i].x_m - paper[i].x_m) > 1e-3 ||
        std::abs(layout[i].y_m - paper[i].y_m) > 1e-3 ||
        std::abs(WrapAngle(layout[i].heading_rad - paper[i].heading_rad)) >
            0.1 * std::numbers::pi / 180.0)
      return false;
  }
  return true;
}

Analysis AnalyzeClosedForm(const StabilityParams& p, const OperatingPoint& op) {
  Analysis a;
  a.method = Method::kClosedForm;
  a.point = op;
  const control::ShapeFunction shape(p.shape);
  const double I = p.inertia_kgm2, M = p.mass_kg, L = p.half_track_m;
  const auto& r = p.reference;
  const double nu0 = op.speed_mps;
  const double sgn = nu0 < 0.0 ? -1.0 : 1.0;
  const double W = op.corridor_half_width_m;

  a.s_W = shape.Value(W);   // eq 15
  a.p_W = shape.Slope(W);   // eq 16
  if (op.wall_ahead_m) {
    a.s_D = shape.Value(*op.wall_ahead_m);  // eq 18
    a.p_D = shape.Slope(*op.wall_ahead_m);
  }
  a.Q = L * (sgn * r.alpha1_nm * (a.p_W - a.p_D) + r.alpha2_nm * (a.p_W + a.p_D));  // E6

  // A_φ, eq 27 with E4 (first row) and E5 (input in the φ̈ row only).
  Eigen::Matrix3d A_phi;
  A_phi << 0.0, 1.0, 0.0,  //
      -2.0 * a.Q / I, -r.c_phi_nms_per_rad / I,
      2.0 * a.p_W * (sgn * r.alpha1_nm + r.alpha2_nm) / I,  //
      -nu0, 0.0, 0.0;
  a.heading.A = A_phi;
  Eigen(&a.heading);
  // Characteristic polynomial, eq 28 with E7.
  const double a2 = r.c_phi_nms_per_rad / I;
  const double a1 = 2.0 * a.Q / I;
  const double a0 = 2.0 * a.p_W * (r.alpha1_nm * std::abs(nu0) + r.alpha2_nm * nu0) / I;
  CubicRouthHurwitz(a2, a1, a0, Tolerance(a.heading.A), &a.heading);

  // A_v, eq 34.
  Eigen::Matrix2d A_v;
  A_v << 0.0, 1.0,  //
      -2.0 * r.beta1_n * a.p_D / M, -(r.c_v_ns_per_m + 2.0 * r.beta2_ns_per_m) / M;
  a.translation.A = A_v;
  Eigen(&a.translation);
  QuadraticRouthHurwitz((r.c_v_ns_per_m + 2.0 * r.beta2_ns_per_m) / M,
                        2.0 * r.beta1_n * a.p_D / M, Tolerance(a.translation.A), &a.translation);

  a.verdicts_agree = a.heading.eigen_verdict == a.heading.routh_hurwitz_verdict &&
                     a.translation.eigen_verdict == a.translation.routh_hurwitz_verdict;
  Conclude(p, &a);
  return a;
}

Analysis AnalyzeNumeric(const StabilityParams& p, const OperatingPoint& op) {
  Analysis a;
  a.method = Method::kNumeric;
  a.point = op;
  const control::ShapeFunction shape(p.shape);
  a.s_W = shape.Value(op.corridor_half_width_m);
  a.p_W = shape.Slope(op.corridor_half_width_m);
  if (op.wall_ahead_m) {
    a.s_D = shape.Value(*op.wall_ahead_m);
    a.p_D = shape.Slope(*op.wall_ahead_m);
  }
  const Eigen::Matrix<double, 5, 5> J = WallModelJacobian(p, op, DistanceModel::kRayCast);
  // Q is defined through the linearised heading stiffness: A_φ(1,0) = −2Q/I.
  a.Q = -J(1, 0) * p.inertia_kgm2 / 2.0;
  a.heading.A = J.block<3, 3>(0, 0);
  a.translation.A = J.block<2, 2>(3, 3);
  const double coupling = J.block<3, 2>(0, 3).norm() + J.block<2, 3>(3, 0).norm();
  Eigen(&a.heading);
  Eigen(&a.translation);
  if (coupling > 1e-6 * (1.0 + J.norm())) {
    // A layout that couples heading and forward motion: judge the full 5×5 system.
    LoopAnalysis full;
    full.A = J;
    Eigen(&full);
    if (full.eigen_verdict == Verdict::kUnstable) {
      a.heading.eigen_verdict = Verdict::kUnstable;
      a.heading.note = "unstable through heading/forward coupling of this layout";
    }
  }
  // Routh-Hurwitz on the numeric characteristic polynomials, as a cross-check.
  {
    const Eigen::Matrix3d& A = a.heading.A;
    const double c2 = -A.trace();
    const double c1 = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0) + A(0, 0) * A(2, 2) -
                      A(0, 2) * A(2, 0) + A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1);
    const double c0 = -A.determinant();
    CubicRouthHurwitz(c2, c1, c0, Tolerance(a.heading.A), &a.heading);
    const Eigen::Matrix2d& B = a.translation.A;
    QuadraticRouthHurwitz(-B.trace(), B.determinant(), Tolerance(a.translation.A), &a.translation);
  }
  a.verdicts_agree = a.heading.eigen_verdict == a.heading.routh_hurwitz_verdict &&
                     a.translation.eigen_verdict == a.translation.routh_hurwitz_verdict;
  Conclude(p, &a);
  return a;
}

Analysis Analyze(const StabilityParams& p, const OperatingPoint& op) {
  return IsPaperLayout(p.layout, p.half_track_m) ? AnalyzeClosedForm(p, op) : AnalyzeNumeric(p, op);
}

GridResult AnalyzeGrid(const StabilityParams& p, const GridSpec& g) {
  GridResult out;
  auto axis = [](double lo, double hi, int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(n == 1 ? lo : lo + (hi - lo) * i / (n - 1));
    return v;
  };
  out.widths_m = axis(g.width_min_m, g.width_max_m, g.width_steps);
  out.speeds_mps = axis(g.speed_min_mps, g.speed_max_mps, g.speed_steps);
  for (double w : out.widths_m) {
    std::vector<Analysis> row;
    for (double v : out.speeds_mps) {
      Analysis a = Analyze(p, {w, g.wall_ahead_m, v});
      switch (a.verdict) {
        case Verdict::kStable: ++out.stable; break;
        case Verdict::kUnstable: ++out.unstable; break;
        case Verdict::kNeutral: ++out.neutral; break;
        case Verdict::kNotApplicable: ++out.not_applicable; break;
      }
      row.push_back(std::move(a));
    }
    out.cells.push_back(std::move(row));
  }
  return out;
}

EnvelopeResult AnalyzeEnvelope(const StabilityParams& p, const EnvelopeSpec& e) {
  const double d_bar = p.shape.d_bar_m, d_max = p.shape.d_max_m, band = d_max - d_bar;
  GridSpec spec;
  spec.width_min_m = d_bar + band / (e.width_steps + 1);
  spec.width_max_m = d_max - band / (e.width_steps + 1);
  spec.width_steps = e.width_steps;
  spec.speed_min_mps = e.max_speed_mps / e.speed_steps;
  spec.speed_max_mps = e.max_speed_mps;
  spec.speed_steps = e.speed_steps;
  EnvelopeResult out;
  out.walls_ahead_m.push_back(std::nullopt);
  for (int k = 1; k <= e.wall_ahead_steps; ++k)
    out.walls_ahead_m.push_back(d_bar + band * k / (e.wall_ahead_steps + 1));
  double worst = std::numeric_limits<double>::infinity();
  for (const auto& wall : out.walls_ahead_m) {
    spec.wall_ahead_m = wall;
    GridResult g = AnalyzeGrid(p, spec);
    out.stable += g.stable;
    out.unstable += g.unstable;
    out.no_verdict += g.neutral + g.not_applicable;
    for (const auto& row : g.cells)
      for (const auto& a : row)
        if (a.heading.eigen_margin < worst) {
          worst = a.heading.eigen_margin;
          out.least_stable = a;
        }
    out.grids.push_back(std::move(g));
  }
  return out;
}

}  // namespace swarmcare::stability
