#include "swarmcare/robot_node/obstacle_inputs.h"

#include <cmath>
#include <limits>

namespace swarmcare::robot_node {

namespace {

constexpr double kNothing = std::numeric_limits<double>::infinity();

perception::SectorStatus ToPerception(msgs::SectorStatus s) {
  switch (s) {
    case msgs::SectorStatus::kObstacle: return perception::SectorStatus::kObstacle;
    case msgs::SectorStatus::kClear: return perception::SectorStatus::kClear;
    case msgs::SectorStatus::kNoData: return perception::SectorStatus::kNoData;
    case msgs::SectorStatus::kOutsideFieldOfView: return perception::SectorStatus::kOutsideFieldOfView;
  }
  return perception::SectorStatus::kNoData;
}

bool HasData(msgs::SectorStatus s) {
  return s == msgs::SectorStatus::kObstacle || s == msgs::SectorStatus::kClear;
}

// The bearing of fine sector i's centre (robot frame).
double SectorCentreRad(const msgs::ObstacleScan& scan, std::size_t i) {
  return scan.first_sector_start_rad + (static_cast<double>(i) + 0.5) * scan.sector_width_rad;
}

}  // namespace

ObstacleInputs::ObstacleInputs(const fusion::SectorFusionSettings& settings, std::optional<ObstacleMemoryUse> memory)
    : fusion_(settings), layout_(settings.proximity_layout), memory_use_(memory) {
  if (memory_use_) memory_.emplace(memory_use_->memory);
}

void ObstacleInputs::AdvanceBy(double distance_m, double turn_rad) {
  if (memory_) memory_->AdvanceBy(distance_m, turn_rad);
}

void ObstacleInputs::OnProximity(const msgs::ProximityRanges& r) {
  const double stamp_s = static_cast<double>(r.stamp_ns) * 1e-9;
  for (std::size_t i = 0; i < 4; ++i) proximity_[i] = {r.valid[i] ? r.range_m[i] : kNothing, true, stamp_s};
}

void ObstacleInputs::OnScan(const msgs::ObstacleScan& s, std::optional<Vec2> exclude_m, double exclude_radius_m) {
  if (!HasData(s.eq8_status[1]) && !HasData(s.eq8_status[2])) return;
  // (The sizes of range_m, status and the rates are equal: the node's CheckSample drops a scan
  // whose are not. A sector fan wider than a half turn is not a camera's: not remembered.)
  const double fan_rad = s.sector_width_rad * static_cast<double>(s.range_m.size());
  if (memory_ && s.sector_width_rad > 0.0 && fan_rad <= std::numbers::pi) {
    const double stamp_s = static_cast<double>(s.stamp_ns) * 1e-9;
    std::vector<fusion::FineSectorView> views(s.range_m.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
      views[i].centre_bearing_rad = SectorCentreRad(s, i);
      views[i].half_width_rad = 0.5 * s.sector_width_rad;
      views[i].obstacle = s.status[i] == msgs::SectorStatus::kObstacle;
      views[i].has_data = HasData(s.status[i]);
      views[i].range_m = s.range_m[i];
      views[i].compensated_rate_mps = s.approach_rate_compensated_mps[i];
    }
    memory_->Expire(stamp_s);
    memory_->Observe(stamp_s, memory_use_->kinect_origin_x_m, views, exclude_m, exclude_radius_m);
  }
  perception::PerceptionResult result;
  result.stamp_s = static_cast<double>(s.stamp_ns) * 1e-9;
  for (std::size_t i = 0; i < 4; ++i) {
    perception::SectorReading& sector = result.proximity_sectors[i];
    sector.status = ToPerception(s.eq8_status[i]);
    sector.range_m = sector.status == perception::SectorStatus::kObstacle ? s.eq8_range_m[i]
                                                                          : std::nan("");
    sector.approach_rate_raw_mps = s.eq8_approach_rate_raw_mps[i];
    sector.rate_valid = std::isfinite(sector.approach_rate_raw_mps);
    sector.approach_rate_compensated_mps = s.eq8_approach_rate_compensated_mps[i];
    sector.compensated_rate_valid = std::isfinite(sector.approach_rate_compensated_mps);
  }
  kinect_ = result;
  scan_ = s;
  scan_stamp_ns_ = s.stamp_ns;
}

FusedObstacles ObstacleInputs::Fuse(std::int64_t now_ns, double forward_speed_mps,
                                    double yaw_rate_radps) {
  perception::EgoMotion ego;
  ego.forward_speed_mps = forward_speed_mps;
  ego.yaw_rate_radps = yaw_rate_radps;
  ego.valid = std::isfinite(forward_speed_mps) && std::isfinite(yaw_rate_radps);
  const fusion::FusedRanges fused =
      fusion_.Fuse(static_cast<double>(now_ns) * 1e-9, proximity_, kinect_ ? &*kinect_ : nullptr, ego);
  last_fused_ = fused;
  FusedObstacles out;
  out.all_valid = true;
  for (std::size_t i = 0; i < 4; ++i) {
    out.all_valid = out.all_valid && fused[i].valid;
    out.distance_m[i] = fused[i].valid ? fused[i].range_m : 0.0;  // invalid: treated as touching
  }
  out.approach_rate_mps = {fused[1].approach_rate_mps, fused[2].approach_rate_mps};
  if (memory_) {
    // What the Kinect saw and no longer sees counts like what a sensor sees now (obstacle_memory.h).
    memory_->Expire(static_cast<double>(now_ns) * 1e-9);
    for (std::size_t i = 0; i < 4; ++i) {
      const double remembered = memory_->NearestForSensor(layout_[i], memory_use_->wedge_half_angle_rad,
                                                          memory_use_->path_half_width_m);
      if (fused[i].valid && remembered < out.distance_m[i]) {
        out.distance_m[i] = remembered;
        out.remembered[i] = true;
      }
    }
  }
  // Front sectors seen by the Kinect, or too close for it and seen by their proximity sensor.
  out.kinect_fresh = fused[1].kinect_covered && fused[2].kinect_covered;
  // (all_valid: every beam reading is fresh. The scan has data in a front sector: OnScan.)
  if (out.all_valid && !out.kinect_fresh && ScanFresh(now_ns, fusion_.settings().kinect_max_age_s)) {
    auto blind_or_covered = [&](std::size_t i) { return fused[i].kinect_covered || fused[i].kinect_blind; };
    out.front_blind = blind_or_covered(1) && blind_or_covered(2);
  }
  return out;
}

bool ObstacleInputs::MovingObstacleWithin(std::int64_t now_ns, double max_age_s,
                                          const MovingObstacleTest& test) const {
  // What only the side sensors see (sectors 0 and 3, outside the camera's view): someone walking in
  // from the side. Ranges from the sensor on the body's edge. A side sensor sweeps along whatever
  // it sees as the robot turns, and its compensated rate is noisier than the camera's: it must see
  // an approach twice as fast, plus the sweep. (Fuse() ran this step: the fused ranges are fresh
  // or not valid.)
  for (const std::size_t i : {std::size_t{0}, std::size_t{3}}) {
    const fusion::FusedRange& sector = last_fused_[i];
    if (!sector.valid || !sector.rate_valid || sector.source != fusion::RangeSource::kProximity ||
        !std::isfinite(sector.approach_rate_compensated_mps) || sector.range_m >= test.distance_m)
      continue;
    const double sweep = std::abs(test.yaw_rate_radps) * (sector.range_m + test.body_radius_m);
    if (sector.approach_rate_compensated_mps < -(2.0 * test.speed_mps + sweep)) return true;
  }
  if (!ScanFresh(now_ns, max_age_s)) return false;
  auto moving_close = [&](msgs::SectorStatus status, double range, double rate, double from_edge) {
    if (status != msgs::SectorStatus::kObstacle || !std::isfinite(rate) || range - from_edge >= test.distance_m)
      return false;
    const double own_turning = std::abs(test.yaw_rate_radps) * range;
    return rate < -(test.speed_mps + test.ego_motion_share * own_turning);
  };
  for (std::size_t i = 1; i <= 2; ++i)  // sensor sectors start at the front corners: ranges from the edge
    if (moving_close(scan_.eq8_status[i], scan_.eq8_range_m[i],
                     scan_.eq8_approach_rate_compensated_mps[i], 0.0))
      return true;
  for (std::size_t s = 0; s < scan_.range_m.size(); ++s)  // fine sectors start at the camera
    if (moving_close(scan_.status[s], scan_.range_m[s], scan_.approach_rate_compensated_mps[s],
                     test.body_radius_m))
      return true;
  return false;
}

namespace {

// Calls fn(point) for every fine sector that sees an obstacle from 0 to ahead_m ahead; the point
// is in the robot frame (x ahead, y left). Fine-sector ranges are from the camera's floor
// projection, which sits on the centre line.
template <class Fn>
void ForEachObstacleAhead(const msgs::ObstacleScan& scan, double ahead_m, Fn fn) {
  for (std::size_t s = 0; s < scan.range_m.size(); ++s) {
    if (scan.status[s] != msgs::SectorStatus::kObstacle) continue;
    const double angle = SectorCentreRad(scan, s);
    const Vec2 point{scan.range_m[s] * std::cos(angle), scan.range_m[s] * std::sin(angle)};
    if (point.x >= 0.0 && point.x <= ahead_m) fn(point);
  }
}

}  // namespace

bool ObstacleInputs::ScanFresh(std::int64_t now_ns, double max_age_s) const {
  return scan_stamp_ns_ >= 0 && static_cast<double>(now_ns - scan_stamp_ns_) * 1e-9 <= max_age_s;
}

double ObstacleInputs::LateralClearance(std::int64_t now_ns, double max_age_s, bool left,
                                        double ahead_m) const {
  double clearance = std::numeric_limits<double>::infinity();
  if (!ScanFresh(now_ns, max_age_s)) return clearance;
  ForEachObstacleAhead(scan_, ahead_m, [&](Vec2 point) {
    if ((point.y > 0.0) == left) clearance = std::min(clearance, std::abs(point.y));
  });
  return clearance;
}

double ObstacleInputs::PassageWidth(std::int64_t now_ns, double max_age_s, double ahead_m,
                                    std::optional<Vec2> ignore_at, double ignore_radius_m) const {
  const double open_side_m = 0.5 * msgs::kOpenPassageWidthM;
  double left_m = open_side_m, right_m = open_side_m;
  if (!ScanFresh(now_ns, max_age_s)) return left_m + right_m;
  ForEachObstacleAhead(scan_, ahead_m, [&](Vec2 point) {
    if (ignore_at && std::hypot(point.x - ignore_at->x, point.y - ignore_at->y) < ignore_radius_m) return;
    double& side_m = point.y > 0.0 ? left_m : right_m;
    side_m = std::min(side_m, std::abs(point.y));
  });
  return left_m + right_m;
}

}  // namespace swarmcare::robot_node
