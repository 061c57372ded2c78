// DepthSectorProcessor: one Kinect depth frame + the camera's mount on the robot → per-sector
// nearest obstacle range in the robot's horizontal frame and its approach rate (d_i, ḋ_i of eq 8).
//
// Per grid pixel (u, v) with raw depth z (metres, along the optical axis):
//   p_robot = c + z·R·[(u − cx)/fx, (v − cy)/fy, 1]ᵀ
// R, c from the CameraMount (yaw, pitch_down; no roll). R·[a, b, 1] = a·R₀ + b·R₁ + R₂ is linear
// in the column term a and the row term b, so a frame costs a table look-up and three
// multiply-adds per pixel; the tables are rebuilt only when size, intrinsics or mount change.
// Pipeline: invalid (0) → skip; flying/speckle test on full-resolution neighbours; back-project;
// floor / above-robot / beyond-range rejection (PerceptionSettings); sector membership; per-sector
// range histogram → k-th nearest point → nearest-cluster mean (see PerceptionSettings); ḋ per
// sector (rate_filter.h), for fine sectors against the previous frame's column points moved by
// the robot's motion (PerceptionSettings::fine_rate_against_previous_frame).
// Real and simulated frames take exactly this path.
//
// Known limits: the Kinect sees nothing nearer than ≈ 0.5 m (those pixels are 0, i.e. holes), so
// a sector can read kClear while an obstacle stands in its blind zone; the proximity sensors cover
// that range and the fusion takes the nearer source. Negative obstacles (steps down) and roll of
// the camera are not modelled (CameraMount has no roll).
//
// Not thread-safe (it keeps the previous stamp and the rate filters). Allocation-free per frame
// once the geometry tables and the result's vectors have their size.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "swarmcare/common/simd.h"
#include "swarmcare/common/types.h"
#include "swarmcare/perception/rate_filter.h"
#include "swarmcare/perception/settings.h"
#include "swarmcare/perception/types.h"

namespace swarmcare::perception {

class DepthSectorProcessor {
 public:
  // @throws std::invalid_argument naming the field when settings.Validate() fails.
  explicit DepthSectorProcessor(const PerceptionSettings& settings = {});

  // Processes one frame. Never throws for bad input: a bad frame sets result->error, all sectors
  // kNoData, and restarts the rate filters (no stale value is carried over). The last accepted
  // stamp advances for every frame with a finite stamp greater than it, rejected or not.
  // labels, if given, receives the per-grid-pixel PixelLabel image (CV_8UC1, grid rows × cols).
  void Process(const DepthFrame& frame, const CameraMount& mount, const EgoMotion& ego,
               PerceptionResult* result, cv::Mat* labels = nullptr);

  PerceptionResult Process(const DepthFrame& frame, const CameraMount& mount,
                           const EgoMotion& ego = {});

  // Forget the previous stamp and the rate history (e.g. a new recording starts).
  void Reset();

  const PerceptionSettings& settings() const { return settings_; }

  // Grid stride used for a frame of this width.
  int StrideFor(int width_px) const;

  // The pixels Process reads of a width × height frame (width, height ≥ 3): every grid pixel and
  // its four neighbours (the flying-pixel test), as two blocks: rows × columns = the grid rows ×
  // the columns u − 1, u, u + 1 of every grid column u, and thin_rows × thin_columns = the rows
  // v − 1 and v + 1 of every grid row v × the grid columns; each list increasing. Process reads no
  // other pixel, so a frame that is exact there gives the same result as a full one
  // (world::DepthRenderer::set_pixel_subset; tests/perception checks it).
  struct GridFootprint {
    std::vector<int> rows;
    std::vector<int> columns;
    std::vector<int> thin_rows;
    std::vector<int> thin_columns;
  };
  GridFootprint FootprintFor(int width_px, int height_px) const;

  // Instruction set of the per-pixel classification: SSE2, AVX2, or AVX-512. Default: the widest
  // the CPU has; a set it lacks falls back to the next narrower one. Results are the same to the
  // bit with every set (tests switch between them to check that).
  using Kernels = SimdKernels;
  void set_kernels(Kernels requested);
  Kernels kernels() const { return kernels_; }

 private:
  struct Geometry;
  // One range bin of a sector: {pixel count, Σ range, Σ x, Σ y} [m]. A GCC vector of four floats,
  // so that a pixel adds to it in one vector addition; the count is exact in a float (a frame's
  // grid has far fewer than 2^24 pixels).
  using Bin = float __attribute__((vector_size(16)));
  static constexpr int kSectorNone = 255;
  // A fine-sector obstacle point of one grid column (robot frame; range from the camera).
  struct ColumnPoint {
    float range_m;
    float x_m;
    float y_m;
  };

