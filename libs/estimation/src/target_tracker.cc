#include "swarmcare/estimation/target_tracker.h"

#include <Eigen/Dense>
#include <algorithm>

namespace swarmcare::estimation {

namespace {

Eigen::Matrix4d Transition(double dt) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = dt;
  F(1, 3) = dt;
  return F;
}

// Discrete white-noise acceleration model.
Eigen::Matrix4d ProcessNoise(double dt, double accel_std) {
  const double q = accel_std * accel_std;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = dt4 / 4.0 * q;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = dt3 / 2.0 * q;
  Q(2, 2) = Q(3, 3) = dt2 * q;
  return Q;
}

}  // namespace

TargetTracker::TargetTracker(const TargetTrackerParams& params) : params_(params) {}

TargetState TargetTracker::PredictedAt(double stamp_s) const {
  TargetState s = state_;
  if (!s.initialised) return s;
  const double dt = std::max(0.0, stamp_s - last_stamp_s_);
  const Eigen::Matrix4d F = Transition(dt);
  s.position_m = s.position_m + dt * s.velocity_mps;
  s.covariance = F * s.covariance * F.transpose() + ProcessNoise(dt, params_.acceleration_std_mps2);
  return s;
}

bool TargetTracker::Update(double stamp_s, Vec2 fix, double std_dev_m) {
  const double sigma = std_dev_m > 0.0 ? std_dev_m : params_.fix_std_dev_m;
  if (state_.initialised && !(stamp_s > last_stamp_s_)) return false;
  if (!state_.initialised || consecutive_rejections_ >= params_.restart_after_rejections) {
    if (state_.initialised) ++restarts_;
    state_ = {};
    state_.position_m = fix;
    state_.covariance = Eigen::Vector4d(sigma * sigma, sigma * sigma, 1.0, 1.0).asDiagonal();
    state_.initialised = true;
    last_stamp_s_ = stamp_s;
    consecutive_rejections_ = 0;
    recent_.clear();
    Remember(fix);
    return true;
  }
  TargetState predicted = PredictedAt(stamp_s);
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  const Eigen::Vector2d innovation(fix.x - predicted.position_m.x, fix.y - predicted.position_m.y);
  const Eigen::Matrix2d S =
      H * predicted.covariance * H.transpose() + sigma * sigma * Eigen::Matrix2d::Identity();
  if (!(innovation.dot(S.ldlt().solve(innovation)) <= params_.outlier_gate_chi2)) {
    ++rejected_;
    ++consecutive_rejections_;
    return false;
  }
  consecutive_rejections_ = 0;
  const Eigen::Matrix<double, 4, 2> K = predicted.covariance * H.transpose() * S.inverse();
  const Eigen::Vector4d dx = K * innovation;
  predicted.position_m = {predicted.position_m.x + dx[0], predicted.position_m.y + dx[1]};
  predicted.velocity_mps = {predicted.velocity_mps.x + dx[2], predicted.velocity_mps.y + dx[3]};
  const Eigen::Matrix4d I_KH = Eigen::Matrix4d::Identity() - K * H;
  predicted.covariance = I_KH * predicted.covariance * I_KH.transpose() +
                         sigma * sigma * K * K.transpose();
  state_ = predicted;
  last_stamp_s_ = stamp_s;
  Remember(fix);
  return true;
}

void TargetTracker::Remember(Vec2 fix) {
  recent_.push_back(fix);
  while (recent_.size() > static_cast<std::size_t>(std::max(params_.recent_fixes, 1))) recent_.pop_front();
}

std::optional<Vec2> TargetTracker::RecentFixMean() const {
  if (recent_.empty()) return std::nullopt;
  Vec2 sum{0.0, 0.0};
  for (const Vec2 fix : recent_) sum = sum + fix;
  return (1.0 / static_cast<double>(recent_.size())) * sum;
}

}  // namespace swarmcare::estimation
