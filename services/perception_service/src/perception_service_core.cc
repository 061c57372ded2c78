#include "swarmcare/perception_service/perception_service_core.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarmcare/services/endpoint_options.h"

namespace swarmcare::perception_service {

namespace {

msgs::SectorStatus ToStatus(perception::SectorStatus s) {
  switch (s) {
    case perception::SectorStatus::kObstacle: return msgs::SectorStatus::kObstacle;
    case perception::SectorStatus::kClear: return msgs::SectorStatus::kClear;
    case perception::SectorStatus::kNoData: return msgs::SectorStatus::kNoData;
    case perception::SectorStatus::kOutsideFieldOfView: return msgs::SectorStatus::kOutsideFieldOfView;
    case perception::SectorStatus::kTooClose: return msgs::SectorStatus::kTooClose;
  }
  return msgs::SectorStatus::kNoData;
}

double OrNaN(bool valid, double v) { return valid ? v : std::numeric_limits<double>::quiet_NaN(); }

perception::EgoMotion EgoFrom(const msgs::WheelEncoders& e, const dynamics::BodyParams& body) {
  const dynamics::BodyVelocity v =
      dynamics::BodyVelocityFromWheels(e.right_wheel_speed_radps, e.left_wheel_speed_radps, body);
  perception::EgoMotion ego;
  ego.forward_speed_mps = v.speed_mps;
  ego.yaw_rate_radps = v.turn_rate_radps;
  ego.valid = std::isfinite(v.speed_mps) && std::isfinite(v.turn_rate_radps);
  return ego;
}

}  // namespace

msgs::ObstacleScan ToScan(const perception::PerceptionResult& r, const msgs::DepthFrame& frame,
                          const perception::PerceptionSettings& settings) {
  msgs::ObstacleScan s;
  s.team_id = frame.team_id;
  s.robot_id = frame.robot_id;
  s.stamp_ns = frame.stamp_ns;
  s.sim_tick = frame.sim_tick;
  s.max_range_m = settings.max_range_m;
  for (std::size_t i = 0; i < 4; ++i) {
    const perception::SectorReading& sector = r.proximity_sectors[i];
    s.eq8_status[i] = ToStatus(sector.status);
    s.eq8_range_m[i] = sector.status == perception::SectorStatus::kObstacle ? sector.range_m : 0.0;
    s.eq8_approach_rate_raw_mps[i] = OrNaN(sector.rate_valid, sector.approach_rate_raw_mps);
    s.eq8_approach_rate_compensated_mps[i] =
        OrNaN(sector.compensated_rate_valid, sector.approach_rate_compensated_mps);
  }
  const std::size_t n = r.fine_sectors.size();
  if (n > 0) {
    const auto& first = r.fine_sectors.front();
    s.sector_width_rad = 2.0 * first.half_angle_rad;
    s.first_sector_start_rad = first.centre_bearing_rad - first.half_angle_rad;
  }
  s.range_m.resize(n);
  s.approach_rate_raw_mps.resize(n);
  s.approach_rate_compensated_mps.resize(n);
  s.status.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const perception::SectorReading& sector = r.fine_sectors[i];
    s.status[i] = ToStatus(sector.status);
    s.range_m[i] = sector.status == perception::SectorStatus::kObstacle ? sector.range_m : 0.0;
    s.approach_rate_raw_mps[i] = OrNaN(sector.rate_valid, sector.approach_rate_raw_mps);
    s.approach_rate_compensated_mps[i] =
        OrNaN(sector.compensated_rate_valid, sector.approach_rate_compensated_mps);
  }
  return s;
}

PerceptionServiceCore::PerceptionServiceCore(transport::Bus& bus, const ServiceSettings& settings)
    : settings_(settings), processor_(settings.perception) {
  // Its robot's own partition: the teammates' frames and encoders never reach this process.
  const transport::Partition own = transport::Partition::Robot(settings.team_id, settings.robot_id);
  const transport::ReaderOptions reader = services::ReaderOptionsFor(settings.lockstep);
  const transport::WriterOptions writer = services::WriterOptionsFor(settings.lockstep);
  transport::ReaderOptions encoders = reader;
  encoders.history_depth = 8;  // lockstep: the node may run a tick ahead of its frames
  transport::ReaderOptions frames = reader;
  if (settings.lockstep) frames.reliability = transport::Reliability::kReliable;  // lockstep.h
  frame_reader_ = bus.CreateReader<msgs::DepthFrame>(own, frames);
  encoder_reader_ = bus.CreateReader<msgs::WheelEncoders>(own, encoders);
  scan_writer_ = bus.CreateWriter<msgs::ObstacleScan>(own, writer);
}

void PerceptionServiceCore::Process(msgs::DepthFrame& m, const perception::EgoMotion& ego) {
  frame_.width = static_cast<int>(std::min<std::uint32_t>(m.width, 1u << 20));
  frame_.height = static_cast<int>(std::min<std::uint32_t>(m.height, 1u << 20));
  frame_.intrinsics = {m.fx_px, m.fy_px, m.cx_px, m.cy_px};
  frame_.metres_per_unit = m.metres_per_unit;
  frame_.stamp_s = static_cast<double>(m.stamp_ns) * 1e-9;
  frame_.data.swap(m.data);  // the sample is ours: no copy of the image
  processor_.Process(frame_, settings_.mount, ego, &result_);
  frame_.data.swap(m.data);
  ++counters_.frames;
  if (!result_.ok()) ++counters_.rejected_by_error[static_cast<std::size_t>(result_.error)];
  if (!ego.valid) ++counters_.frames_without_ego_motion;
  scan_writer_->Write(ToScan(result_, m, settings_.perception));
  ++counters_.scans_published;
  last_answered_tick_ = std::max(last_answered_tick_, m.sim_tick);
}

int PerceptionServiceCore::Poll() {
  for (const auto& s : encoder_reader_->Take()) {
    if (s.data.robot_id != settings_.robot_id) continue;
    const perception::EgoMotion ego = EgoFrom(s.data, settings_.body);
    latest_ego_ = ego;
    if (settings_.lockstep) ego_by_tick_[s.data.sim_tick] = ego;
  }
  int processed = 0;
  for (auto& s : frame_reader_->Take()) {
    if (s.data.robot_id != settings_.robot_id) continue;
    if (!settings_.lockstep) {
      Process(s.data, latest_ego_);
      ++processed;
    } else {
      waiting_.push_back(std::move(s.data));
    }
  }
  if (settings_.lockstep) {
    std::sort(waiting_.begin(), waiting_.end(),
              [](const auto& a, const auto& b) { return a.sim_tick < b.sim_tick; });
    std::size_t done = 0;
    for (; done < waiting_.size(); ++done) {
      const auto ego = ego_by_tick_.find(waiting_[done].sim_tick);
      if (ego == ego_by_tick_.end()) break;
      Process(waiting_[done], ego->second);
      ++processed;
    }
    waiting_.erase(waiting_.begin(), waiting_.begin() + static_cast<std::ptrdiff_t>(done));
    // Keep only the encoder samples a waiting or future frame can still need.
    const std::uint64_t oldest_needed = waiting_.empty() ? last_answered_tick_ + 1 : waiting_.front().sim_tick;
    ego_by_tick_.erase(ego_by_tick_.begin(), ego_by_tick_.lower_bound(oldest_needed));
  }
  return processed;
}

}  // namespace swarmcare::perception_service
