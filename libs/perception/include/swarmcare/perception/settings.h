// Settings of the Kinect depth-frame perception (DepthSectorProcessor) and of the approach-rate
// filter shared with the fusion helper. Plain structs with defaults; Validate() names the first bad
// field and its allowed range so a service can refuse to start with a clear message.
#pragma once

#include <numbers>
#include <optional>
#include <string>

#include "swarmcare/common/types.h"

namespace swarmcare::perception {

// First-order low-pass of the clipped finite difference of a range (the ḋ_i of eq 8).
//   raw_k  = clip((d_k − d_{k−1}) / Δt, ±clip_mps)
//   ḋ_k    = ḋ_{k−1} + (1 − exp(−Δt/τ))·(raw_k − ḋ_{k−1}),   ḋ initialised with the first raw_k.
// The filter restarts (no rate for one sample) when Δt > max_gap_s, or when the range jumps by
// more than clip_mps·Δt + jump_margin_m, i.e. faster than any real approach: that is the nearest
// point switching to another object at an edge, which would otherwise produce the spikes
// PARAMETERS.md warns about. τ = 0.1 s (not PARAMETERS.md's 20 ms, which was for a 1 ms
// simulation step): at the Kinect's 30 Hz a 20 ms time constant passes almost all differencing noise.
struct RateFilterSettings {
  double time_constant_s = 0.1;  // τ, (0, 10]
  double clip_mps = 2.0;         // ±2 m/s as PARAMETERS.md recommends, (0, 20]
  double max_gap_s = 0.25;       // longer gaps restart the filter, (0, 10]
  double jump_margin_m = 0.03;   // range-noise allowance on top of clip_mps·Δt, [0, 5]

  std::optional<std::string> Validate() const;
};

// Perception settings. Geometry is in the robot frame (x forward, y left, z up, origin on the
// floor below the axle centre).
//
// Height band: a point is an obstacle when floor_margin_m + floor_margin_per_range·r ≤ z ≤
// robot_height_m (r = horizontal range from the camera). Below is floor; above is something the
// robot passes under. Choice: robot_height_m includes the Kinect mast (default 0.9 m), so a dining
// table top at 0.70–0.75 m is an obstacle for a 0.45 m robot body too — the mast would hit it and
// the person walking behind cannot pass through a table either. The range-proportional margin
// absorbs a tilt calibration error of about 0.6° (0.01 m per m) plus the far-range depth noise.
// Negative obstacles (steps down) are not detected: points below the floor count as floor.
struct PerceptionSettings {
  double robot_height_m = 0.9;            // (0.05, 3]
  double floor_margin_m = 0.05;           // [-1, 0.5]; < 0 keeps the floor (diagnostics, tests)
  double floor_margin_per_range = 0.01;   // metres of margin per metre of range, [0, 0.2]
  double max_range_m = 4.5;               // horizontal range considered, (0.1, 20]

  // The sectors of the proximity sensors (eq 8 indices 0..3): the region seen from each mount
  // within ±proximity_sector_half_angle_rad of its beam. Ranges are measured from the mount.
  ProximityLayout proximity_layout = PaperProximityLayout(0.15);
  double proximity_sector_half_angle_rad = 15.0 * std::numbers::pi / 180.0;  // (0, π/2)

  // The finer set: fine_sector_count equal angular sectors across the camera's horizontal field
  // of view (at the principal row), origin at the camera's floor projection. [0, 64]
  int fine_sector_count = 8;

  // Processing grid: every stride-th pixel in both directions, stride = max(1, width /
  // processing_width_px), so a 640×480 frame is read at 80×60 (stride 8) and a 320×240 frame too
  // (stride 4). The flying-pixel test still looks at the full-resolution neighbours. Chosen for
  // the speed target (bench/perception: 4× a frame copy); 80 columns are 0.71° apart, 2.5 cm at
  // 2 m, so a 5 cm table leg is still hit within 4 m, and the tests check that the sector answers
  // match stride 1 on analytic and real frames. [16, 4096]
  int processing_width_px = 80;

