// Value types of the Kinect perception output: per-sector nearest-obstacle range and approach
// rate with validity, and the typed frame errors. No OpenCV here, so consumers (fusion, the
// robot node) include only this and common/types.h.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::perception {

// Why a frame was rejected. Any error makes every sector kNoData for that frame.
enum class FrameError : std::uint8_t {
  kNone = 0,
  kBadSize,                // width or height ≤ 0, or data.size() ≠ width × height
  kBadIntrinsics,          // fx, fy outside [1, 1e6] px, |cx|, |cy| above 1e6 px, or NaN
  kBadScale,               // metres_per_unit outside [1e-6, 1] m, or NaN
  kBadMount,               // camera mount beyond 100 m of the robot, NaN/Inf, |pitch| ≥ π/2
  kBadTimestamp,           // stamp NaN/Inf
  kNonMonotonicTimestamp,  // stamp ≤ the last stamp this processor accepted
  kAllInvalid,             // no valid pixel on the processing grid
};

std::string_view ToString(FrameError error);

// What a sector saw in one frame.
enum class SectorStatus : std::uint8_t {
  kObstacle = 0,        // range_m holds the nearest obstacle
  kClear,               // enough valid pixels, no obstacle within max_range_m ("no obstacle")
  kNoData,              // too few valid pixels, or the frame was rejected ("no valid data")
  kOutsideFieldOfView,  // the camera cannot see this sector at all (e.g. side sensors 0 and 3)
  kTooClose,            // fine sectors only: something nearer than the camera ranges fills it
                        // (PerceptionSettings::near_blank_sector_share); no range, no rate
};

std::string_view ToString(SectorStatus status);

// Odometry at the frame's time, for the ego-motion compensated approach rate.
struct EgoMotion {
  double forward_speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  bool valid = false;
};

// One sector's reading. Ranges are horizontal (robot frame), from the sector's origin (the
// proximity sensor's mount, or the camera's floor projection for fine sectors).
//
// Approach rates, ḋ of eq 8 (negative = getting closer):
//  - approach_rate_raw_mps: the filtered derivative of range_m; a static wall ahead while driving
//    forward at v reads −v.
//  - approach_rate_compensated_mps: the same with the robot's own motion removed, ḋ_raw − ḋ_ego,
//    ḋ_ego = −v·u_x + ω·(u_x·p_y − u_y·p_x) for the nearest point p (u: unit vector origin→p).
//    A static obstacle reads ≈ 0; only obstacles that move themselves read ≠ 0.
// Which one the controller uses: the compensated rate in F2 for Kinect sectors (fusion default),
// so that F2 (sign corrected, ERRATA E2) brakes for obstacles that approach on their own, as the
// paper intends for passers-by, and does not brake a second time for every static wall that F1
// already handles. Caveat: the linearisation of section 3.3 (eq 31/34) assumes the raw rate
// (ḋ = −ẏ for a static wall gives the 2β2·ẏ damping); with the compensated rate that damping term
// is absent for static walls, so the stability tool should be run with β2 = 0 for that case.
// Limitation: ḋ_ego treats the nearest point as a fixed material point. That is exact when the
// nearest point is a local minimum of range inside the sector (a wall or an obstacle ahead, a
// person). When it lies on the sector's edge (nearest_on_edge) the sector sweeps along a surface
// oblique to its rays as the robot turns or drives, and the compensated rate keeps a residual
// ≈ ω·∂r/∂θ + v·(1/cos b − cos b) (edge bearing b); treat it with caution there. Fine sectors
// can compare with the previous frame instead (PerceptionSettings::fine_rate_against_previous_frame,
// off by default): their compensated sample is then what their column rays see minus what the
// previous frame, moved as a static scene moves with the robot, predicts along the same rays.
// That carries the sweep; a fine sector whose rays see something in one frame only (come into the
// view, out of the camera's near limit) has no compensated rate for that frame. The eq-8 sectors
// (proximity_sectors) keep the point formula.
struct SectorReading {
  SectorStatus status = SectorStatus::kNoData;
  double range_m = std::numeric_limits<double>::quiet_NaN();  // finite only for kObstacle
  Vec2 nearest_point_m{std::nan(""), std::nan("")};           // robot frame, kObstacle only
  bool nearest_on_edge = false;  // the nearest point's bearing lies within 30 % of the half-angle
                                 // of the sector's edge (see the limitation above)
  bool rate_valid = false;                                    // raw rate (needs 2 frames in a row)
  double approach_rate_raw_mps = std::numeric_limits<double>::quiet_NaN();
  bool compensated_rate_valid = false;                        // also needs EgoMotion::valid
  double approach_rate_compensated_mps = std::numeric_limits<double>::quiet_NaN();
  int valid_pixels = 0;     // valid grid pixels in the sector (floor included)
  int obstacle_pixels = 0;  // grid pixels classified as obstacle in the sector
  // Sector geometry, for consumers: origin, centre bearing and half-width (robot frame).
  Vec2 origin_m;
  double centre_bearing_rad = 0.0;
  double half_angle_rad = 0.0;
};

// Counts over the processing grid of one frame.
struct FrameStats {
  int grid_pixels = 0;
  int valid_pixels = 0;     // non-zero raw value
  int flying_pixels = 0;    // rejected by the neighbour-consistency test
  int floor_pixels = 0;
  int above_pixels = 0;     // above robot_height_m
  int beyond_pixels = 0;    // beyond max_range_m
  int obstacle_pixels = 0;
  int stride_px = 1;
};

// The output of one frame.
struct PerceptionResult {
  FrameError error = FrameError::kNone;
  double stamp_s = 0.0;  // the frame's stamp (copied even when rejected)
  std::array<SectorReading, kProximitySensorCount> proximity_sectors;  // eq 8 indices 0..3
  std::vector<SectorReading> fine_sectors;  // right to left (increasing bearing)
  FrameStats stats;

  bool ok() const { return error == FrameError::kNone; }
};

// Per-grid-pixel classification (optional diagnostic output of DepthSectorProcessor::Process).
enum class PixelLabel : std::uint8_t {
  kInvalid = 0,
  kFlying,
  kFloor,
  kAboveRobot,
  kBeyondRange,
  kObstacle,
};

}  // namespace swarmcare::perception
