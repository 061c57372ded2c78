#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "swarmcare/report/report.h"

namespace swarmcare::report {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string Fixed(double value, int decimals = 3) {
  if (std::isinf(value)) return value > 0 ? "-" : "-inf";
  if (std::isnan(value)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// " side_beam 6.3 s kinect_sector 0.5 s": a value per enum name, those above `shown_above` only
// (every one with -inf).
template <typename Enum, std::size_t Count>
std::string ByName(const std::array<double, Count>& values, const char* (*namer)(Enum), double shown_above,
                   int decimals, const char* unit) {
  std::string out;
  for (std::size_t i = 0; i < Count; ++i)
    if (values[i] > shown_above)
      out += std::string(" ") + namer(static_cast<Enum>(i)) + " " + Fixed(values[i], decimals) + " " + unit;
  return out;
}

std::string ByStopCause(const std::array<double, metrics::kStopCauseCount>& seconds, bool with_zeros) {
  return ByName(seconds, metrics::StopCauseName, with_zeros ? -kInfinity : 0.0, 1, "s");
}

// " following 0.120 m avoiding 0.300 m stopped 0.410 m (of which side_beam 0.330 m ...)": where
// a mean following error accrued, the parts that print as more than 0.000 m; empty if none does.
std::string ErrorByMode(const std::array<double, metrics::kRobotModeCount>& by_mode,
                        const std::array<double, metrics::kStopCauseCount>& stopped_by_cause) {
  constexpr double kPrintsAsZeroM = 0.0005;
  std::string out = ByName(by_mode, metrics::RobotModeName, kPrintsAsZeroM, 3, "m");
  if (const std::string causes = ByName(stopped_by_cause, metrics::StopCauseName, kPrintsAsZeroM, 3, "m");
      !causes.empty())
    out += " (of which" + causes + ")";
  return out;
}

std::string Pad(const std::string& text, std::size_t width) {
  // Left-aligned, counted in bytes (all our text is ASCII).
  return text.size() >= width ? text : text + std::string(width - text.size(), ' ');
}

std::string Row(const std::vector<std::string>& cells, const std::vector<std::size_t>& widths) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += Pad(cells[i], widths[i]) + (i + 1 < cells.size() ? "  " : "");
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line + "\n";
}

std::string Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> widths(header.size(), 0);
  for (std::size_t i = 0; i < header.size(); ++i) widths[i] = header[i].size();
  for (const auto& row : rows)
    for (std::size_t i = 0; i < row.size() && i < widths.size(); ++i) widths[i] = std::max(widths[i], row[i].size());
  std::string out = Row(header, widths);
  std::size_t total = 0;
  for (std::size_t w : widths) total += w + 2;
  out += std::string(total > 2 ? total - 2 : 0, '-') + "\n";
  for (const auto& row : rows) out += Row(row, widths);
  return out;
}

std::string Verdict(const metrics::RunMetrics& run) {
  return run.passed ? "PASS" : "FAIL (" + run.FirstFailure() + ")";
}

}  // namespace

std::string FormatRunTable(const metrics::RunMetrics& run) {
  std::string out = "run: " + run.name + "  (" + Fixed(run.duration_s, 1) + " s, " +
                    std::to_string(run.sample_count) + " samples)\n";
  std::vector<std::vector<std::string>> rows;
  for (std::size_t r = 0; r < run.robots.size(); ++r) {
    const metrics::RobotMetrics& m = run.robots[r];
    rows.push_back({std::to_string(r), Fixed(m.mean_following_error_m), Fixed(m.max_following_error_m),
                    Fixed(m.min_clearance_obstacles_m), Fixed(m.min_clearance_person_m),
                    Fixed(m.min_clearance_passers_by_m), Fixed(m.min_clearance_robots_m),
                    Fixed(m.ripple_rms_m), std::to_string(m.robot_caused_collisions),
                    std::to_string(m.passer_by_contacts),
                    Fixed(m.time_in_mode_s[1], 1) + "/" + Fixed(m.time_in_mode_s[2], 1) + "/" +
                        Fixed(m.time_in_mode_s[3] + m.time_in_mode_s[4], 1),
                    Fixed(m.target_lost_s, 1)});
  }
  out += Table({"robot", "mean_err_m", "max_err_m", "clr_obst_m", "clr_person_m", "clr_passers_m",
                "clr_robots_m", "ripple_m", "caused", "pb_contacts", "follow/avoid/stop_s", "lost_s"},
               rows);
  // What held the robots in their Figure-6 stops (the stop_s column less the protective stops).
  for (std::size_t r = 0; r < run.robots.size(); ++r) {
    const metrics::RobotMetrics& m = run.robots[r];
    if (m.time_in_mode_s[static_cast<std::size_t>(metrics::RobotMode::kStopped)] <= 0.0) continue;
    out += "robot " + std::to_string(r) + " Figure-6 stops by what fired them:" +
           ByStopCause(m.time_stopped_by_cause_s, false) + "\n";
  }
  for (std::size_t r = 0; r < run.robots.size(); ++r) {
    const metrics::RobotMetrics& m = run.robots[r];
    const std::string parts = ErrorByMode(m.following_error_by_mode_m, m.following_error_stopped_by_cause_m);
    if (parts.empty()) continue;  // no error, or metrics read from a report written before the split
    out += "robot " + std::to_string(r) + " mean following error " + Fixed(m.mean_following_error_m) +
           " m, accrued while" + parts + "\n";
  }
  out += "formation health: " + Fixed(100.0 * run.team.formation_health, 1) + " %, " +
         std::to_string(run.collisions.size()) + " contact event(s), " +
         std::to_string(run.protective_stops.size()) + " protective-stop event(s), worst reaction " +
         Fixed(run.WorstProtectiveStopReaction(), 2) + " s\n";
  out += "rehabilitee stood still: " + Fixed(run.person_standstill_s, 1) + " s in all, longest " +
         Fixed(run.person_longest_standstill_s, 1) + " s\n";
  if (std::isfinite(run.person_min_clearance_static_m)) {
    out += "rehabilitee's clearance to walls and bodies she cannot step over: " +
           Fixed(run.person_min_clearance_static_m) + " m";
    if (run.person_inside_static_s > 0.0)
      out += "; her walk went through one for " + Fixed(run.person_inside_static_s, 2) +
             " s (a fault of the simulated walk, not of the robots)";
    out += "\n";
  }
  for (const metrics::CriterionResult& c : run.criteria)
    out += "  " + std::string(c.passed ? "ok   " : "FAIL ") + c.name + ": measured " + Fixed(c.measured) +
           ", limit " + Fixed(c.limit) + "\n";
  out += "verdict: " + Verdict(run) + "\n";
  return out;
}

