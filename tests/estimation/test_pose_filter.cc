// The RFID + odometry EKF on a robot driving a known trajectory with noisy encoders and fixes.
#include "swarmcare/estimation/pose_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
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


// ---- The floor-tag grid (the simulator's RFID model, libs/world sensors.h) --------------------

struct GridDriveResult {
  double rms_position_m = 0.0;
  double rms_lateral_m = 0.0;  // across the direction of travel
  double mean_nees = 0.0;
};

// A robot driving `turn_rate(t)` at 0.4 m/s for 60 s over a 0.25 m tag grid: fixes at 10 Hz are
// the tag nearest to the position plus 3 cm jitter (5 % missed), the encoders slip now and then
// (each wheel starts slipping with probability 0.002 per 10 ms sample for 0.2 s, turning up to
// 20 % faster than the ground moves) and carry 0.045 rad/s noise: the simulator's defaults.
template <class TurnRate>
GridDriveResult RunOverTheGrid(std::uint64_t seed, FixModel model, TurnRate turn_rate) {
  constexpr double kPitch = 0.25, kJitter = 0.03;
  PoseFilterParams params;
  params.wheel_radius_m = kR;
  params.half_track_m = kL;
  params.tag_pitch_m = kPitch;
  params.fix_model = model;
  PoseFilter filter(params);
  Drive truth;
  truth.x = 1.0;
  truth.y = 3.0;  // on a tag row: across the travel the fixes say least
  truth.heading = 0.0;
  filter.Initialise({truth.x, truth.y, truth.heading}, 0.05, 0.05);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::array<int, 2> slip_left_ticks{0, 0};
  std::array<double, 2> slip_ratio{0.0, 0.0};
  double right_meas = 0.0, left_meas = 0.0;
  double sum_sq = 0.0, sum_lateral_sq = 0.0, nees = 0.0;
  int samples = 0;
  for (int k = 0; k < 6000; ++k) {
    const double before_r = truth.right, before_l = truth.left;
    truth.Step(0.4, turn_rate(0.01 * k));
    for (std::size_t w = 0; w < 2; ++w) {
      if (slip_left_ticks[w] > 0) {
        --slip_left_ticks[w];
      } else if (uniform(rng) < 0.002) {
        slip_left_ticks[w] = 20;
        slip_ratio[w] = 0.2 * uniform(rng);
      }
    }
    auto measured = [&](double travel, std::size_t w) {
      return travel * (1.0 + (slip_left_ticks[w] > 0 ? slip_ratio[w] : 0.0)) + 0.045 * 0.01 * unit(rng);
    };
    right_meas += measured(truth.right - before_r, 0);
    left_meas += measured(truth.left - before_l, 1);
    filter.PredictWheelAngles(right_meas, left_meas);
    if (k % 10 == 0 && uniform(rng) >= 0.05) {
      const double jx = kJitter * unit(rng), jy = kJitter * unit(rng);
      filter.UpdateFix(kPitch * std::round((truth.x + jx) / kPitch), kPitch * std::round((truth.y + jy) / kPitch),
                       kJitter);
    }
    if (k >= 500) {
      const auto& e = filter.estimate();
      const Eigen::Vector3d err(e.pose.x_m - truth.x, e.pose.y_m - truth.y,
                                WrapAngle(e.pose.heading_rad - truth.heading));
      sum_sq += err.head<2>().squaredNorm();
      const double lateral = -std::sin(truth.heading) * err[0] + std::cos(truth.heading) * err[1];
      sum_lateral_sq += lateral * lateral;
      nees += err.dot(e.covariance.ldlt().solve(err));
      ++samples;
    }
  }
  return {std::sqrt(sum_sq / samples), std::sqrt(sum_lateral_sq / samples), nees / samples};
}

// The loops and straights of the paper's setups: a slow weave (crossing cell edges both ways).
double Weave(double t) { return 0.5 * std::sin(0.25 * t); }
// Straight along a tag row with a slight drift off it and back (setup b's long sides).
double AlongARow(double t) { return 0.05 * std::sin(0.1 * t); }

