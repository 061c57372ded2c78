// The person's trail smoother (centred_average.h): exact on straight lines, no lag, noise cut by
// the window, corners not overshot the way a causal filter's estimate overshoots them.
#include "swarmcare/estimation/centred_average.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swarmcare/estimation/target_tracker.h"

namespace swarmcare::estimation {
namespace {

TEST(CentredAverage, EachPointIsTheMeanOfItsWindowAndComesHalfAWindowLate) {
  CentredAverage smoother(0.25);  // fixes at 10 Hz: the mean of up to 5 (t - 0.2 … t + 0.2)
  std::vector<Vec2> out;
  for (int i = 0; i <= 10; ++i) {
    const std::vector<Vec2> ready = smoother.Add(0.1 * i, {static_cast<double>(i * i), 0.0});
    out.insert(out.end(), ready.begin(), ready.end());
    // Fix i's window closes with fix i + 3 (0.3 s > 0.25 s later).
    EXPECT_EQ(out.size(), static_cast<std::size_t>(std::max(i - 2, 0))) << "after fix " << i;
  }
  ASSERT_EQ(out.size(), 8u);
  EXPECT_DOUBLE_EQ(out[0].x, 0.0);                // fix 0: nothing before it, so itself only
  EXPECT_DOUBLE_EQ(out[1].x, (0 + 1 + 4) / 3.0);  // fix 1: one on each side
  EXPECT_DOUBLE_EQ(out[4].x, (4 + 9 + 16 + 25 + 36) / 5.0);  // fix 4: fixes 2-6
}

TEST(CentredAverage, TheWindowHoldsEveryFixWithinHalfAWindowOnEachSideAndNoMore) {
  // 10 Hz and ±0.5 s: stamps 0.1·i put the outermost fixes at ±0.5 s give or take rounding; both
  // count (11 fixes), and a point is ready with the fix 0.6 s after its own.
  CentredAverage smoother(0.5);
  std::vector<Vec2> out;
  for (int i = 0; i <= 20; ++i) {
    const std::vector<Vec2> ready = smoother.Add(0.1 * i, {i == 10 ? 11.0 : 0.0, static_cast<double>(i)});
    out.insert(out.end(), ready.begin(), ready.end());
    EXPECT_EQ(out.size(), static_cast<std::size_t>(std::max(i - 5, 0))) << "after fix " << i;
    EXPECT_LE(smoother.buffered_fixes(), 12u) << "only what a window still needs is kept";
  }
  ASSERT_EQ(out.size(), 15u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    // The spike at fix 10 is in the windows of fixes 5..14 (11 fixes each: 1.0), not beyond.
    const bool sees_spike = i >= 5 && i <= 14;
    EXPECT_NEAR(out[i].x, sees_spike ? 1.0 : 0.0, 1e-12) << i;
    EXPECT_NEAR(out[i].y, static_cast<double>(i), 1e-12) << i;
  }
}

TEST(CentredAverage, AMissingFixKeepsTheWindowSymmetricInCountAndAGapEndsIt) {
  CentredAverage smoother(0.25);  // ±2 fixes at 10 Hz
  std::vector<std::pair<double, Vec2>> out;
  std::vector<double> stamps;
  for (int i = 0; i <= 30; ++i)
    if (i != 12 && (i < 18 || i > 24)) stamps.push_back(0.1 * i);  // fix 12 missed; 18-24 a gap
  for (const double t : stamps)
    for (const Vec2 p : smoother.Add(t, {t, 0.0})) out.push_back({0.0, p});
  std::size_t idx = 0;
  for (const double t : stamps) {
    if (idx >= out.size()) break;
    out[idx++].first = t;
  }
  for (const auto& [t, p] : out) {
    // Fix 1.1: two before it, one after (1.2 missed): k = 1, uneven in time (the documented bias).
    if (std::abs(t - 1.1) < 1e-9) {
      EXPECT_NEAR(p.x, (1.0 + 1.1 + 1.3) / 3.0, 1e-9);
    } else if (std::abs(t - 1.7) < 1e-9) {
      EXPECT_NEAR(p.x, 1.7, 1e-9) << "nothing after it within the window";
    } else if (std::abs(t - 2.5) < 1e-9) {
      EXPECT_NEAR(p.x, 2.5, 1e-9) << "nothing before it within the window";
    }
  }
  EXPECT_THROW(CentredAverage(-0.1), std::invalid_argument);
  EXPECT_THROW(CentredAverage(NAN), std::invalid_argument);
  smoother.Clear();
  EXPECT_EQ(smoother.buffered_fixes(), 0u);
  EXPECT_TRUE(smoother.Add(0.0, {5, 5}).empty());  // after Clear an earlier stamp starts afresh
}

TEST(CentredAverage, IsExactOnAStraightWalkAndIgnoresBadOrRepeatedFixes) {
  CentredAverage smoother(0.5);
  std::vector<Vec2> out;
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.1 * i;
    auto ready = smoother.Add(t, {1.0 + 0.5 * t, 2.0 - 0.2 * t});
    out.insert(out.end(), ready.begin(), ready.end());
    EXPECT_TRUE(smoother.Add(t, {99, 99}).empty());        // same stamp
    EXPECT_TRUE(smoother.Add(t - 0.05, {99, 99}).empty()); // older stamp
    EXPECT_TRUE(smoother.Add(NAN, {1, 1}).empty());
    EXPECT_TRUE(smoother.Add(t + 0.01, {NAN, 1}).empty());  // not finite: dropped, not stored
  }
  ASSERT_GE(out.size(), 30u);
  for (std::size_t i = 0; i < out.size(); ++i) {  // symmetric windows: no lag, no error
    const double t = 0.1 * static_cast<double>(i);
    EXPECT_NEAR(out[i].x, 1.0 + 0.5 * t, 1e-9) << i;
    EXPECT_NEAR(out[i].y, 2.0 - 0.2 * t, 1e-9) << i;
  }
}

TEST(CentredAverage, CutsTagNoiseAndDoesNotOvershootACornerLikeTheTracker) {
  // A person walks east at 0.5 m/s, turns north through a quarter circle of 0.3 m radius, walks
  // on; tag fixes at 10 Hz with 5 cm noise.
  auto truth = [](double t) -> Vec2 {
    const double v = 0.5, r = 0.3, arc_s = (M_PI / 2) * r / v;
    if (t <= 4.0) return {v * t, 0.0};
    if (t <= 4.0 + arc_s) {
      const double a = (t - 4.0) * v / r;
      return {2.0 + r * std::sin(a), r - r * std::cos(a)};
    }
    return {2.0 + r, r + v * (t - 4.0 - arc_s)};
  };
  // Distance of a point from the true path (a straight east leg, the arc, a straight north leg).
  auto off_path = [](Vec2 p) {
    const double r = 0.3;
    if (p.x <= 2.0) return std::abs(p.y);
    if (p.y >= r) return std::abs(p.x - (2.0 + r));
    return std::abs(std::hypot(p.x - 2.0, p.y - r) - r);
  };
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  CentredAverage smoother(0.5);
  TargetTracker tracker(TargetTrackerParams{});
  double smoothed_sq = 0.0, tracked_sq = 0.0, raw_sq = 0.0, smoothed_max = 0.0, tracked_max = 0.0;
  int n_smoothed = 0, n_tracked = 0;
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.1 * i;
    const Vec2 fix = truth(t) + Vec2{noise(rng), noise(rng)};
    raw_sq += off_path(fix) * off_path(fix);
    if (tracker.Update(t, fix, 0.05) && t > 1.0) {
      const double e = off_path(tracker.state().position_m);
      tracked_sq += e * e;
      tracked_max = std::max(tracked_max, e);
      ++n_tracked;
    }
    for (const Vec2 p : smoother.Add(t, fix)) {
      const double e = off_path(p);
      smoothed_sq += e * e;
      smoothed_max = std::max(smoothed_max, e);
      ++n_smoothed;
    }
  }
  ASSERT_GT(n_smoothed, 80);
  const double smoothed_rms = std::sqrt(smoothed_sq / n_smoothed), tracked_rms = std::sqrt(tracked_sq / n_tracked);
  EXPECT_LT(smoothed_rms, 0.025) << "raw fixes " << std::sqrt(raw_sq / 101);
  EXPECT_LT(smoothed_rms, 0.8 * tracked_rms);
  EXPECT_LT(smoothed_max, tracked_max);
}

}  // namespace
}  // namespace swarmcare::estimation
