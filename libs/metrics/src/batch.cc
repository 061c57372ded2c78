#include "swarmcare/metrics/batch.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace swarmcare::metrics {

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("Percentile: no values");
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("Percentile: q must be in [0, 1]");
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

Distribution Distribute(const std::vector<double>& values) {
  if (values.empty()) throw std::invalid_argument("Distribute: no values");
  Distribution d;
  d.min = *std::min_element(values.begin(), values.end());
  d.max = *std::max_element(values.begin(), values.end());
  d.p05 = Percentile(values, 0.05);
  d.p50 = Percentile(values, 0.50);
  d.p95 = Percentile(values, 0.95);
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  return d;
}

BatchSummary Summarize(std::span<const std::uint64_t> seeds, std::span<const RunMetrics> runs, int worst_count) {
  if (seeds.size() != runs.size() || runs.empty())
    throw std::invalid_argument("Summarize: need one seed per run and at least one run");
  BatchSummary s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> mean_error, max_error, person, people, ripple, standstill;
  struct Ranked {
    int collisions;
    bool failed;
    double clearance;
    std::uint64_t seed;
    std::string reason;
  };
  std::vector<Ranked> ranked;
  const double run_count = static_cast<double>(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunMetrics& run = runs[i];
    const int collisions = run.RobotCausedCollisions();
    if (collisions == 0) ++s.collision_free_runs;
    if (run.passed) ++s.passed_runs;
    if (run.PasserByContacts() > 0) ++s.runs_with_passer_by_contacts;
    mean_error.push_back(run.WorstMeanFollowingError());
    max_error.push_back(run.MaxFollowingError());
    person.push_back(run.MinClearanceToPerson());
    people.push_back(run.MinClearanceToPeople());
    ripple.push_back(run.WorstRipple());
    standstill.push_back(run.person_longest_standstill_s);
    if (run.person_longest_standstill_s > kLongStandstillS) ++s.runs_with_long_person_standstill;
    if (run.person_inside_static_s > 0.0) ++s.runs_with_person_inside_static;
    s.worst_protective_stop_reaction_s = std::max(s.worst_protective_stop_reaction_s, run.WorstProtectiveStopReaction());
    for (const RobotMetrics& robot : run.robots)
      for (std::size_t c = 0; c < s.mean_time_stopped_by_cause_s.size(); ++c)
        s.mean_time_stopped_by_cause_s[c] += robot.time_stopped_by_cause_s[c] / run_count;
    if (const RobotMetrics* worst = run.WorstFollowingRobot()) {
      for (std::size_t m = 0; m < s.worst_following_error_by_mode_m.size(); ++m)
        s.worst_following_error_by_mode_m[m] += worst->following_error_by_mode_m[m] / run_count;
      for (std::size_t c = 0; c < s.worst_following_error_stopped_by_cause_m.size(); ++c)
        s.worst_following_error_stopped_by_cause_m[c] += worst->following_error_stopped_by_cause_m[c] / run_count;
    }
    std::string reason;
    if (collisions > 0) reason = std::to_string(collisions) + " robot-caused collision(s)";
    if (!run.passed) reason += (reason.empty() ? "" : "; ") + std::string("fails ") + run.FirstFailure();
    if (reason.empty()) reason = "passed";
    ranked.push_back({collisions, !run.passed, run.MinClearanceToPeople(), seeds[i], reason});
  }
  s.collision_free_rate = static_cast<double>(s.collision_free_runs) / s.runs;
  s.pass_rate = static_cast<double>(s.passed_runs) / s.runs;
  s.worst_mean_following_error_m = Distribute(mean_error);
  s.max_following_error_m = Distribute(max_error);
  s.min_clearance_to_person_m = Distribute(person);
  s.min_clearance_to_people_m = Distribute(people);
  s.ripple_rms_m = Distribute(ripple);
  s.person_longest_standstill_s = Distribute(standstill);
  std::sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    return std::make_tuple(-a.collisions, !a.failed, a.clearance, a.seed) <
           std::make_tuple(-b.collisions, !b.failed, b.clearance, b.seed);
  });
  for (int i = 0; i < worst_count && i < static_cast<int>(ranked.size()); ++i) {
    const Ranked& r = ranked[static_cast<std::size_t>(i)];
    s.worst_seeds.push_back({r.seed, r.reason, r.collisions, r.clearance});
  }
  return s;
}

}  // namespace swarmcare::metrics
