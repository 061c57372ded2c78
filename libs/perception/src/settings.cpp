#include "swarmcare/perception/settings.h"

#include <cmath>
#include <sstream>

#include "swarmcare/perception/types.h"

namespace swarmcare::perception {
namespace {

// "field = value, allowed (lo, hi]" style messages; open_low/open_high pick the bracket.
std::optional<std::string> CheckRange(const char* field, double value, double lo, double hi,
                                      bool open_low, bool open_high) {
  const bool low_ok = open_low ? value > lo : value >= lo;
  const bool high_ok = open_high ? value < hi : value <= hi;
  if (std::isfinite(value) && low_ok && high_ok) return std::nullopt;
  std::ostringstream out;
  out << field << " = " << value << " is outside the allowed range " << (open_low ? "(" : "[")
      << lo << ", " << hi << (open_high ? ")" : "]");
  return out.str();
}

}  // namespace

std::optional<std::string> RateFilterSettings::Validate() const {
  if (auto e = CheckRange("rate.time_constant_s", time_constant_s, 0.0, 10.0, true, false)) return e;
  if (auto e = CheckRange("rate.clip_mps", clip_mps, 0.0, 20.0, true, false)) return e;
  if (auto e = CheckRange("rate.max_gap_s", max_gap_s, 0.0, 10.0, true, false)) return e;
  if (auto e = CheckRange("rate.jump_margin_m", jump_margin_m, 0.0, 5.0, false, false)) return e;
  return std::nullopt;
}

std::optional<std::string> PerceptionSettings::Validate() const {
  if (auto e = CheckRange("robot_height_m", robot_height_m, 0.05, 3.0, true, false)) return e;
  if (auto e = CheckRange("floor_margin_m", floor_margin_m, -1.0, 0.5, false, false)) return e;
  if (floor_margin_m >= robot_height_m) {
    return "floor_margin_m must be below robot_height_m";
  }
  if (auto e = CheckRange("floor_margin_per_range", floor_margin_per_range, 0.0, 0.2, false, false))
    return e;
  if (auto e = CheckRange("max_range_m", max_range_m, 0.1, 20.0, true, false)) return e;
  if (auto e = CheckRange("proximity_sector_half_angle_rad", proximity_sector_half_angle_rad, 0.0,
                          std::numbers::pi / 2.0, true, true))
    return e;
  for (int i = 0; i < kProximitySensorCount; ++i) {
    const ProximityMount& m = proximity_layout[static_cast<std::size_t>(i)];
    if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !std::isfinite(m.heading_rad) ||
        std::abs(m.x_m) > 5.0 || std::abs(m.y_m) > 5.0) {
      return "proximity_layout[" + std::to_string(i) +
             "] must have finite x_m, y_m within ±5 m and a finite heading_rad";
    }
  }
  if (auto e = CheckRange("fine_sector_count", fine_sector_count, 0, 64, false, false)) return e;
  if (auto e = CheckRange("processing_width_px", processing_width_px, 16, 4096, false, false))
    return e;
  if (auto e = CheckRange("min_obstacle_pixels", min_obstacle_pixels, 1, 10000, false, false))
    return e;
  if (auto e = CheckRange("min_valid_pixels", min_valid_pixels, 1, 10000, false, false)) return e;
  if (auto e = CheckRange("flying_abs_tolerance_m", flying_abs_tolerance_m, 0.0, 0.1, false, false))
    return e;
  if (auto e = CheckRange("flying_rel_tolerance", flying_rel_tolerance, 0.0, 0.25, false, false))
    return e;
  if (auto e = CheckRange("range_bin_m", range_bin_m, 0.001, 0.2, true, false)) return e;
  if (max_range_m / range_bin_m > 100000.0) return "max_range_m / range_bin_m must be ≤ 100000";
  if (auto e = CheckRange("cluster_band_sigmas", cluster_band_sigmas, 0.0, 10.0, false, false))
    return e;
  if (auto e = CheckRange("depth_noise_at_1m_m", depth_noise_at_1m_m, 0.0, 0.05, false, false))
    return e;
  if (auto e = CheckRange("near_blank_sector_share", near_blank_sector_share, 0.0, 1.0, false, false))
    return e;
  if (auto e = CheckRange("near_blank_column_share", near_blank_column_share, 0.0, 1.0, true, false))
    return e;
  if (auto e = CheckRange("near_min_seeing_share", near_min_seeing_share, 0.0, 1.0, true, false))
    return e;
  return rate.Validate();
}

std::string_view ToString(FrameError error) {
  switch (error) {
    case FrameError::kNone: return "none";
    case FrameError::kBadSize: return "bad size (width/height non-positive or data size mismatch)";
    case FrameError::kBadIntrinsics: return "bad intrinsics (NaN/Inf or non-positive focal length)";
    case FrameError::kBadScale: return "bad metres_per_unit";
    case FrameError::kBadMount: return "bad camera mount (NaN/Inf)";
    case FrameError::kBadTimestamp: return "bad timestamp (NaN/Inf)";
    case FrameError::kNonMonotonicTimestamp: return "non-monotonic timestamp";
    case FrameError::kAllInvalid: return "all pixels invalid";
  }
  return "unknown";
}

std::string_view ToString(SectorStatus status) {
  switch (status) {
    case SectorStatus::kObstacle: return "obstacle";
    case SectorStatus::kClear: return "clear";
    case SectorStatus::kNoData: return "no data";
    case SectorStatus::kOutsideFieldOfView: return "outside field of view";
    case SectorStatus::kTooClose: return "too close";
  }
  return "unknown";
}

}  // namespace swarmcare::perception
