#include "stability_command.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/stability/analysis.h"
#include "swarmcare/report/report.h"

namespace swarmcare::cli {

namespace {

using stability::Analysis;
using stability::LoopAnalysis;
using stability::Verdict;
using nlohmann::json;

constexpr int kExitStable = 0, kExitUnstable = 1, kExitBadInput = 2, kExitNoVerdict = 3;

char CellChar(Verdict v) {
  switch (v) {
    case Verdict::kStable: return 'S';
    case Verdict::kUnstable: return 'U';
    case Verdict::kNeutral: return 'n';
    case Verdict::kNotApplicable: return '.';
  }
  return '?';
}

std::string Complex(const std::complex<double>& c) {
  std::ostringstream s;
  s << std::setprecision(4) << c.real();
  if (std::abs(c.imag()) > 1e-12) s << (c.imag() < 0 ? " - " : " + ") << std::abs(c.imag()) << "i";
  return s.str();
}

json LoopJson(const LoopAnalysis& loop) {
  json j;
  std::vector<std::vector<double>> rows;
  for (int r = 0; r < loop.A.rows(); ++r) {
    std::vector<double> row;
    for (int c = 0; c < loop.A.cols(); ++c) row.push_back(loop.A(r, c));
    rows.push_back(row);
  }
  j["A"] = rows;
  json eig = json::array();
  for (const auto& l : loop.eigenvalues) eig.push_back({{"re", l.real()}, {"im", l.imag()}});
  j["eigenvalues"] = eig;
  j["characteristic_polynomial"] = loop.characteristic;
  json rh = json::array();
  for (const auto& c : loop.routh_hurwitz)
    rh.push_back({{"condition", c.name}, {"margin", c.value}, {"holds", c.holds()}});
  j["routh_hurwitz"] = rh;
  j["eigen_verdict"] = stability::ToString(loop.eigen_verdict);
  j["routh_hurwitz_verdict"] = stability::ToString(loop.routh_hurwitz_verdict);
  j["verdict"] = stability::ToString(loop.verdict);
  j["eigen_margin_per_s"] = loop.eigen_margin;
  if (!loop.note.empty()) j["note"] = loop.note;
  return j;
}

json AnalysisJson(const Analysis& a) {
  json j;
  j["method"] = stability::ToString(a.method);
  j["W_m"] = a.point.corridor_half_width_m;
  j["D_m"] = a.point.wall_ahead_m ? json(*a.point.wall_ahead_m) : json(nullptr);
  j["v0_mps"] = a.point.speed_mps;
  j["s_W"] = a.s_W;
  j["p_W_per_m"] = a.p_W;
  j["s_D"] = a.s_D;
  j["p_D_per_m"] = a.p_D;
  j["Q_nm"] = a.Q;
  j["heading"] = LoopJson(a.heading);
  j["translation"] = LoopJson(a.translation);
  j["verdict"] = stability::ToString(a.verdict);
  j["reason"] = a.reason;
  j["verdicts_agree"] = a.verdicts_agree;
  return j;
}

void PrintLoop(const char* title, const LoopAnalysis& loop, std::ostream& out) {
  out << title << "\n";
  for (int r = 0; r < loop.A.rows(); ++r) {
    out << "    [";
    for (int c = 0; c < loop.A.cols(); ++c) out << std::setw(11) << std::setprecision(5) << loop.A(r, c);
    out << " ]\n";
  }
  out << "  eigenvalues:";
  for (const auto& l : loop.eigenvalues) out << "  " << Complex(l);
  out << "\n  Routh-Hurwitz:\n";
  for (const auto& c : loop.routh_hurwitz)
    out << "    " << std::left << std::setw(34) << c.name << std::right << std::setw(12)
        << std::setprecision(5) << c.value << (c.holds() ? "   holds" : "   FAILS") << "\n";
  out << "  verdict: " << stability::ToString(loop.verdict) << " (eigenvalues: "
      << stability::ToString(loop.eigen_verdict)
      << ", Routh-Hurwitz: " << stability::ToString(loop.routh_hurwitz_verdict)
      << ", margin -max Re = " << std::setprecision(4) << loop.eigen_margin << " 1/s)";
  if (!loop.note.empty()) out << "\n  note: " << loop.note;
  out << "\n";
}

void PrintPoint(const Analysis& a, std::ostream& out) {
  out << "method: " << stability::ToString(a.method) << "\n";
  out << std::fixed << std::setprecision(3) << "operating point: W = "
      << a.point.corridor_half_width_m << " m, D = ";
  if (a.point.wall_ahead_m) out << *a.point.wall_ahead_m << " m"; else out << "none";
  out << ", v0 = " << a.point.speed_mps << " m/s\n" << std::defaultfloat << std::setprecision(5);
  out << "s_W = " << a.s_W << ", p_W = " << a.p_W << " 1/m, s_D = " << a.s_D
      << ", p_D = " << a.p_D << " 1/m, Q = " << a.Q << " N·m (E6)\n";
  PrintLoop("heading loop A_phi, z = [phi, phi_dot, x] (eq 27, E4/E5):", a.heading, out);
  PrintLoop("translational loop A_v, z = [y, y_dot] (eq 34):", a.translation, out);
  out << "VERDICT: " << stability::ToString(a.verdict) << " (" << a.reason << ")";
  if (!a.verdicts_agree) out << "  [eigenvalue and Routh-Hurwitz verdicts disagree]";
  out << "\n";
}

void PrintMap(const stability::GridResult& g, std::ostream& out) {
  out << "  rows: W [m]; columns: v0 from " << g.speeds_mps.front() << " to "
      << g.speeds_mps.back() << " m/s (S stable, U unstable, n neutral, . not applicable)\n";
  for (std::size_t i = 0; i < g.widths_m.size(); ++i) {
    out << "  W=" << std::fixed << std::setprecision(3) << g.widths_m[i] << std::defaultfloat << " ";
    for (const auto& cell : g.cells[i]) out << CellChar(cell.verdict);
    out << "\n";
  }
}

int GridExit(int stable, int unstable) {
  if (unstable > 0) return kExitUnstable;
  return stable > 0 ? kExitStable : kExitNoVerdict;
}

int ExitFor(Verdict v) {
  switch (v) {
    case Verdict::kStable: return kExitStable;
    case Verdict::kUnstable: return kExitUnstable;
    default: return kExitNoVerdict;
  }
}

bool BadNumber(double v) { return !std::isfinite(v); }

}  // namespace

void AddStabilityOptions(CLI::App* app, StabilityOptions* o) {
  app->add_option("-c,--config", o->config_path,
                  "Robot configuration (.pbtxt); default: the shipped deploy/config/robot_default.pbtxt");
  app->add_option("-W,--width", o->width_m,
                  "Corridor half-width W [m]: distance from each side of the robot to its wall");
  app->add_option("-D,--wall-ahead", o->wall_ahead_m,
                  "Distance D [m] from the front of the robot to a wall ahead (default: none)");
  app->add_flag("--no-wall-ahead", o->no_wall_ahead, "No wall ahead (the default)");
  app->add_option("-v,--speed", o->speed_mps, "Speed v0 [m/s]");
  app->add_option("--width-range", o->width_range, "Grid of W: MIN MAX STEPS")->expected(3);
  app->add_option("--speed-range", o->speed_range, "Grid of v0: MIN MAX STEPS")->expected(3);
  app->add_flag("--json", o->json, "Print the result as JSON (for scripts)");
}

int RunStability(const StabilityOptions& o, std::ostream& out, std::ostream& err) {
  const std::string path = o.config_path.empty() ? config::DefaultRobotConfigPath() : o.config_path;
  config::RobotConfig robot;
  try {
    robot = config::LoadRobotConfig(path);
  } catch (const config::ConfigError& e) {
    err << "swarmcare stability: invalid configuration:\n" << e.what() << "\n";
    return kExitBadInput;
  }
  const stability::StabilityParams params = config::ToStabilityParams(robot);
  const double d_bar = params.shape.d_bar_m, d_max = params.shape.d_max_m;
  const double v_max = robot.limits().max_speed_mps();

  // Validate the operating-point options.
  auto bad = [&](const std::string& what) {
    err << "swarmcare stability: " << what << "\n";
    return kExitBadInput;
  };
  if (o.wall_ahead_m && o.no_wall_ahead) return bad("--wall-ahead and --no-wall-ahead exclude each other");
  if (o.width_m && (BadNumber(*o.width_m) || *o.width_m <= 0.0))
    return bad("--width: must be a finite number > 0 (allowed: (0, inf) m)");
  if (o.wall_ahead_m && (BadNumber(*o.wall_ahead_m) || *o.wall_ahead_m <= 0.0))
    return bad("--wall-ahead: must be a finite number > 0 (allowed: (0, inf) m)");
  if (o.speed_mps && BadNumber(*o.speed_mps)) return bad("--speed: must be a finite number");
  for (const auto* range : {&o.width_range, &o.speed_range}) {
    if (range->empty()) continue;
    const char* name = range == &o.width_range ? "--width-range" : "--speed-range";
    if (BadNumber((*range)[0]) || BadNumber((*range)[1]) || (*range)[1] < (*range)[0])
      return bad(std::string(name) + ": MIN and MAX must be finite with MIN <= MAX");
    if ((*range)[2] < 1 || (*range)[2] > 1000 || (*range)[2] != std::floor((*range)[2]))
      return bad(std::string(name) + ": STEPS must be an integer in [1, 1000]");
  }
  if (!o.width_range.empty() && o.width_m) return bad("give --width or --width-range, not both");
  if (!o.speed_range.empty() && o.speed_mps) return bad("give --speed or --speed-range, not both");
  const std::optional<double> wall_ahead = o.no_wall_ahead ? std::nullopt : o.wall_ahead_m;

  const bool grid = !o.width_range.empty() || !o.speed_range.empty();
  const bool point = !grid && (o.width_m || o.speed_mps);
  if (point && !(o.width_m && o.speed_mps))
    return bad("an operating point needs both --width and --speed (or use the ranges)");

  if (point) {
    const Analysis a = stability::Analyze(params, {*o.width_m, wall_ahead, *o.speed_mps});
    if (o.json) {
      json j = AnalysisJson(a);
      j["config"] = path;
      out << report::JsonText(j) << "\n";
    } else {
      out << "swarmcare stability: " << path << " (" << robot.name() << ")\n";
      PrintPoint(a, out);
    }
    return ExitFor(a.verdict);
  }

  if (grid) {
    stability::GridSpec spec;
    spec.wall_ahead_m = wall_ahead;
    if (!o.width_range.empty()) {
      spec.width_min_m = o.width_range[0];
      spec.width_max_m = o.width_range[1];
      spec.width_steps = static_cast<int>(o.width_range[2]);
    } else {
      const double w = o.width_m.value_or(0.5 * (d_bar + d_max));
      spec.width_min_m = spec.width_max_m = w;
    }
    if (!o.speed_range.empty()) {
      spec.speed_min_mps = o.speed_range[0];
      spec.speed_max_mps = o.speed_range[1];
      spec.speed_steps = static_cast<int>(o.speed_range[2]);
    } else {
      const double v = o.speed_mps.value_or(v_max);
      spec.speed_min_mps = spec.speed_max_mps = v;
    }
    const stability::GridResult g = stability::AnalyzeGrid(params, spec);
    if (o.json) {
      json j;
      j["config"] = path;
      j["W_m"] = g.widths_m;
      j["v0_mps"] = g.speeds_mps;
      j["D_m"] = wall_ahead ? json(*wall_ahead) : json(nullptr);
      json cells = json::array();
      for (const auto& row : g.cells)
        for (const auto& a : row)
          cells.push_back({{"W_m", a.point.corridor_half_width_m},
                           {"v0_mps", a.point.speed_mps},
                           {"verdict", stability::ToString(a.verdict)},
                           {"heading_margin_per_s", a.heading.eigen_margin}});
      j["cells"] = cells;
      j["counts"] = {{"stable", g.stable}, {"unstable", g.unstable}, {"neutral", g.neutral},
                     {"not_applicable", g.not_applicable}};
      out << report::JsonText(j) << "\n";
    } else {
      out << "swarmcare stability: " << path << " (" << robot.name() << "), D = ";
      if (wall_ahead) out << *wall_ahead << " m\n"; else out << "none\n";
      PrintMap(g, out);
      out << "cells: " << g.stable << " stable, " << g.unstable << " unstable, " << g.neutral
          << " neutral, " << g.not_applicable << " not applicable\n";
    }
    return GridExit(g.stable, g.unstable);
  }

  // The envelope: W strictly inside (d̄, d_max), D none or inside the band, v0 in (0, v_max].
  stability::EnvelopeSpec envelope_spec;
  envelope_spec.max_speed_mps = v_max;
  const stability::EnvelopeResult env = stability::AnalyzeEnvelope(params, envelope_spec);
  json j_walls = json::array();
  std::ostringstream text;
  text << "swarmcare stability: " << path << " (" << robot.name() << ")\n"
       << "method: " << stability::ToString(env.least_stable.method) << "\nenvelope: W in ("
       << d_bar << ", " << d_max << ") m, D none or in the same band, v0 in (0, " << v_max
       << "] m/s\n";
  for (std::size_t k = 0; k < env.grids.size(); ++k) {
    const auto& wall = env.walls_ahead_m[k];
    const stability::GridResult& g = env.grids[k];
    double min_margin = std::numeric_limits<double>::infinity();
    for (const auto& row : g.cells)
      for (const auto& a : row) min_margin = std::min(min_margin, a.heading.eigen_margin);
    text << "D = " << (wall ? std::to_string(*wall).substr(0, 5) + " m" : std::string("none   "))
         << ": " << g.stable << " stable, " << g.unstable << " unstable, "
         << g.neutral + g.not_applicable << " without verdict; smallest heading margin "
         << min_margin << " 1/s\n";
    if (!wall || g.unstable > 0) PrintMap(g, text);
    j_walls.push_back({{"D_m", wall ? json(*wall) : json(nullptr)},
                       {"stable", g.stable},
                       {"unstable", g.unstable},
                       {"no_verdict", g.neutral + g.not_applicable},
                       {"min_heading_margin_per_s", min_margin}});
  }
  const int stable = env.stable, unstable = env.unstable, other = env.no_verdict;
  const Analysis& worst = env.least_stable;
  text << "least stable point:\n";
  PrintPoint(worst, text);
  text << "ENVELOPE: " << stable << " stable, " << unstable << " unstable, " << other
       << " without verdict -> " << (unstable > 0 ? "UNSTABLE" : "stable") << "\n";
  if (o.json) {
    json j;
    j["config"] = path;
    j["envelope"] = j_walls;
    j["counts"] = {{"stable", stable}, {"unstable", unstable}, {"no_verdict", other}};
    j["least_stable_point"] = AnalysisJson(worst);
    j["verdict"] = unstable > 0 ? "unstable" : "stable";
    out << report::JsonText(j) << "\n";
  } else {
    out << text.str();
  }
  return GridExit(stable, unstable);
}

}  // namespace swarmcare::cli
