// The robot's "RFID-derived pose": an extended Kalman filter on [x, y, φ] (world frame).
//
// Predict with wheel odometry: the wheel-angle increments Δθ_r, Δθ_l since the last encoder
// sample give the travelled arc Δs = R(Δθ_r + Δθ_l)/2 and turn Δφ = R(Δθ_r − Δθ_l)/(2L) (eq 3
// integrated); the pose advances along the arc (midpoint heading). Process noise grows with the
// wheel travel (slip, wheel-radius error): σ_wheel = k_slip·|R·Δθ_w| per wheel, propagated through
// the Jacobian of the arc model, plus a small floor so the covariance never collapses.
// Update with an RFID position fix z = [x, y] of the robot's reader antenna, the floor tag nearest
// to the reader's position plus Gaussian jitter σ_fix (as the fix reports it; libs/world sensors.h):
//   - grid model kCell: per axis the exact likelihood of reading tag z, P(z | x) = Φ((x − z + p/2)/σ_fix) − Φ((x − z − p/2)/σ_fix), a box of one pitch with
//     soft edges, applied by moment matching (assumed-density filtering): the prior's marginal
//     N(μ, s²) on that axis becomes the exact mean and variance of prior × likelihood,
//     μ' = μ + s²·∂ln Z/∂μ, s'² = s² + s⁴·∂²ln Z/∂μ² with Z = ∫ N(x; μ, s²) P(z | x) dx, and the
//     other states follow through their covariance with that axis. Inside a cell a fix says
//     little; the fix that changes as the robot crosses a cell edge places it to within σ_fix.
//   - kInflatedGaussian: z as a Gaussian measurement of the position with σ_fix² plus
//     2·pitch²/12 per axis (the quantisation's variance, counted twice because its errors repeat
//     from fix to fix). The default: the families measured it with fewer contacts (README
//     "Localisation"), though kCell's poses are 2-3 times more accurate.
// Fixes whose (Mahalanobis) distance from the prediction exceeds the 99.9 % χ²(2) gate (13.8) are
// rejected as outliers and counted (kCell: the distance to the tag's cell, per axis normalised by
// √(s² + σ_fix²)); a filter that has rejected many in a row re-initialises on the next fix
// (kidnapped robot, wrong initial pose). Before the first fix the filter is not initialised.
// Heading is observed only through motion between fixes; its variance is part of the output.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "swarmcare/common/types.h"

namespace swarmcare::estimation {

enum class FixModel { kCell, kInflatedGaussian };

struct PoseFilterParams {
  double wheel_radius_m = 0.05;
  double half_track_m = 0.14;
  double slip_fraction = 0.02;          // σ of each wheel's travel per sample, as a fraction of it
  double fix_std_dev_m = 0.05;          // RFID fix noise (1σ, per axis)
  double tag_pitch_m = 0.0;             // floor-tag grid pitch (0: not quantised, Gaussian fixes)
  FixModel fix_model = FixModel::kInflatedGaussian;  // with a pitch > 0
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
  FixResult UpdateGaussianFix(double x_m, double y_m, double variance);
  FixResult UpdateCellFix(double x_m, double y_m, double jitter_m);

  std::optional<double> last_right_rad_, last_left_rad_;
  std::uint64_t rejected_fixes_ = 0;
  int consecutive_rejections_ = 0;
};

}  // namespace swarmcare::estimation
