// The RFID + odometry EKF on a robot driving a known trajectory with noisy encoders and fixes.
#include "swarmcare/estimation/pose_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace swarmcare::estimation {
namespace {

constexpr double kR = 0.05, kL = 0.14;

struct Drive {
  double x = 1.0, y = 1.0, heading = 0.3;
  double right = 0.0, left = 0.0;  // true cumulative wheel angles
  // Advances 10 ms at speed v and turn rate w (exact arc).
  void Step(double v, double w, double dt = 0.01) {
    const double mid = heading + 0.5 * w * dt;
    x += v * dt * std::cos(mid);
    y += v * dt * std::sin(mid);
    heading += w * dt;
    right += (v + kL * w) * dt / kR;
    left += (v - kL * w) * dt / kR;
  }
};

struct Errors {
  double rms_position_m = 0.0;
  double final_heading_error_rad = 0.0;
  double mean_nees = 0.0;
};

Errors RunSlalom(std::uint64_t seed, bool start_unknown) {
  PoseFilterParams params;
  params.wheel_radius_m = kR;
  params.half_track_m = kL;
  params.fix_std_dev_m = 0.05;
  PoseFilter filter(params);
  Drive truth;
  if (!start_unknown) filter.Initialise({truth.x, truth.y, truth.heading}, 0.05, 0.05);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> fix_noise(0.0, 0.05), slip(0.0, 0.005);
  double sum_sq = 0.0, nees = 0.0;
  int samples = 0;
  double right_meas = 0.0, left_meas = 0.0;
  for (int k = 0; k < 6000; ++k) {  // 60 s: a slalom at 0.5 m/s
    const double w = 0.6 * std::sin(0.2 * k * 0.01);
    const double before_r = truth.right, before_l = truth.left;
    truth.Step(0.5, w);
    right_meas += (truth.right - before_r) * (1.0 + slip(rng));
    left_meas += (truth.left - before_l) * (1.0 + slip(rng));
    filter.PredictWheelAngles(right_meas, left_meas);
    if (k % 10 == 0) filter.UpdateFix(truth.x + fix_noise(rng), truth.y + fix_noise(rng), 0.05);
    if (k > 1000 && filter.estimate().initialised) {
      const auto& e = filter.estimate();
      const Eigen::Vector3d err(e.pose.x_m - truth.x, e.pose.y_m - truth.y,
                                WrapAngle(e.pose.heading_rad - truth.heading));
      sum_sq += err.head<2>().squaredNorm();
      nees += err.dot(e.covariance.ldlt().solve(err));
      ++samples;
    }
  }
  const auto& e = filter.estimate();
  return {std::sqrt(sum_sq / samples), std::abs(WrapAngle(e.pose.heading_rad - truth.heading)),
          nees / samples};
}

TEST(PoseFilter, TracksBetterThanTheRawFixes) {
  const Errors e = RunSlalom(1, false);
  EXPECT_LT(e.rms_position_m, 0.05 * std::sqrt(2.0));  // the raw fixes' RMS position error
  EXPECT_LT(e.final_heading_error_rad, 0.05);
}

TEST(PoseFilter, FindsTheHeadingFromMotionWhenStartedWithoutOne) {
  const Errors e = RunSlalom(2, true);
  EXPECT_LT(e.final_heading_error_rad, 0.05);
  EXPECT_LT(e.rms_position_m, 0.08);
}

TEST(PoseFilter, CovarianceIsConsistent) {
  // Normalised estimation error squared, averaged: 3 for a consistent 3-state filter; allow the
  // usual factor for a linearised filter with an approximate slip model.
  double mean = 0.0;
  for (std::uint64_t seed = 10; seed < 15; ++seed) mean += RunSlalom(seed, false).mean_nees / 5.0;
  EXPECT_GT(mean, 1.0);
  EXPECT_LT(mean, 9.0);
}

TEST(PoseFilter, RejectsOutlierFixesAndReinitialisesWhenKidnapped) {
  PoseFilterParams params;
  PoseFilter filter(params);
  EXPECT_FALSE(filter.estimate().initialised);
  EXPECT_EQ(filter.UpdateFix(2.0, 3.0, 0.05), FixResult::kInitialised);
  EXPECT_TRUE(filter.estimate().initialised);
  EXPECT_EQ(filter.UpdateFix(2.01, 3.0, 0.05), FixResult::kAccepted);
  EXPECT_EQ(filter.UpdateFix(5.0, 3.0, 0.05), FixResult::kRejectedOutlier);
  EXPECT_NEAR(filter.estimate().pose.x_m, 2.0, 0.05);
  EXPECT_EQ(filter.rejected_fixes(), 1u);
  for (int i = 1; i < params.reinitialise_after_rejections; ++i) filter.UpdateFix(5.0, 3.0, 0.05);
  EXPECT_EQ(filter.UpdateFix(5.0, 3.0, 0.05), FixResult::kInitialised);
  EXPECT_NEAR(filter.estimate().pose.x_m, 5.0, 1e-12);
}

TEST(PoseFilter, OdometryAloneIntegratesTheArc) {
  PoseFilterParams params;
  params.wheel_radius_m = kR;
  params.half_track_m = kL;
  PoseFilter filter(params);
  Drive truth;
  filter.Initialise({truth.x, truth.y, truth.heading}, 0.01, 0.01);
  filter.PredictWheelAngles(truth.right, truth.left);
  for (int k = 0; k < 500; ++k) {
    truth.Step(0.4, 0.5);
    filter.PredictWheelAngles(truth.right, truth.left);
  }
  EXPECT_NEAR(filter.estimate().pose.x_m, truth.x, 1e-9);
  EXPECT_NEAR(filter.estimate().pose.y_m, truth.y, 1e-9);
  EXPECT_NEAR(filter.estimate().pose.heading_rad, WrapAngle(truth.heading), 1e-9);
  // Uncertainty grows without fixes.
  EXPECT_GT(filter.estimate().covariance(0, 0), 0.01 * 0.01);
}

}  // namespace
}  // namespace swarmcare::estimation
