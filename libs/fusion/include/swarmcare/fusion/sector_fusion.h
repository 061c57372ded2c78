// SectorFusion: the obstacle distances d_i and approach rates ḋ_i (i = 0..3) of eq 8 from the
// four proximity sensors and the Kinect sectors (swarmcare::perception).
//
// For each sensor index i, at the control tick now_s:
//   fresh sources  = the proximity reading i if valid and 0 ≤ now − stamp ≤ proximity_max_age_s,
//                    the Kinect proximity sector i if the frame was accepted, the sector is
//                    kObstacle or kClear, and 0 ≤ now − stamp ≤ kinect_max_age_s
//                    (stamps up to max_future_s ahead of now count as now: clock jitter);
//   d_i            = the nearest fresh source's range (+∞ when every fresh source sees nothing);
//   ḋ_i            = the rate of the source that gave d_i: the Kinect sector's filtered rate, or a
//                    filtered derivative of the proximity range kept here (perception's
//                    ApproachRateFilter, fed once per new proximity stamp); 0 when d_i = +∞;
//   valid_i        = at least one fresh source. No fresh source → invalid: the robot node must
//                    protective-stop (DESIGN.md), never reuse an old value.
// Ties go to the proximity sensor (it measures exactly sector i). The Kinect covers a sensor's
// sector only where perception reports it in view: with the paper's layout sensors 1 and 2
// (ahead); 0 and 3 (looking ±90°) stay proximity-only unless the camera is turned to see them.
//
// Which rate feeds F2 (eq 8, sign corrected by ERRATA E2): approach_rate_mps is the compensated
// rate by default (use_compensated_rate), so that F2 brakes for obstacles that move towards the
// robot (passers-by) and not a second time for static walls that F1 already handles; both raw and
// compensated rates are reported. See perception/types.h for the caveat about section 3.3 (the
// 2β2·ẏ damping assumes the raw rate) and for the compensation's limits.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "swarmcare/common/types.h"
#include "swarmcare/perception/rate_filter.h"
#include "swarmcare/perception/settings.h"
#include "swarmcare/perception/types.h"

namespace swarmcare::fusion {

// One proximity sensor sample. range_m = +∞ (or ≥ SectorFusionSettings::proximity_clear_range_m)
// means "no echo within range"; valid = false means the sensor reported an error (or no sample).
// Note for drivers: swarmcare::world::ProximityReading reports "no echo" as valid = false,
// status kNoEcho; map that to {+∞, valid = true} here — a sensor that sees nothing is a fresh
// "clear", not a failed sensor (otherwise every open space would protective-stop the robot).
struct ProximityRange {
  double range_m = std::numeric_limits<double>::infinity();
  bool valid = false;
  double stamp_s = std::numeric_limits<double>::quiet_NaN();
};

using ProximityRanges = std::array<ProximityRange, kProximitySensorCount>;

enum class RangeSource : std::uint8_t { kNone = 0, kProximity, kKinect };

struct SectorFusionSettings {
  double proximity_max_age_s = 0.06;  // 3 periods at 50 Hz, (0, 5]
  double kinect_max_age_s = 0.1;      // 3 periods at 30 Hz, (0, 5]
  double max_future_s = 0.005;        // [0, 1]
  // Proximity readings at or beyond this are "no echo" (some drivers report their maximum).
  double proximity_clear_range_m = std::numeric_limits<double>::infinity();  // > 0
  // The Kinect sees nothing nearer than its minimum range (0.5 m for a Kinect v1; a little more
  // here, for the pixels that fall out first): a sector without valid pixels while its proximity
  // sensor has an echo nearer than this is covered — too close for the camera, seen by the
  // proximity sensor — not a failed camera (FusedRange::kinect_covered). > 0.
  double kinect_min_range_m = 0.6;
  bool use_compensated_rate = true;
  ProximityLayout proximity_layout = PaperProximityLayout(0.15);  // for the ego term of ḋ
  // Proximity ḋ filter: PARAMETERS.md's 20 ms low-pass at the 50 Hz proximity rate.
  perception::RateFilterSettings proximity_rate{0.02, 2.0, 0.25, 0.03};

  std::optional<std::string> Validate() const;
};

struct FusedRange {
  bool valid = false;
  double range_m = std::numeric_limits<double>::infinity();  // d_i; +∞ = nothing in range
  RangeSource source = RangeSource::kNone;
  double stamp_s = std::numeric_limits<double>::quiet_NaN();  // of the winning source
  bool rate_valid = false;          // false: the winner has no rate yet (first sample)
  double approach_rate_mps = 0.0;   // ḋ_i for eq 8 (raw or compensated per settings); 0 if !rate_valid
  double approach_rate_raw_mps = std::numeric_limits<double>::quiet_NaN();
  double approach_rate_compensated_mps = std::numeric_limits<double>::quiet_NaN();
  bool proximity_fresh = false;
  bool kinect_fresh = false;
  // kinect_fresh, or a recent Kinect frame has no valid pixels in this sector (or was rejected
  // whole) while the fresh proximity reading is nearer than kinect_min_range_m (the camera's
  // blind zone).
  bool kinect_covered = false;
  // A recent Kinect frame without a valid pixel in this sector, or rejected whole.
  bool kinect_blind = false;
};

using FusedRanges = std::array<FusedRange, kProximitySensorCount>;

class SectorFusion {
 public:
  // @throws std::invalid_argument naming the field when settings.Validate() fails.
  explicit SectorFusion(const SectorFusionSettings& settings = {});

  // kinect: the latest perception result, or nullptr if none has arrived. ego: odometry now.
  // Never throws; NaN/Inf inputs make that source not fresh.
  FusedRanges Fuse(double now_s, const ProximityRanges& proximity,
                   const perception::PerceptionResult* kinect, const perception::EgoMotion& ego);

  void Reset();

  const SectorFusionSettings& settings() const { return settings_; }

 private:
  struct ProximityRate {
    perception::ApproachRateFilter filter;
    double last_stamp_s = -std::numeric_limits<double>::infinity();
    perception::ApproachRateFilter::Output last;
  };

  SectorFusionSettings settings_;
  std::array<ProximityRate, kProximitySensorCount> proximity_rates_;
};

}  // namespace swarmcare::fusion
