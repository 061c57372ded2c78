// The person tracker: a walking person's RFID fixes (5 cm noise, 10 Hz) → smoothed position and
// velocity good enough for the following law's feed-forward.
#include "swarmcare/estimation/target_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace swarmcare::estimation {
namespace {

TEST(TargetTracker, EstimatesTheWalkingSpeedAndHeading) {
  TargetTracker tracker({});
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 0.05);
  double worst_speed_error = 0.0, sum_sq_position_error = 0.0;
  int samples = 0;
  for (int k = 0; k <= 300; ++k) {  // 30 s at 0.5 m/s, heading 0.3 rad
    const double t = 0.1 * k;
    const Vec2 truth{0.5 * t * std::cos(0.3), 0.5 * t * std::sin(0.3)};
    tracker.Update(t, {truth.x + noise(rng), truth.y + noise(rng)}, 0.05);
    if (t > 5.0) {
      const TargetState& s = tracker.state();
      worst_speed_error = std::max(worst_speed_error, std::abs(s.speed_mps() - 0.5));
      sum_sq_position_error += std::pow(Norm(s.position_m - truth), 2);
      ++samples;
      EXPECT_NEAR(std::atan2(s.velocity_mps.y, s.velocity_mps.x), 0.3, 0.35) << "t " << t;
    }
  }
  EXPECT_LT(worst_speed_error, 0.15);
  // Smoother than the raw fixes (RMS 5 cm·√2 ≈ 7 cm).
  EXPECT_LT(std::sqrt(sum_sq_position_error / samples), 0.05);
}

TEST(TargetTracker, PredictsAheadAndRejectsJumpsAndOldFixes) {
  TargetTracker tracker({});
  for (int k = 0; k <= 50; ++k) tracker.Update(0.1 * k, {0.5 * 0.1 * k, 0.0}, 0.05);
  const TargetState ahead = tracker.PredictedAt(5.5);
  EXPECT_NEAR(ahead.position_m.x, 2.75, 0.02);
  EXPECT_FALSE(tracker.Update(5.1, {8.0, 3.0}, 0.05));  // 5 m jump: outlier
  EXPECT_EQ(tracker.rejected_fixes(), 1u);
  EXPECT_FALSE(tracker.Update(4.0, {2.0, 0.0}, 0.05));  // older than the last fix
  // The tag really is over there now: after restart_after_rejections (5) rejections in a row the
  // track restarts at the next fix, and says so.
  EXPECT_EQ(tracker.restarts(), 0u);
  for (int k = 2; k <= 5; ++k) EXPECT_FALSE(tracker.Update(5.0 + 0.1 * k, {8.0, 3.0}, 0.05));
  EXPECT_TRUE(tracker.Update(5.6, {8.0, 3.0}, 0.05));
  EXPECT_EQ(tracker.restarts(), 1u);
  EXPECT_NEAR(tracker.state().position_m.x, 8.0, 1e-12);
}

TEST(TargetTracker, AfterADeadStopTheRecentFixMeanIsWhereSheStands) {
  TargetTracker tracker({});
  EXPECT_FALSE(tracker.RecentFixMean().has_value());
  // Noise-free fixes: 5 s at 0.5 m/s along x, then she stands at x = 2.5.
  for (int k = 0; k <= 70; ++k) {
    const double t = 0.1 * k;
    tracker.Update(t, {0.5 * std::min(t, 5.0), 0.0}, 0.05);
    if (k == 50) {
      // Walking: the mean of the last 3 fixes (4.8, 4.9, 5.0 s) lags her by one fix period.
      ASSERT_TRUE(tracker.RecentFixMean().has_value());
      EXPECT_NEAR(tracker.RecentFixMean()->x, 2.45, 1e-12);
    }
    if (k == 55) {
      // 0.5 s after the stop the track still puts her on (the constant-velocity model); the mean
      // of the last three fixes is where she stands.
      std::printf("0.5 s after her stop: track %.3f m on, ahead 0.1 s %.3f m\n",
                  tracker.state().position_m.x - 2.5, tracker.PredictedAt(t + 0.1).position_m.x - 2.5);
      EXPECT_GT(tracker.PredictedAt(t + 0.1).position_m.x, 2.5 + 0.03);
      EXPECT_NEAR(tracker.RecentFixMean()->x, 2.5, 1e-12);
    }
  }
  // A restarted track forgets the old fixes.
  for (int k = 1; k <= 6; ++k) tracker.Update(7.0 + 0.1 * k, {8.0, 3.0}, 0.05);
  ASSERT_EQ(tracker.restarts(), 1u);
  EXPECT_NEAR(tracker.RecentFixMean()->x, 8.0, 1e-12);
  EXPECT_NEAR(tracker.RecentFixMean()->y, 3.0, 1e-12);
}

}  // namespace
}  // namespace swarmcare::estimation