std::string FormatSummaryTable(std::span<const metrics::RunMetrics> runs) {
  std::vector<std::vector<std::string>> rows;
  for (const metrics::RunMetrics& run : runs)
    rows.push_back({run.name, std::to_string(run.RobotCausedCollisions()), std::to_string(run.PasserByContacts()),
                    Fixed(run.MinClearanceToPeople()), Fixed(run.MinClearanceToPerson()),
                    Fixed(run.WorstMeanFollowingError()), Fixed(run.MaxFollowingError()), Fixed(run.WorstRipple()),
                    run.protective_stops.empty() ? "-" : Fixed(run.WorstProtectiveStopReaction(), 2),
                    Verdict(run)});
  return Table({"setup", "collisions", "pb_contacts", "min_clr_people_m", "min_clr_person_m", "mean_err_m",
                "max_err_m", "ripple_m", "stop_react_s", "pass"},
               rows);
}

std::string FormatBatchSummary(const std::string& family, const metrics::BatchSummary& s) {
  std::string out = family + ": " + std::to_string(s.runs) + " runs, collision-free (robot-caused) " +
                    std::to_string(s.collision_free_runs) + "/" + std::to_string(s.runs) + " = " +
                    Fixed(100.0 * s.collision_free_rate, 1) + " %, passed " + std::to_string(s.passed_runs) + "/" +
                    std::to_string(s.runs) + " = " + Fixed(100.0 * s.pass_rate, 1) + " %, runs with passer-by " +
                    "contacts (counted apart) " + std::to_string(s.runs_with_passer_by_contacts) + "\n";
  auto row = [](const std::string& name, const metrics::Distribution& d) {
    return std::vector<std::string>{name, Fixed(d.min), Fixed(d.p05), Fixed(d.p50), Fixed(d.p95), Fixed(d.max),
                                    Fixed(d.mean)};
  };
  out += Table({"quantity", "min", "p5", "p50", "p95", "max", "mean"},
               {row("mean_following_error_m", s.worst_mean_following_error_m),
                row("max_following_error_m", s.max_following_error_m),
                row("min_clearance_person_m", s.min_clearance_to_person_m),
                row("min_clearance_people_m", s.min_clearance_to_people_m), row("ripple_rms_m", s.ripple_rms_m),
                row("person_longest_standstill_s", s.person_longest_standstill_s)});
  out += "runs in which the rehabilitee stood still for more than " + Fixed(metrics::kLongStandstillS, 0) +
         " s on end: " + std::to_string(s.runs_with_long_person_standstill) + "/" + std::to_string(s.runs) + "\n";
  out += "runs in which her walk went through a wall or a table she cannot step over (a fault of the "
         "simulated walk): " + std::to_string(s.runs_with_person_inside_static) + "/" + std::to_string(s.runs) + "\n";
  out += "worst protective-stop reaction: " + Fixed(s.worst_protective_stop_reaction_s, 2) + " s\n";
  out += "Figure-6 stops per run (all robots, mean) by what fired them:" +
         ByStopCause(s.mean_time_stopped_by_cause_s, true) + "\n";
  if (const std::string parts = ErrorByMode(s.worst_following_error_by_mode_m, s.worst_following_error_stopped_by_cause_m);
      !parts.empty())
    out += "worst robot's mean following error (mean " + Fixed(s.worst_mean_following_error_m.mean) +
           " m), accrued while" + parts + "\n";
  out += "worst seeds:";
  for (const metrics::WorstSeed& w : s.worst_seeds)
    out += "\n  seed " + std::to_string(w.seed) + ": " + w.reason + ", min clearance to people " +
           Fixed(w.min_clearance_to_people_m) + " m";
  return out + "\n";
}

}  // namespace swarmcare::report
