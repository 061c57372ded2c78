#include "swarmcare/estimation/pose_filter.h"

#include <Eigen/Dense>
#include <cmath>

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
  // Counting the grid term twice keeps the filter from averaging it away as if it were white.
  constexpr double kCorrelatedQuantisation = 2.0;
  const double variance =
      sigma * sigma + kCorrelatedQuantisation * params_.tag_pitch_m * params_.tag_pitch_m / 12.0;
  if (!estimate_.initialised || consecutive_rejections_ >= params_.reinitialise_after_rejections) {
    const double heading = estimate_.initialised ? estimate_.pose.heading_rad : 0.0;
    Initialise({x_m, y_m, heading}, std::sqrt(variance), params_.initial_heading_std_rad);
    return FixResult::kInitialised;
  }
  Eigen::Matrix<double, 2, 3> H = Eigen::Matrix<double, 2, 3>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Vector2d innovation(x_m - estimate_.pose.x_m, y_m - estimate_.pose.y_m);
  const Eigen::Matrix2d S =
      H * estimate_.covariance * H.transpose() + variance * Eigen::Matrix2d::Identity();
  const double mahalanobis_sq = innovation.dot(S.ldlt().solve(innovation));
  if (!(mahalanobis_sq <= params_.outlier_gate_chi2)) {
    ++rejected_fixes_;
    ++consecutive_rejections_;
    return FixResult::kRejectedOutlier;
  }
  consecutive_rejections_ = 0;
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

}  // namespace swarmcare::estimation
