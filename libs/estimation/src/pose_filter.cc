#include "swarmcare/estimation/pose_filter.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace swarmcare::estimation {

PoseFilter::PoseFilter(const PoseFilterParams& params) : params_(params) {}

void PoseFilter::Initialise(const Pose2D& pose, double position_std_m, double heading_std_rad) {
  estimate_.pose = pose;
  estimate_.covariance = Eigen::Vector3d(position_std_m * position_std_m,
                                         position_std_m * position_std_m,
                                         heading_std_rad * heading_std_rad)
                             .asDiagonal();
  estimate_.initialised = true;
  consecutive_rejections_ = 0;
}

void PoseFilter::PredictWheelAngles(double right_angle_rad, double left_angle_rad) {
  if (!last_right_rad_) {
    last_right_rad_ = right_angle_rad;
    last_left_rad_ = left_angle_rad;
    return;
  }
  const double R = params_.wheel_radius_m, L = params_.half_track_m;
  const double travel_right = R * (right_angle_rad - *last_right_rad_);
  const double travel_left = R * (left_angle_rad - *last_left_rad_);
  last_right_rad_ = right_angle_rad;
  last_left_rad_ = left_angle_rad;
  if (!estimate_.initialised) return;

  const double ds = 0.5 * (travel_right + travel_left);
  const double dphi = (travel_right - travel_left) / (2.0 * L);
  Pose2D& p = estimate_.pose;
  const double mid = p.heading_rad + 0.5 * dphi;
  const double c = std::cos(mid), s = std::sin(mid);
  p.x_m += ds * c;
  p.y_m += ds * s;
  p.heading_rad = WrapAngle(p.heading_rad + dphi);

  // Jacobians of the arc model w.r.t. the state and the two wheel travels.
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -ds * s;
  F(1, 2) = ds * c;
  Eigen::Matrix<double, 3, 2> G;  // columns: right, left wheel travel
  G << 0.5 * c - ds * s / (4.0 * L), 0.5 * c + ds * s / (4.0 * L),  //
      0.5 * s + ds * c / (4.0 * L), 0.5 * s - ds * c / (4.0 * L),   //
      1.0 / (2.0 * L), -1.0 / (2.0 * L);
  const double floor_m = 1e-4;  // keeps Q positive when standing still
  const double sr = params_.slip_fraction * std::abs(travel_right) + floor_m;
  const double sl = params_.slip_fraction * std::abs(travel_left) + floor_m;
  const Eigen::Matrix2d wheel_noise = Eigen::Vector2d(sr * sr, sl * sl).asDiagonal();
  estimate_.covariance = F * estimate_.covariance * F.transpose() + G * wheel_noise * G.transpose();
}

FixResult PoseFilter::UpdateFix(double x_m, double y_m, double std_dev_m) {
  const double sigma = std_dev_m > 0.0 ? std_dev_m : params_.fix_std_dev_m;
  // The grid's quantisation error is uniform over a pitch (pitch²/12 per axis) but not white: the
  // fixes repeat one tag while the robot crosses it, so successive errors are strongly correlated.
  // Counting the grid term twice keeps the Gaussian model from averaging it away as if it were white.
  constexpr double kCorrelatedQuantisation = 2.0;
  const double inflated_variance =
      sigma * sigma + kCorrelatedQuantisation * params_.tag_pitch_m * params_.tag_pitch_m / 12.0;
  if (!estimate_.initialised || consecutive_rejections_ >= params_.reinitialise_after_rejections) {
    const double heading = estimate_.initialised ? estimate_.pose.heading_rad : 0.0;
    Initialise({x_m, y_m, heading}, std::sqrt(inflated_variance), params_.initial_heading_std_rad);
    return FixResult::kInitialised;
  }
  const bool cell = params_.tag_pitch_m > 0.0 && params_.fix_model == FixModel::kCell;
  const FixResult result = cell ? UpdateCellFix(x_m, y_m, sigma) : UpdateGaussianFix(x_m, y_m, inflated_variance);
  if (result == FixResult::kRejectedOutlier) {
    ++rejected_fixes_;
    ++consecutive_rejections_;
  } else {
    consecutive_rejections_ = 0;
  }
  return result;
}

