#include "swarmcare/robot_node/obstacle_inputs.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::robot_node {

namespace {
constexpr double kNothing = std::numeric_limits<double>::infinity();

bool Fresh(std::int64_t stamp_ns, std::int64_t now_ns, double max_age_s) {
  return stamp_ns >= 0 && static_cast<double>(now_ns - stamp_ns) * 1e-9 <= max_age_s;
}
}  // namespace

ObstacleInputs::ObstacleInputs(double tau_s, double clip_mps) : tau_s_(tau_s), clip_mps_(clip_mps) {}

void ObstacleInputs::OnProximity(const msgs::ProximityRanges& r) {
  if (proximity_stamp_ns_ >= 0) {
    const double dt = static_cast<double>(r.stamp_ns - proximity_stamp_ns_) * 1e-9;
    for (int k = 0; k < 2; ++k) {
      const int i = k + 1;
      if (dt > 0.0 && dt < 0.5 && r.valid[i] && proximity_.valid[i]) {
        const double raw = std::clamp((r.range_m[i] - proximity_.range_m[i]) / dt, -clip_mps_, clip_mps_);
        const double alpha = tau_s_ > 0.0 ? dt / (tau_s_ + dt) : 1.0;
        proximity_rate_mps_[k] = proximity_rate_valid_[k]
                                     ? proximity_rate_mps_[k] + alpha * (raw - proximity_rate_mps_[k])
                                     : raw;
        proximity_rate_valid_[k] = true;
      } else {
        proximity_rate_mps_[k] = 0.0;
        proximity_rate_valid_[k] = false;
      }
    }
  }
  proximity_ = r;
  proximity_stamp_ns_ = r.stamp_ns;
}

void ObstacleInputs::OnScan(const msgs::ObstacleScan& s) {
  // A scan whose front sectors have no valid data (a rejected or blank frame) is not Kinect
  // obstacle data: it does not refresh the Kinect's age, so a camera that only delivers such
  // frames ends in the protective stop like a dead one.
  auto has_data = [](msgs::SectorStatus st) {
    return st == msgs::SectorStatus::kObstacle || st == msgs::SectorStatus::kClear;
  };
  if (!has_data(s.eq8_status[1]) && !has_data(s.eq8_status[2])) return;
  scan_ = s;
  scan_stamp_ns_ = s.stamp_ns;
}

FusedObstacles ObstacleInputs::Fuse(std::int64_t now_ns, double max_age_s) const {
  FusedObstacles f;
  f.proximity_fresh = Fresh(proximity_stamp_ns_, now_ns, max_age_s);
  f.kinect_fresh = Fresh(scan_stamp_ns_, now_ns, max_age_s);
  for (int i = 0; i < 4; ++i) {
    f.distance_m[i] = kNothing;
    if (f.proximity_fresh && proximity_.valid[i]) f.distance_m[i] = proximity_.range_m[i];
  }
  for (int k = 0; k < 2; ++k) {
    const int i = k + 1;
    f.approach_rate_mps[k] =
        f.proximity_fresh && proximity_rate_valid_[k] && proximity_.valid[i] ? proximity_rate_mps_[k] : 0.0;
    if (!f.kinect_fresh) continue;
    if (scan_.eq8_status[i] == msgs::SectorStatus::kObstacle &&
        scan_.eq8_range_m[i] < f.distance_m[i]) {
      f.distance_m[i] = scan_.eq8_range_m[i];
      const double rate = scan_.eq8_approach_rate_compensated_mps[i];
      f.approach_rate_mps[k] = std::isfinite(rate) ? std::clamp(rate, -clip_mps_, clip_mps_) : 0.0;
    }
  }
  return f;
}

bool ObstacleInputs::MovingObstacleWithin(std::int64_t now_ns, double max_age_s, double distance_m,
                                          double speed_mps, double body_radius_m) const {
  if (!Fresh(scan_stamp_ns_, now_ns, max_age_s)) return false;
  auto moving_close = [&](msgs::SectorStatus status, double range, double rate, double from_edge) {
    return status == msgs::SectorStatus::kObstacle && std::isfinite(rate) && rate < -speed_mps &&
           range - from_edge < distance_m;
  };
  for (int i = 1; i <= 2; ++i)  // sensor sectors start at the front corners: ranges from the edge
    if (moving_close(scan_.eq8_status[i], scan_.eq8_range_m[i],
                     scan_.eq8_approach_rate_compensated_mps[i], 0.0))
      return true;
  for (std::size_t s = 0; s < scan_.range_m.size(); ++s)  // fine sectors start at the camera
    if (moving_close(scan_.status[s], scan_.range_m[s], scan_.approach_rate_compensated_mps[s],
                     body_radius_m))
      return true;
  return false;
}

}  // namespace swarmcare::robot_node