  bool GeometryMatches(const DepthFrame& frame, const CameraMount& mount) const;
  void RebuildGeometry(const DepthFrame& frame, const CameraMount& mount);
  template <bool kWithLabels, bool kTrackColumns>
  void Accumulate(const DepthFrame& frame, FrameStats* stats, cv::Mat* labels);
  void Evaluate(int sector, double stamp_s, const EgoMotion& ego, SectorReading* reading);
  // Fills fine_compensated_sample_mps_: per fine sector, how much nearer (−) or farther what its
  // column rays see now is than what they would see of the previous frame's scene, moved by the
  // robot's motion as a static scene moves, per second; NaN where no ray has both.
  void CompareFineSectorsWithPreviousFrame(double stamp_s, const EgoMotion& ego);
  void RejectFrame(FrameError error, double stamp_s, PerceptionResult* result);
  // Marks kTooClose the fine sectors that something nearer than the camera ranges fills
  // (PerceptionSettings::near_blank_sector_share), from column_zero_.
  void MarkTooCloseFineSectors(PerceptionResult* result);

  PerceptionSettings settings_;
  Kernels kernels_ = Kernels::kBaseline;
  bool has_stamp_ = false;
  double last_stamp_s_ = 0.0;

  // Geometry cache (key + tables).
  bool geometry_valid_ = false;
  int width_ = 0, height_ = 0;
  CameraIntrinsics intrinsics_;
  CameraMount mount_;
  int stride_ = 1;
  std::vector<int> grid_cols_u_, grid_rows_v_;
  std::vector<float> column_term_;         // (u − cx)/fx per grid column
  std::vector<float> row_ray_;             // per grid row: R₁·b + R₂ (x, y, z)
  float column_dir_[3] = {0, 0, 0};        // R₀
  float camera_pos_[3] = {0, 0, 0};
  std::vector<std::uint8_t> fine_sector_of_pixel_;  // per grid pixel, kSectorNone if outside
  std::vector<std::uint8_t> fine_sector_of_column_;  // per grid column at the principal row, or kSectorNone
  std::vector<float> horizontal_scale_;             // per grid pixel: |ray_xy| per metre of depth
  std::vector<std::uint16_t> gathered_;             // one grid row: depth and its 4 neighbours
  std::vector<float> scratch_;                      // one grid row: x, y, range
  std::vector<int> codes_;                          // one grid row: PixelLabel values
  double fine_first_bearing_rad_ = 0.0, fine_width_rad_ = 0.0;
  std::array<bool, kProximitySensorCount> proximity_visible_{};

  // Per-sector accumulation: sectors 0..3 proximity, 4.. fine.
  int sector_count_ = 0;
  int bin_count_ = 0;
  std::vector<Bin> bins_;               // sector_count_ × bin_count_
  std::vector<int> bins_top_;           // per sector: highest bin written since the last clear
  std::vector<int> sector_valid_;       // valid grid pixels per sector (+ a kSectorNone slot)
  std::vector<int> sector_obstacle_;    // obstacle grid pixels per sector
  std::vector<int> column_zero_;        // grid pixels reading 0 (no depth) per grid column
  std::vector<ApproachRateFilter> rate_filters_;

  // The fine sectors' rates against the previous frame (fine_rate_against_previous_frame).
  static constexpr int kColumnRank = 3;
  std::vector<ColumnPoint> column_nearest_;  // this frame: the kColumnRank nearest per grid column
  std::vector<ColumnPoint> previous_column_point_;  // the last accepted frame's kColumnRank-th
  bool has_previous_columns_ = false;
  double previous_columns_stamp_s_ = 0.0;
  bool compared_with_previous_ = false;               // this frame
  std::vector<double> fine_compensated_sample_mps_;  // per fine sector, m/s or NaN
  struct Ray {  // a grid column's ray this frame: what it sees, what the moved previous frame predicts
    double bearing_rad = 0.0;
    Vec2 direction;  // unit vector from the camera
    double seen_m = std::numeric_limits<double>::infinity();
    double predicted_m = std::numeric_limits<double>::infinity();
  };
  std::vector<Ray> rays_;                  // scratch, per grid column
  std::vector<Vec2> moved_;                // scratch: the previous frame's points, moved ...
  std::vector<double> moved_bearing_rad_;  // ... and their bearings from the camera
  std::vector<double> seen_m_, predicted_m_;  // scratch, per fine sector
  std::vector<int> paired_;                // scratch, per fine sector
  std::vector<SectorReading> geometry_readings_;  // origin/bearing/half-angle per sector
};

}  // namespace swarmcare::perception
