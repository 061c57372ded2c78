#include "swarmcare/fusion/sector_fusion.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace swarmcare::fusion {
namespace {

std::optional<std::string> CheckRange(const char* field, double value, double lo, double hi,
                                      bool open_low) {
  if (!std::isnan(value) && (open_low ? value > lo : value >= lo) && value <= hi) return std::nullopt;
  std::ostringstream out;
  out << field << " = " << value << " is outside the allowed range " << (open_low ? "(" : "[") << lo
      << ", " << hi << "]";
  return out.str();
}

// Fresh: finite stamp, not older than max_age_s, not further ahead than max_future_s.
bool Fresh(double now_s, double stamp_s, double max_age_s, double max_future_s) {
  if (!std::isfinite(stamp_s) || !std::isfinite(now_s)) return false;
  const double age_s = now_s - stamp_s;
  return age_s <= max_age_s && age_s >= -max_future_s;
}

}  // namespace

std::optional<std::string> SectorFusionSettings::Validate() const {
  if (auto e = CheckRange("proximity_max_age_s", proximity_max_age_s, 0.0, 5.0, true)) return e;
  if (auto e = CheckRange("kinect_max_age_s", kinect_max_age_s, 0.0, 5.0, true)) return e;
  if (auto e = CheckRange("max_future_s", max_future_s, 0.0, 1.0, false)) return e;
  if (auto e = CheckRange("kinect_min_range_m", kinect_min_range_m, 0.0, 10.0, true)) return e;
  if (auto e = CheckRange("proximity_clear_range_m", proximity_clear_range_m, 0.0,
                          std::numeric_limits<double>::infinity(), true))
    return e;
  for (int i = 0; i < kProximitySensorCount; ++i) {
    const ProximityMount& m = proximity_layout[static_cast<std::size_t>(i)];
    if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !std::isfinite(m.heading_rad)) {
      return "proximity_layout[" + std::to_string(i) + "] must be finite";
    }
  }
  if (auto e = proximity_rate.Validate()) return "proximity_" + *e;
  return std::nullopt;
}

SectorFusion::SectorFusion(const SectorFusionSettings& settings) : settings_(settings) {
  if (auto error = settings_.Validate()) {
    throw std::invalid_argument("SectorFusionSettings: " + *error);
  }
  Reset();
}

void SectorFusion::Reset() {
  for (ProximityRate& rate : proximity_rates_) {
    rate.filter = perception::ApproachRateFilter(settings_.proximity_rate);
    rate.last_stamp_s = -std::numeric_limits<double>::infinity();
    rate.last = {};
  }
}

FusedRanges SectorFusion::Fuse(double now_s, const ProximityRanges& proximity,
                               const perception::PerceptionResult* kinect,
                               const perception::EgoMotion& ego) {
  FusedRanges fused;
  const bool ego_ok = ego.valid && std::isfinite(ego.forward_speed_mps) && std::isfinite(ego.yaw_rate_radps);
  const bool kinect_recent =
      kinect != nullptr && Fresh(now_s, kinect->stamp_s, settings_.kinect_max_age_s, settings_.max_future_s);
  const bool kinect_frame_fresh = kinect_recent && kinect->ok();

  for (int i = 0; i < kProximitySensorCount; ++i) {
    const std::size_t index = static_cast<std::size_t>(i);
    FusedRange& out = fused[index];

    // Proximity: update its rate filter once per new sample, then check freshness.
    const ProximityRange& reading = proximity[index];
    ProximityRate& rate = proximity_rates_[index];
    const bool reading_sane = reading.valid && std::isfinite(reading.stamp_s) && !std::isnan(reading.range_m) &&
                              reading.range_m >= 0.0;
    const bool reading_clear = reading_sane && (std::isinf(reading.range_m) ||
                                                reading.range_m >= settings_.proximity_clear_range_m);
    if (reading_sane && reading.stamp_s > rate.last_stamp_s) {
      rate.last_stamp_s = reading.stamp_s;
      if (reading_clear) {
        rate.filter.Reset();
        rate.last = {};
      } else {
        // Ego term for the point straight along the beam (ProximityMount heading).
        const ProximityMount& m = settings_.proximity_layout[index];
        const double ux = std::cos(m.heading_rad), uy = std::sin(m.heading_rad);
        const double px = m.x_m + reading.range_m * ux, py = m.y_m + reading.range_m * uy;
        const double ego_rate_mps = -ego.forward_speed_mps * ux + ego.yaw_rate_radps * (ux * py - uy * px);
        rate.last = rate.filter.Update(reading.stamp_s, reading.range_m, ego_rate_mps, ego_ok);
      }
    } else if (!reading_sane) {
      rate.filter.Reset();
      rate.last = {};
    }
    out.proximity_fresh = reading_sane && Fresh(now_s, reading.stamp_s, settings_.proximity_max_age_s,
                                                settings_.max_future_s);

    const perception::SectorReading* sector = kinect_frame_fresh ? &kinect->proximity_sectors[index] : nullptr;
    out.kinect_fresh = sector != nullptr && (sector->status == perception::SectorStatus::kObstacle ||
                                             sector->status == perception::SectorStatus::kClear);

    const double infinity = std::numeric_limits<double>::infinity();
    const double proximity_range_m = out.proximity_fresh ? (reading_clear ? infinity : reading.range_m) : infinity;
    // Blind: a recent frame without valid pixels here (or rejected whole: everything too close).
    const bool kinect_blind =
        kinect_recent && (!kinect->ok() || kinect->proximity_sectors[index].status == perception::SectorStatus::kNoData);
    out.kinect_blind = kinect_blind;
    out.kinect_covered = out.kinect_fresh || (kinect_blind && proximity_range_m < settings_.kinect_min_range_m);
    const double kinect_range_m =
        out.kinect_fresh && sector->status == perception::SectorStatus::kObstacle ? sector->range_m : infinity;

    if (!out.proximity_fresh && !out.kinect_fresh) continue;  // invalid: protective stop
    out.valid = true;
    const bool kinect_wins = out.kinect_fresh && (!out.proximity_fresh || kinect_range_m < proximity_range_m);
    if (kinect_wins) {
      out.source = RangeSource::kKinect;
      out.range_m = kinect_range_m;
      out.stamp_s = kinect->stamp_s;
      if (sector->rate_valid) out.approach_rate_raw_mps = sector->approach_rate_raw_mps;
      if (sector->compensated_rate_valid) out.approach_rate_compensated_mps = sector->approach_rate_compensated_mps;
    } else {
      out.source = RangeSource::kProximity;
      out.range_m = proximity_range_m;
      out.stamp_s = reading.stamp_s;
      if (rate.last.rate_valid) out.approach_rate_raw_mps = rate.last.raw_mps;
      if (rate.last.compensated_valid) out.approach_rate_compensated_mps = rate.last.compensated_mps;
    }
    if (std::isinf(out.range_m)) {  // nothing in range: nothing approaches
      out.rate_valid = true;
      out.approach_rate_mps = 0.0;
      continue;
    }
    const double selected = settings_.use_compensated_rate ? out.approach_rate_compensated_mps
                                                           : out.approach_rate_raw_mps;
    out.rate_valid = !std::isnan(selected);
    out.approach_rate_mps = out.rate_valid ? selected : 0.0;
  }
  return fused;
}

}  // namespace swarmcare::fusion