  // An obstacle is accepted when at least min_obstacle_pixels grid pixels of it lie in a sector
  // (robust to speckle and residual flying pixels); a sector has data when at least
  // min_valid_pixels valid grid pixels (floor included) fall in it. At the default grid one grid
  // pixel stands for 8×8 sensor pixels; a 5 cm table leg 0.7 m tall at 3 m is ≈ 1 grid column ×
  // 13 grid rows. [1, 10000] each.
  int min_obstacle_pixels = 3;
  int min_valid_pixels = 10;

  // Flying-pixel / speckle test on the raw image: a pixel is kept only if a horizontal and a
  // vertical neighbour both agree with it within abs + rel·depth. Mixed pixels at depth edges
  // agree with neither side. abs in [0, 0.1] m, rel in [0, 0.25] (within these a missing (0)
  // neighbour never agrees for depths above 0.14 m). reject_flying_pixels = false keeps every
  // valid pixel (diagnostics only).
  double flying_abs_tolerance_m = 0.02;
  double flying_rel_tolerance = 0.04;
  bool reject_flying_pixels = true;

  // Range estimate of a sector, from a histogram of obstacle ranges (bins of range_bin_m): the bin
  // of the k-th nearest obstacle point (k = min_obstacle_pixels) starts the nearest cluster; the
  // estimate is the mean range of the points from that bin up to cluster_band_sigmas·σ(r) + half a
  // bin beyond its centre, σ(r) = depth_noise_at_1m_m·(r/1 m)² (Khoshelham & Elberink 2012).
  // Isolated points nearer than the k-th (speckle) cannot set the range; a thin obstacle in front
  // of a wall still can (k counts points, not a fraction of the sector).
  // range_bin_m (0.001, 0.2], sigmas [0, 10], noise [0, 0.05].
  double range_bin_m = 0.01;
  double cluster_band_sigmas = 3.0;
  double depth_noise_at_1m_m = 0.0015;

  RateFilterSettings rate;

  // A fine sector's compensated rate (types.h, SectorReading). false (the default): the point
  // formula, ḋ_ego of the nearest point taken as a fixed material point. true: against the
  // previous frame. Each grid column's ray is one sample (its 3rd nearest obstacle point: speckle
  // cannot set it); the previous frame's points are moved as a static scene moves with the
  // robot's motion since then (EgoMotion), and each ray's crossing with the polyline through them
  // is what it would see now if nothing moved. The sample is the sector's nearest seen minus its
  // nearest predicted over the rays that have both, per second. A static surface sliding past the
  // sector's rays as the robot turns (a table edge, a parked robot's round body) so reads as
  // static, and rays that see something in one frame only (the edge of the view, the camera's
  // near limit) count in neither; a sector none of whose rays has both has no compensated rate
  // that frame. Without a previous frame to compare with (the first, or no valid EgoMotion) the
  // point formula is used. Measured better as a measurement and shipped off: on the families the
  // robots stopped less but did not follow or avoid better (libs/perception/README.md).
  bool fine_rate_against_previous_frame = false;

  // Something nearer than the camera ranges (this project's extension). A depth camera reads 0
  // where the true depth is below its minimum range (≈ 0.5 m for the Kinect), so a table leg or a
  // door jamb's end 5–30 cm ahead of the robot fills its grid columns with zeros from top to
  // bottom while the floor beside it is valid. A grid column counts as blank when at least
  // near_blank_column_share of its grid pixels are 0; a fine sector at least near_blank_sector_share
  // of whose columns (at the principal row) are blank reads kTooClose, provided at least
  // near_min_seeing_share of all columns are not blank (a camera that sees nothing, or a wall
  // filling the view, is not a near object at a bearing). Shares in (0, 1];
  // near_blank_sector_share = 0 turns it off. Why: replays of the randomized families' table
  // contacts found the leg 6–12 cm ahead of the body, between the two front beams and nearer than
  // the camera ranges, for a second or more before the robot drove into it (README "Safety").
  double near_blank_sector_share = 0.5;
  double near_blank_column_share = 0.95;
  double near_min_seeing_share = 0.2;

  std::optional<std::string> Validate() const;
};

}  // namespace swarmcare::perception
