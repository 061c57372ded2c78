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
    case msgs::SectorStatus::kTooClose: return perception::SectorStatus::kTooClose;
  }
  return perception::SectorStatus::kNoData;
}

bool HasData(msgs::SectorStatus s) {
  return s == msgs::SectorStatus::kObstacle || s == msgs::SectorStatus::kClear;
}

// Where a reading `range_m` along a beam from `origin` at `bearing_rad` lies (robot frame).
Vec2 PointAlong(Vec2 origin, double bearing_rad, double range_m) {
  return origin + range_m * Vec2{std::cos(bearing_rad), std::sin(bearing_rad)};
}

// The bearing of fine sector i's centre (robot frame).
double SectorCentreRad(const msgs::ObstacleScan& scan, std::size_t i) {
  return scan.first_sector_start_rad + (static_cast<double>(i) + 0.5) * scan.sector_width_rad;
}

}  // namespace

ObstacleInputs::ObstacleInputs(const fusion::SectorFusionSettings& settings, std::optional<ObstacleMemoryUse> memory,
                               std::optional<NearObjectRule> near_objects)
    : fusion_(settings), layout_(settings.proximity_layout), memory_use_(memory), near_objects_(near_objects) {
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
  // A scan without data in either front sector: a wall or a table nearer than the camera ranges
  // fills its view, or the camera has failed, or the frame was rejected. It goes to the fusion
  // once the last scan with front data is too old (kinect_max_age_s), so one bad frame among good
  // ones changes nothing; the fusion counts such a sector covered only while its beam has an echo
  // inside the camera's blind zone (SectorFusionSettings::kinect_min_range_m), and without the
  // echo the robot stops, as for a dead camera. Until 2026-12-15 such a scan was dropped, so a
  // robot that had braked 0.3-0.5 m in front of a wall stood in a protective stop for good
  // (h_family seed 28: 85 s of its 120). Nothing else is taken from it: the scan's age
  // (ScanFresh, the status), the fine sectors and the memory stay those of the last scan with
  // front data.
  if (!HasData(s.eq8_status[1]) && !HasData(s.eq8_status[2])) {
    kinect_without_front_data_ = result;
    return;
  }
  kinect_ = result;
  kinect_without_front_data_.reset();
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
  scan_ = s;
  scan_stamp_ns_ = s.stamp_ns;
}

FusedObstacles ObstacleInputs::Fuse(std::int64_t now_ns, double forward_speed_mps,
                                    double yaw_rate_radps) {
  perception::EgoMotion ego;
  ego.forward_speed_mps = forward_speed_mps;
  ego.yaw_rate_radps = yaw_rate_radps;
  ego.valid = std::isfinite(forward_speed_mps) && std::isfinite(yaw_rate_radps);
  const bool scan_fresh = ScanFresh(now_ns, fusion_.settings().kinect_max_age_s);  // the last with front data
  const bool dark = kinect_without_front_data_ && !scan_fresh;
  const perception::PerceptionResult* camera =
      dark ? &*kinect_without_front_data_ : kinect_ ? &*kinect_ : nullptr;
  const fusion::FusedRanges fused =
      fusion_.Fuse(static_cast<double>(now_ns) * 1e-9, proximity_, camera, ego);
  last_fused_ = fused;
  RecordSideEchoes();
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
  if (near_objects_ && scan_fresh) {
    // Something nearer than the camera ranges, in the path (NearObjectRule): touching, on its side.
    const NearObjectRule& rule = *near_objects_;
    for (std::size_t i = 0; i < scan_.status.size(); ++i) {
      if (scan_.status[i] != msgs::SectorStatus::kTooClose) continue;
      const Vec2 p = PointAlong({rule.camera_x_m, 0.0}, SectorCentreRad(scan_, i), rule.probe_m);
      if (!(p.x > 0.0) || !(std::abs(p.y) < rule.path_half_width_m)) continue;
      const std::size_t side = p.y >= 0.0 ? 2 : 1;  // front-left, front-right
      if (fused[side].valid && rule.touching_m < out.distance_m[side]) {
        out.distance_m[side] = rule.touching_m;
        out.too_close[side] = true;
      }
    }
  }
  // Front sectors seen by the Kinect, or too close for it and seen by their proximity sensor.
  out.kinect_fresh = fused[1].kinect_covered && fused[2].kinect_covered;
  out.front_dark = out.kinect_fresh && dark;
  // (all_valid: every beam reading is fresh. ScanFresh: the last scan with front data is recent.)
  if (out.all_valid && !out.kinect_fresh && scan_fresh) {
    auto blind_or_covered = [&](std::size_t i) { return fused[i].kinect_covered || fused[i].kinect_blind; };
    out.front_blind = blind_or_covered(1) && blind_or_covered(2);
  }
  return out;
}

