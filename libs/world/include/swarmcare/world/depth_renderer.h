// Kinect v1 depth camera model and a fast exact depth renderer for the 2.5-D scene.
//
// Sensor model (KinectModel):
// - 640×480 (or 320×240), field of view 57° × 43° (Microsoft Kinect for Windows v1 specification);
//   pinhole intrinsics from the field of view: fx = (W/2)/tan(hfov/2), fy = (H/2)/tan(vfov/2),
//   principal point at the image centre ((W−1)/2, (H−1)/2).
// - Depth = z along the optical axis (not the ray length), in millimetres (metres_per_unit = 0.001);
//   0 = no measurement. Pixels whose true depth is outside [min_range_m, max_range_m] (0.5–4.5 m)
//   read 0.
// - Axial noise: Gaussian with σ(z) = noise_at_1m_m · (z / 1 m)², the quadratic growth of the depth
//   error with distance measured by Khoshelham & Elberink (2012), "Accuracy and resolution of Kinect
//   depth data for indoor mapping applications", Sensors 12(2) (≈1.5 mm at 1 m, ≈3.5 cm at 5 m is
//   their random error). Samples are drawn from an inverse-CDF table of 4096 equiprobable Gaussian
//   quantiles (scaled to unit variance; tails cut at ±3.7σ), then rounded to whole millimetres.
// - Speckle dropouts: each valid pixel independently reads 0 with speckle_dropout_probability
//   (stands in for the holes the structured-light matcher leaves on speckle-poor patches).
// - Randomness: one std::mt19937_64 per renderer, seeded by the constructor; per frame it draws one
//   64-bit key, and each pair of pixels takes its noise from a SplitMix64 hash of (key, pixel
//   index): 12 bits pick the Gaussian quantile, 20 bits decide the dropout (probability resolution
//   10⁻⁶). So a renderer's frame sequence is a function of its seed only (same seed → identical
//   frames), and the per-pixel cost stays about a nanosecond. (A std::normal_distribution draw per
//   pixel would cost more than the whole 2 ms frame budget.)
//
// Renderer (DepthRenderer::Render): per image column, the pixel rays form a pencil D(yn) = A + yn·B.
// Every planar face (wall, side of a prism, top or bottom of a prism) has an inverse depth that is
// exactly linear in yn along a column, and the rows where the face is hit form one interval that
// follows from its edge constraints in closed form; cylinders (people, robots) are intersected
// exactly per pixel, but only over the rows of their angular interval. Per column only the
// primitives whose angular interval overlaps the column's azimuth range (the azimuth varies with
// the row when the camera is tilted) are visited. The result equals a per-pixel exact ray cast
// (RenderPerPixelReference; the tests compare the two on busy scenes).
//
// Camera frame: x right, y down, z forward (optical axis). The camera sits at `mount` in the robot
// frame; yaw is CCW about z from the robot's x axis, pitch_down_rad > 0 tilts the axis to the floor.
// The floor is the plane z = 0 (everywhere); there is no ceiling. A cylinder whose footprint
// contains the camera (the robot's own body) is invisible to that camera.
#pragma once

#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "swarmcare/common/simd.h"
#include "swarmcare/common/types.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::world {

struct KinectModel {
  int width = 640;
  int height = 480;
  double hfov_rad = 57.0 * std::numbers::pi / 180.0;
  double vfov_rad = 43.0 * std::numbers::pi / 180.0;
  double min_range_m = 0.5;
  double max_range_m = 4.5;
  double noise_at_1m_m = 0.0015;
  double speckle_dropout_probability = 0.01;
};

// The 320×240 mode of the same sensor.
KinectModel KinectQvgaModel();

// Throws std::invalid_argument naming the field if the model is unusable (sizes, FOV in (0, π),
// 0 < min < max range, max range below 65.535 m, noise ≥ 0, dropout probability in [0, 1]).
void ValidateKinectModel(const KinectModel& model);

// Pinhole intrinsics from the field of view and the image size (see the header comment).
CameraIntrinsics KinectIntrinsics(const KinectModel& model);

