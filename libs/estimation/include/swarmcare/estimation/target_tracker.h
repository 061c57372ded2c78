// A constant-velocity Kalman filter on a target's planar position (the person's RFID tag as the
// leader reads it): state [x, y, vx, vy], white-acceleration process noise (a walking person
// changes speed and direction smoothly), position fixes with isotropic noise. Gives the leader a
// smoothed position, a speed and a heading for the following law's feed-forward (E11) — raw
// differences of 5 cm-noise fixes at 10 Hz would give ±0.7 m/s of velocity noise. Fixes beyond
// the 99.9 % χ²(2) gate are rejected; many in a row restart the track.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>

#include "swarmcare/common/types.h"

namespace swarmcare::estimation {

struct TargetTrackerParams {
  double acceleration_std_mps2 = 0.5;  // walking: gentle speed and direction changes
  double fix_std_dev_m = 0.05;
  double outlier_gate_chi2 = 13.8;
  int restart_after_rejections = 5;
  int recent_fixes = 3;  // RecentFixMean's window (≥ 1)
};

struct TargetState {
  Vec2 position_m;
  Vec2 velocity_mps;
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
  bool initialised = false;
  double speed_mps() const { return Norm(velocity_mps); }
};

class TargetTracker {
 public:
  explicit TargetTracker(const TargetTrackerParams& params);

  // A fix at time stamp_s (monotonic; older or equal stamps are ignored and return false).
  // Returns false when the fix was rejected.
  bool Update(double stamp_s, Vec2 fix_m, double std_dev_m);

  // The state predicted to stamp_s (≥ the last fix), without changing the filter.
  TargetState PredictedAt(double stamp_s) const;

  // Where she is should she have stopped: the mean of the last recent_fixes accepted fixes of this
  // track (fewer just after a (re)start; none before the first). The track itself, a
  // constant-velocity model with gentle accelerations, runs on after she stops dead: 0.5 s after
  // a stop from 0.5 m/s it puts her 5 cm on (noise-free fixes, tests/estimation). Walking
  // on, the mean lags her by (recent_fixes − 1)/2 fix periods (5 cm at 0.5 m/s and 10 Hz); its
  // noise is σ/√recent_fixes.
  std::optional<Vec2> RecentFixMean() const;

  const TargetState& state() const { return state_; }
  double last_fix_stamp_s() const { return last_stamp_s_; }
  std::uint64_t rejected_fixes() const { return rejected_; }
  // How often the track restarted at a fix after restart_after_rejections rejections in a row.
  std::uint64_t restarts() const { return restarts_; }

 private:
  void Remember(Vec2 fix);

  TargetTrackerParams params_;
  TargetState state_;
  double last_stamp_s_ = 0.0;
  std::uint64_t rejected_ = 0;
  std::uint64_t restarts_ = 0;
  int consecutive_rejections_ = 0;
  std::deque<Vec2> recent_;  // the last accepted fixes, oldest first
};

}  // namespace swarmcare::estimation