FixResult PoseFilter::UpdateGaussianFix(double x_m, double y_m, double variance) {
  Eigen::Matrix<double, 2, 3> H = Eigen::Matrix<double, 2, 3>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Vector2d innovation(x_m - estimate_.pose.x_m, y_m - estimate_.pose.y_m);
  const Eigen::Matrix2d S =
      H * estimate_.covariance * H.transpose() + variance * Eigen::Matrix2d::Identity();
  const double mahalanobis_sq = innovation.dot(S.ldlt().solve(innovation));
  if (!(mahalanobis_sq <= params_.outlier_gate_chi2)) return FixResult::kRejectedOutlier;
  const Eigen::Matrix<double, 3, 2> K = estimate_.covariance * H.transpose() * S.inverse();
  const Eigen::Vector3d dx = K * innovation;
  estimate_.pose.x_m += dx[0];
  estimate_.pose.y_m += dx[1];
  estimate_.pose.heading_rad = WrapAngle(estimate_.pose.heading_rad + dx[2]);
  // Joseph form keeps the covariance symmetric positive definite.
  const Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity() - K * H;
  estimate_.covariance = I_KH * estimate_.covariance * I_KH.transpose() +
                         variance * K * K.transpose();
  return FixResult::kAccepted;
}

namespace {

double NormalPdf(double a) { return std::exp(-0.5 * a * a) / std::sqrt(2.0 * std::numbers::pi); }
double NormalCdf(double a) { return 0.5 * std::erfc(-a / std::numbers::sqrt2); }

// Φ(a_lo) − Φ(a_hi) for a_lo > a_hi, on the side where the two terms do not cancel.
double BoxMass(double a_lo, double a_hi) {
  if (a_lo + a_hi > 0.0) return NormalCdf(-a_hi) - NormalCdf(-a_lo);
  return NormalCdf(a_lo) - NormalCdf(a_hi);
}

}  // namespace

FixResult PoseFilter::UpdateCellFix(double x_m, double y_m, double jitter_m) {
  const double half_pitch = 0.5 * params_.tag_pitch_m;
  const std::array<double, 2> tag{x_m, y_m};
  auto mean = [&](int axis) { return axis == 0 ? estimate_.pose.x_m : estimate_.pose.y_m; };
  // Gate: how far the predicted position lies outside the tag's cell, in σ of prediction and jitter.
  double distance_sq = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double spread = std::sqrt(estimate_.covariance(axis, axis) + jitter_m * jitter_m);
    const double outside = std::max(0.0, std::abs(mean(axis) - tag[static_cast<std::size_t>(axis)]) - half_pitch);
    distance_sq += (outside / spread) * (outside / spread);
  }
  if (!(distance_sq <= params_.outlier_gate_chi2)) return FixResult::kRejectedOutlier;
  // One axis after the other (the likelihood factorises: the tag is rounded per axis, the jitter is
  // independent per axis); the second sees the first's update through the covariance.
  for (int axis = 0; axis < 2; ++axis) {
    const double prior_variance = estimate_.covariance(axis, axis);
    const double spread = std::sqrt(prior_variance + jitter_m * jitter_m);
    const double a_lo = (mean(axis) - (tag[static_cast<std::size_t>(axis)] - half_pitch)) / spread;
    const double a_hi = (mean(axis) - (tag[static_cast<std::size_t>(axis)] + half_pitch)) / spread;
    const double mass = BoxMass(a_lo, a_hi);  // Z(μ)
    if (!(mass > 1e-300)) continue;           // (not after the gate; no NaN either way)
    const double pdf_lo = NormalPdf(a_lo), pdf_hi = NormalPdf(a_hi);
    const double slope = (pdf_lo - pdf_hi) / (spread * mass);  // ∂ln Z/∂μ
    // ∂²ln Z/∂μ² ∈ (−1/s², 0]: the box convolved with a Gaussian is log-concave; the clamp keeps
    // the covariance positive definite against rounding.
    const double curvature = std::clamp((a_hi * pdf_hi - a_lo * pdf_lo) / (spread * spread * mass) - slope * slope,
                                        -(1.0 - 1e-9) / prior_variance, 0.0);
    const Eigen::Vector3d column = estimate_.covariance.col(axis);
    const Eigen::Vector3d dx = column * slope;
    estimate_.pose.x_m += dx[0];
    estimate_.pose.y_m += dx[1];
    estimate_.pose.heading_rad = WrapAngle(estimate_.pose.heading_rad + dx[2]);
    estimate_.covariance += curvature * column * column.transpose();
    estimate_.covariance = 0.5 * (estimate_.covariance + estimate_.covariance.transpose()).eval();
  }
  return FixResult::kAccepted;
}

}  // namespace swarmcare::estimation