TEST(PoseFilter, OnTheTagGridTheCellModelLocalisesBetterThanAnInflatedGaussian) {
  for (auto turn : {&Weave, &AlongARow}) {
    double cell_sq = 0.0, gaussian_sq = 0.0, cell_lateral_sq = 0.0, gaussian_lateral_sq = 0.0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const GridDriveResult cell = RunOverTheGrid(seed, FixModel::kCell, turn);
      const GridDriveResult gaussian = RunOverTheGrid(seed, FixModel::kInflatedGaussian, turn);
      cell_sq += cell.rms_position_m * cell.rms_position_m;
      gaussian_sq += gaussian.rms_position_m * gaussian.rms_position_m;
      cell_lateral_sq += cell.rms_lateral_m * cell.rms_lateral_m;
      gaussian_lateral_sq += gaussian.rms_lateral_m * gaussian.rms_lateral_m;
    }
    const double cell_rms = std::sqrt(cell_sq / 6.0), gaussian_rms = std::sqrt(gaussian_sq / 6.0);
    const double cell_lateral = std::sqrt(cell_lateral_sq / 6.0), gaussian_lateral = std::sqrt(gaussian_lateral_sq / 6.0);
    SCOPED_TRACE(turn == &Weave ? "weave" : "along a row");
    std::printf("%s: RMS position error cell %.4f m, inflated Gaussian %.4f m; lateral %.4f / %.4f m\n",
                turn == &Weave ? "weave" : "along a row", cell_rms, gaussian_rms, cell_lateral, gaussian_lateral);
    EXPECT_LT(cell_rms, 0.9 * gaussian_rms);
    EXPECT_LT(cell_lateral, gaussian_lateral);
    EXPECT_LT(cell_rms, 0.035);
  }
}

TEST(PoseFilter, OnTheTagGridTheCellModelsCovarianceIsConsistent) {
  double mean = 0.0;
  for (std::uint64_t seed = 20; seed < 25; ++seed) mean += RunOverTheGrid(seed, FixModel::kCell, &Weave).mean_nees / 5.0;
  std::printf("mean NEES over 5 drives: %.2f (3 for a consistent filter)\n", mean);
  EXPECT_GT(mean, 1.0);
  EXPECT_LT(mean, 9.0);
}

// One cell update against the exact posterior moments, by numerical integration of the prior's
// x marginal times P(tag | x) = Φ((x − tag + p/2)/σ) − Φ((x − tag − p/2)/σ).
TEST(PoseFilter, ACellFixGivesTheExactPosteriorMomentsOnEachAxis) {
  constexpr double kPitch = 0.25, kJitter = 0.03;
  auto cdf = [](double a) { return 0.5 * std::erfc(-a / std::sqrt(2.0)); };
  // Priors: deep inside the cell, near its upper edge, outside it (a fix that tells a lot), wide.
  const struct { double x, sigma; } priors[] = {{2.0, 0.02}, {2.11, 0.03}, {2.16, 0.04}, {2.05, 0.2}};
  for (const auto& prior : priors) {
    PoseFilterParams params;
    params.tag_pitch_m = kPitch;
    params.fix_model = FixModel::kCell;
    PoseFilter filter(params);
    filter.Initialise({prior.x, 1.0, 0.0}, prior.sigma, 0.1);
    ASSERT_EQ(filter.UpdateFix(2.0, 1.0, kJitter), FixResult::kAccepted);
    double mass = 0.0, first = 0.0, second = 0.0;
    const double step = prior.sigma / 2000.0;
    for (double x = prior.x - 10.0 * prior.sigma; x <= prior.x + 10.0 * prior.sigma; x += step) {
      const double u = (x - prior.x) / prior.sigma;
      const double w = std::exp(-0.5 * u * u) *
                       (cdf((x - 2.0 + 0.5 * kPitch) / kJitter) - cdf((x - 2.0 - 0.5 * kPitch) / kJitter));
      mass += w;
      first += w * x;
      second += w * x * x;
    }
    const double mean = first / mass, variance = second / mass - mean * mean;
    SCOPED_TRACE("prior x " + std::to_string(prior.x) + " sigma " + std::to_string(prior.sigma));
    EXPECT_NEAR(filter.estimate().pose.x_m, mean, 1e-6);
    EXPECT_NEAR(filter.estimate().covariance(0, 0), variance, 1e-3 * variance);
    EXPECT_NEAR(filter.estimate().pose.heading_rad, 0.0, 1e-12);  // uncorrelated: untouched
  }
}

TEST(PoseFilter, ACellFixFarFromThePredictionIsAnOutlier) {
  PoseFilterParams params;
  params.tag_pitch_m = 0.25;
  params.fix_model = FixModel::kCell;
  PoseFilter filter(params);
  filter.Initialise({2.0, 1.0, 0.0}, 0.03, 0.05);
  EXPECT_EQ(filter.UpdateFix(2.25, 1.0, 0.03), FixResult::kAccepted);  // the neighbour: near its edge
  EXPECT_EQ(filter.UpdateFix(3.0, 1.0, 0.03), FixResult::kRejectedOutlier);
  EXPECT_EQ(filter.rejected_fixes(), 1u);
  EXPECT_NEAR(filter.estimate().pose.x_m, 2.1, 0.05);
}

}  // namespace
}  // namespace swarmcare::estimation