void ObstacleInputs::RecordSideEchoes() {
  for (std::size_t k = 0; k < 2; ++k) {
    const fusion::FusedRange& sector = last_fused_[k == 0 ? 0 : 3];
    std::vector<SideEcho>& echoes = side_echoes_[k];
    if (!sector.valid || sector.source != fusion::RangeSource::kProximity || !std::isfinite(sector.range_m)) {
      echoes.clear();  // no echo: a new one starts a new window
      continue;
    }
    if (!echoes.empty() && echoes.back().stamp_s >= sector.stamp_s) continue;  // the same sample again
    const bool rates = std::isfinite(sector.approach_rate_raw_mps) && std::isfinite(sector.approach_rate_compensated_mps);
    echoes.push_back({sector.stamp_s, sector.range_m,
                      rates ? sector.approach_rate_raw_mps - sector.approach_rate_compensated_mps : 0.0});
    while (echoes.size() > 1 && sector.stamp_s - echoes[1].stamp_s >= kSideWindowS) echoes.erase(echoes.begin());
  }
}

double ObstacleInputs::SideWindowRate(std::size_t side) const {
  const std::vector<SideEcho>& echoes = side_echoes_[side == 0 ? 0 : 1];
  if (echoes.size() < 2) return std::nan("");
  const double span_s = echoes.back().stamp_s - echoes.front().stamp_s;
  if (span_s < kSideMinWindowS) return std::nan("");
  // The least-squares slope of range over time (negative when closing), less the mean ego part.
  const double n = static_cast<double>(echoes.size());
  double mean_t = 0.0, mean_r = 0.0, ego = 0.0;
  for (const SideEcho& e : echoes) {
    mean_t += e.stamp_s - echoes.front().stamp_s;
    mean_r += e.range_m;
    ego += e.ego_rate_mps;
  }
  mean_t /= n;
  mean_r /= n;
  double stt = 0.0, str = 0.0;
  for (const SideEcho& e : echoes) {
    const double dt = e.stamp_s - echoes.front().stamp_s - mean_t;
    stt += dt * dt;
    str += dt * (e.range_m - mean_r);
  }
  return str / stt - ego / n;
}

namespace {

bool OnKnownBody(const ObstacleInputs::MovingObstacleTest& test, Vec2 point) {
  for (const auto& body : test.known_bodies)
    if (body && Norm(point - body->centre_m) <= body->radius_m) return true;
  return false;
}

}  // namespace

msgs::StopCause ObstacleInputs::MovingObstacleCause(std::int64_t now_ns, double max_age_s,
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
    const double threshold = -(2.0 * test.speed_mps + sweep);
    if (sector.range_m < test.known_body_distance_m) {
      if (sector.approach_rate_compensated_mps < threshold) return msgs::StopCause::kSideBeam;
      continue;
    }
    // Beyond the rehabilitee's distance (a passer-by's band): not on a body the robot tracks, and
    // an approach over the last 0.2 s of echoes. The beam's own rate, a 20 ms low-pass
    // derivative, keeps σ ≈ 0.6 m/s of its 3 % range noise at 0.45 m and would fire on any wall
    // or table beside the robot (setup d: the right beam at 0.44-0.47 m read -0.5 to -1.5 m/s
    // every 50-100 ms along the low table); over 0.2 s σ ≈ 0.1 m/s.
    const ProximityMount& mount = layout_[i];
    if (OnKnownBody(test, PointAlong({mount.x_m, mount.y_m}, mount.heading_rad, sector.range_m))) continue;
    // Turning, the beam sweeps along a surface, and seen obliquely (incidence φ) its range changes
    // by r·tan φ·ω, beyond the sweep allowed above once φ > 45° (setup d, the follower turning at
    // 1.2 rad/s: -1.48 m/s at 0.497 m off the low table): twice it covers up to 63°.
    const double window_rate = SideWindowRate(i);
    if (std::isfinite(window_rate) && window_rate < threshold - sweep) return msgs::StopCause::kSideBeam;
  }
  if (!ScanFresh(now_ns, max_age_s)) return msgs::StopCause::kNone;
  auto moving_close = [&](msgs::SectorStatus status, double range, double rate, double from_edge, Vec2 point) {
    if (status != msgs::SectorStatus::kObstacle || !std::isfinite(rate) || range - from_edge >= test.distance_m)
      return false;
    if (range - from_edge >= test.known_body_distance_m && OnKnownBody(test, point)) return false;
    const double own_turning = std::abs(test.yaw_rate_radps) * range;
    return rate < -(test.speed_mps + test.ego_motion_share * own_turning);
  };
  for (std::size_t i = 1; i <= 2; ++i) {  // sensor sectors start at the front corners: ranges from the edge
    const ProximityMount& mount = layout_[i];
    if (moving_close(scan_.eq8_status[i], scan_.eq8_range_m[i], scan_.eq8_approach_rate_compensated_mps[i], 0.0,
                     PointAlong({mount.x_m, mount.y_m}, mount.heading_rad, scan_.eq8_range_m[i])))
      return msgs::StopCause::kFrontSector;
  }
  for (std::size_t s = 0; s < scan_.range_m.size(); ++s)  // fine sectors start at the camera
    if (moving_close(scan_.status[s], scan_.range_m[s], scan_.approach_rate_compensated_mps[s], test.body_radius_m,
                     PointAlong({test.camera_x_m, 0.0}, SectorCentreRad(scan_, s), scan_.range_m[s])))
      return msgs::StopCause::kKinectSector;
  return msgs::StopCause::kNone;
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
