// The robot's "RFID-derived pose": an extended Kalman filter on [x, y, φ] (world frame).
//
// Predict with wheel odometry: the wheel-angle increments Δθ_r, Δθ_l since the last encoder
// sample give the travelled arc Δs = R(Δθ_r + Δθ_l)/2 and turn Δφ = R(Δθ_r − Δθ_l)/(2L) (eq 3
// integrated); the pose advances along the arc (midpoint heading). Process noise grows with the
// wheel travel (slip, wheel-radius error): σ_wheel = k_slip·|R·Δθ_w| per wheel, propagated through
// the Jacobian of the arc model, plus a small floor so the covariance never collapses.
// Update with an RFID position fix z = [x, y] of the robot's reader antenna (quantised to the floor
// tag grid, noisy): measurement noise σ_fix² I (the reader's jitter, as the fix reports it) plus the
// tag quantisation, 2·pitch²/12 per axis (its errors are correlated from fix to fix). Fixes
// whose Mahalanobis distance exceeds the 99.9 % χ²(2) gate (13.8) are rejected as outliers and
// counted; a filter that has rejected many in a row re-initialises on the next fix (kidnapped
// robot, wrong initial pose). Before the first fix the filter is not initialised and says so.
// Heading is observed only through motion between fixes; its variance is part of the output.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "swarmcare/common/types.h"

namespace swarmcare::estimation {

struct PoseFilterParams {
  double wheel_radius_m = 0.05;
  double half_track_m = 0.14;
  double slip_fraction = 0.02;          // σ of wheel travel per metre travelled
  double fix_std_dev_m = 0.05;          // RFID fix noise (1σ, per axis)
  double tag_pitch_m = 0.0;             // floor-tag grid pitch (0: not quantised)
  double initial_heading_std_rad = 3.2; // heading unknown at the first fix (≈ uniform)
  double outlier_gate_chi2 = 13.8;      // 99.9 % of χ²(2)
  int reinitialise_after_rejections = 10;
};

struct PoseEstimate {
  Pose2D pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  bool initialised = false;
};

enum class FixResult { kAccepted, kInitialised, kRejectedOutlier };

class PoseFilter {
 public:
  explicit PoseFilter(const PoseFilterParams& params);

  // Starts from a known pose (e.g. the configured start), with the given 1σ uncertainties.
  void Initialise(const Pose2D& pose, double position_std_m, double heading_std_rad);

  // Odometry from cumulative wheel angles (rad). The first call only stores the angles.
  void PredictWheelAngles(double right_angle_rad, double left_angle_rad);

  // RFID fix of the robot's own position. std_dev_m: the fix's own 1σ (≤ 0: use the default).
  FixResult UpdateFix(double x_m, double y_m, double std_dev_m);

  const PoseEstimate& estimate() const { return estimate_; }
  std::uint64_t rejected_fixes() const { return rejected_fixes_; }

 private:
  PoseFilterParams params_;
  PoseEstimate estimate_;
  std::optional<double> last_right_rad_, last_left_rad_;
  std::uint64_t rejected_fixes_ = 0;
  int consecutive_rejections_ = 0;
};

}  // namespace swarmcare::estimation