namespace detail {
// A row bound of a face or cylinder along a column: yn ≤ (or ≥) b0 + b1·xn; or, when the bound does
// not depend on the row, "the column is allowed iff b0 + b1·xn ≤ 0".
struct RowBound {
  enum class Type : std::uint8_t { kUpper, kLower, kColumn } type = Type::kUpper;
  double b0 = 0.0;
  double b1 = 0.0;
};
// A front-facing planar face: inverse depth = alpha0 + alpha1·xn + beta·yn where its row bounds hold.
struct FaceRecord {
  double alpha0 = 0.0, alpha1 = 0.0, beta = 0.0;
  RowBound bounds[5];
  int bound_count = 0;
  int column_lo = 0, column_hi = -1;
};
// A visible cylinder side (and cap), intersected exactly per pixel within its angular rows.
struct CylinderRecord {
  double rel_f = 0.0, rel_l = 0.0;  // camera − centre, along the camera heading and its left
  double c0 = 0.0, inv_c0 = 0.0;    // |rel|² − r²
  double radius2 = 0.0;
  double z_lo_rel = 0.0, z_hi_rel = 0.0;  // z_min − h, z_max − h
  bool has_cap = false;
  double inv_cap_dz = 0.0;  // 1 / (z_cap − h)
  RowBound bounds[2];
  int bound_count = 0;
  // Elevation slopes (dz per horizontal metre) between which a ray can meet the body at all.
  bool slope_bounded = false;
  double slope_lo = 0.0, slope_hi = 0.0;
  int column_lo = 0, column_hi = -1;
};
// The rows [v_lo, v_hi] of one column that face or cylinder `index` may cover.
struct RowSpan {
  int index = 0;
  int v_lo = 0, v_hi = -1;
};
}  // namespace detail

class DepthRenderer {
 public:
  // Throws std::invalid_argument if the model is invalid (ValidateKinectModel).
  DepthRenderer(const KinectModel& model, std::uint64_t seed);

  // Renders what a camera at `mount` on a robot at `robot_pose` sees in `scene`, in millimetres
  // (metres_per_unit = 0.001), depth = z along the optical axis, 0 = invalid. Reuses out->data.
  // Throws std::invalid_argument if the pose or the mount has a non-finite value.
  void Render(const Scene& scene, const Pose2D& robot_pose, const CameraMount& mount,
              double stamp_s, DepthFrame* out);
  // Same without noise/dropouts (ground truth for tests). Does not advance the noise sequence.
  void RenderNoiseless(const Scene& scene, const Pose2D& robot_pose, const CameraMount& mount,
                       double stamp_s, DepthFrame* out);

  // Instruction set of the inner loops: SSE2/scalar, AVX2, or AVX-512 for the cylinders and the
  // row pass. Default: the widest the CPU has; a set it lacks falls back to the next narrower one.
  // Frames are byte-identical with every set (the same IEEE operations per pixel, no FMA); tests
  // switch between them to check that.
  using Kernels = SimdKernels;
  void set_kernels(Kernels requested);
  Kernels kernels() const { return kernels_; }

  // Render only the pixels of rows × columns and of thin_rows × thin_columns (each list increasing,
  // inside the image; the thin block may be empty); every other pixel reads 0. A pixel of the
  // subset gets exactly the value a full frame gives it (the same arithmetic, the noise keyed by
  // the pixel), so a consumer that reads only those pixels (the perception grid:
  // perception::DepthSectorProcessor::FootprintFor) sees the same frames at a fraction of the cost.
  // An empty optional renders every pixel (the default). Throws std::invalid_argument for a list
  // that is unsorted, repeated or outside the model's image, empty rows or columns, or a thin
  // block with rows but no columns (or columns but no rows).
  struct PixelSubset {
    std::vector<int> rows;
    std::vector<int> columns;
    std::vector<int> thin_rows;
    std::vector<int> thin_columns;
  };
  void set_pixel_subset(std::optional<PixelSubset> subset);
  const std::optional<PixelSubset>& pixel_subset() const { return subset_; }

  const KinectModel& model() const { return model_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  void RenderInternal(const Scene& scene, const Pose2D& robot_pose, const CameraMount& mount,
                      double stamp_s, bool noisy, DepthFrame* out);

  KinectModel model_;
  CameraIntrinsics intrinsics_;
  std::mt19937_64 rng_;
  Kernels kernels_ = Kernels::kBaseline;
  std::optional<PixelSubset> subset_;
  // The rows and columns of the block being rendered (the whole image, or one of the subset's),
  // and the first of its rows at or after each image row (H + 1 entries).
  std::vector<int> rendered_rows_, rendered_columns_, first_rendered_at_or_after_;
  // Per-frame scratch, reused across frames (no allocation per frame once warmed up).
  std::vector<double> row_yn_, row_df_, row_dz_, row_floor_inv_depth_, row_floor_depth_,
      column_inv_depth_, tile_depth_;
  std::vector<detail::FaceRecord> faces_;
  std::vector<detail::CylinderRecord> cylinders_;
  std::vector<detail::RowSpan> column_spans_;
};

// Slow reference renderer: one exact 3-D ray cast per pixel against every primitive and the floor
// (2-D slab/circle interval ∩ height interval). Noiseless. For tests and as a benchmark baseline.
void RenderPerPixelReference(const Scene& scene, const KinectModel& model, const Pose2D& robot_pose,
                             const CameraMount& mount, double stamp_s, DepthFrame* out);

}  // namespace swarmcare::world
