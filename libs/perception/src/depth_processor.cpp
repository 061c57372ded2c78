#include "swarmcare/perception/depth_processor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace swarmcare::perception {
namespace {

bool Finite(double value) { return std::isfinite(value); }

bool SameMount(const CameraMount& a, const CameraMount& b) {
  return a.x_m == b.x_m && a.y_m == b.y_m && a.z_m == b.z_m && a.yaw_rad == b.yaw_rad &&
         a.pitch_down_rad == b.pitch_down_rad;
}

bool SameIntrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.fx_px == b.fx_px && a.fy_px == b.fy_px && a.cx_px == b.cx_px && a.cy_px == b.cy_px;
}

// Bearing of a horizontal direction, CCW from robot x.
double Bearing(double x, double y) { return std::atan2(y, x); }

constexpr int kProximitySectors = kProximitySensorCount;

// What Process accepts of a frame and its mount (FrameError kBadIntrinsics, kBadScale, kBadMount):
// any real depth camera lies well inside, and the float arithmetic of the per-pixel loop stays
// finite within them.
constexpr double kMinFocalPx = 1.0, kMaxFocalPx = 1e6;
constexpr double kMaxPrincipalPointPx = 1e6;               // |cx|, |cy|
constexpr double kMinMetresPerUnit = 1e-6, kMaxMetresPerUnit = 1.0;  // a micrometre to a metre
constexpr double kMaxMountOffsetM = 100.0;                  // |x|, |y|, |z| of the camera on the robot

// ---- The per-pixel arithmetic of one grid row, written for auto-vectorisation -----------------

struct RowConstants {
  float abs_tolerance, rel_tolerance;
  int keep_all;
  float metres_per_unit;
  float cam_x, cam_y, cam_z, dir_x, dir_y, dir_z;
  float floor_margin_m, floor_slope, robot_height_m, max_range_m;
  float cone_x[kProximitySectors], cone_y[kProximitySectors], cone_c[kProximitySectors],
      cone_s[kProximitySectors], cone_tan[kProximitySectors];
};
struct RowCounts {
  int valid = 0, kept = 0, floor = 0, above = 0, beyond = 0, obstacles = 0;
  int cone0 = 0, cone1 = 0, cone2 = 0, cone3 = 0;
};

inline int Flag(bool condition) { return condition ? 1 : 0; }

// Flying-pixel test, back-projection, height band and cone membership for one grid row.
// code: low 3 bits the PixelLabel (0 invalid, 1 flying, 2 floor, 3 above, 4 beyond, 5 obstacle),
// bits 4..7 inside cone slot 0..3 (slots: the visible proximity sectors, in order).
template <int kCones>
[[gnu::always_inline]] inline void ClassifyRowBody(
    const RowConstants& constants, float ray_x, float ray_y, float ray_z, int cols,
    const std::uint16_t* __restrict depth_in, const std::uint16_t* __restrict left_in,
    const std::uint16_t* __restrict right_in, const std::uint16_t* __restrict up_in,
    const std::uint16_t* __restrict down_in, const float* __restrict column_term,
    const float* __restrict horizontal_scale, int* __restrict code_out, float* __restrict x_out,
    float* __restrict y_out, float* __restrict range_out, RowCounts* counts) {
  // Constants in locals and every array a __restrict parameter: the compiler then knows that the
  // stores cannot change any input, which it needs to vectorise.
  const float abs_tolerance = constants.abs_tolerance, rel_tolerance = constants.rel_tolerance;
  const int keep_all = constants.keep_all;
  const float metres_per_unit = constants.metres_per_unit;
  const float cam_x = constants.cam_x, cam_y = constants.cam_y, cam_z = constants.cam_z;
  const float dir_x = constants.dir_x, dir_y = constants.dir_y, dir_z = constants.dir_z;
  const float floor_margin_m = constants.floor_margin_m, floor_slope = constants.floor_slope;
  const float robot_height_m = constants.robot_height_m, max_range_m = constants.max_range_m;
  const float cx0 = constants.cone_x[0], cx1 = constants.cone_x[1], cx2 = constants.cone_x[2], cx3 = constants.cone_x[3];
  const float cy0 = constants.cone_y[0], cy1 = constants.cone_y[1], cy2 = constants.cone_y[2], cy3 = constants.cone_y[3];
  const float cc0 = constants.cone_c[0], cc1 = constants.cone_c[1], cc2 = constants.cone_c[2], cc3 = constants.cone_c[3];
  const float cs0 = constants.cone_s[0], cs1 = constants.cone_s[1], cs2 = constants.cone_s[2], cs3 = constants.cone_s[3];
  const float ct0 = constants.cone_tan[0], ct1 = constants.cone_tan[1], ct2 = constants.cone_tan[2], ct3 = constants.cone_tan[3];

  int valid = 0, kept = 0, floor = 0, above = 0, beyond = 0, obstacles = 0;
  int cone0 = 0, cone1 = 0, cone2 = 0, cone3 = 0;
  for (int c = 0; c < cols; ++c) {
    const float depth = static_cast<float>(depth_in[c]);
    const float tolerance = abs_tolerance + rel_tolerance * depth;
    const int is_valid = Flag(depth > 0.0f);
    const int horizontal_ok = Flag(std::abs(depth - static_cast<float>(left_in[c])) <= tolerance) |
                              Flag(std::abs(depth - static_cast<float>(right_in[c])) <= tolerance);
    const int vertical_ok = Flag(std::abs(depth - static_cast<float>(up_in[c])) <= tolerance) |
                            Flag(std::abs(depth - static_cast<float>(down_in[c])) <= tolerance);
    const int is_kept = is_valid & ((horizontal_ok & vertical_ok) | keep_all);
    const float z_m = depth * metres_per_unit;
    const float a = column_term[c];
    const float camera_range_m = z_m * horizontal_scale[c];
    const float height_m = cam_z + z_m * (ray_z + a * dir_z);
    const int is_floor = is_kept & Flag(height_m < floor_margin_m + floor_slope * camera_range_m);
    const int is_above = is_kept & (1 - is_floor) & Flag(height_m > robot_height_m);
    const int is_beyond = is_kept & (1 - is_floor) & (1 - is_above) & Flag(camera_range_m > max_range_m);
    const int is_obstacle = is_kept - is_floor - is_above - is_beyond;
    valid += is_valid;
    kept += is_kept;
    floor += is_floor;
    above += is_above;
    beyond += is_beyond;
    obstacles += is_obstacle;
    const float x_m = cam_x + z_m * (ray_x + a * dir_x);
    const float y_m = cam_y + z_m * (ray_y + a * dir_y);
    auto inside = [&](float ox, float oy, float cosine, float sine, float tangent) {
      const float dx = x_m - ox, dy = y_m - oy;
      const float ahead = dx * cosine + dy * sine;
      const float lateral = dy * cosine - dx * sine;
      return is_kept & Flag(ahead > 0.0f) & Flag(std::abs(lateral) <= ahead * tangent);
    };
    // Only the cones the camera can see (compacted to the first kCones slots) cost anything.
    const int in0 = kCones > 0 ? inside(cx0, cy0, cc0, cs0, ct0) : 0;
    const int in1 = kCones > 1 ? inside(cx1, cy1, cc1, cs1, ct1) : 0;
    const int in2 = kCones > 2 ? inside(cx2, cy2, cc2, cs2, ct2) : 0;
    const int in3 = kCones > 3 ? inside(cx3, cy3, cc3, cs3, ct3) : 0;
    cone0 += in0;
    cone1 += in1;
    cone2 += in2;
    cone3 += in3;
    code_out[c] = (is_valid * (1 + is_kept + is_above + 2 * is_beyond + 3 * is_obstacle)) |
                  (in0 << 4) | (in1 << 5) | (in2 << 6) | (in3 << 7);
    x_out[c] = x_m;
    y_out[c] = y_m;
    range_out[c] = camera_range_m;
  }
  counts->valid += valid;
  counts->kept += kept;
  counts->floor += floor;
  counts->above += above;
  counts->beyond += beyond;
  counts->obstacles += obstacles;
  counts->cone0 += cone0;
  counts->cone1 += cone1;
  counts->cone2 += cone2;
  counts->cone3 += cone3;
}

// The same body compiled for three instruction sets (4, 8 or 16 lanes; the widest the CPU has is
// used). The file is built with -ffp-contract=off (no FMA) and the body uses IEEE-exact operations
// only, so every set classifies every pixel the same to the bit.
#define SWARMCARE_ROW_PARAMETERS                                                                   \
  const RowConstants &constants, float ray_x, float ray_y, float ray_z, int cols,                \
      const std::uint16_t *__restrict depth_in, const std::uint16_t *__restrict left_in,          \
      const std::uint16_t *__restrict right_in, const std::uint16_t *__restrict up_in,            \
      const std::uint16_t *__restrict down_in, const float *__restrict column_term,               \
      const float *__restrict horizontal_scale, int *__restrict code_out,                         \
      float *__restrict x_out, float *__restrict y_out, float *__restrict range_out,              \
      RowCounts *counts
#define SWARMCARE_ROW_ARGUMENTS                                                                    \
  constants, ray_x, ray_y, ray_z, cols, depth_in, left_in, right_in, up_in, down_in, column_term, \
      horizontal_scale, code_out, x_out, y_out, range_out, counts
template <int kCones>
void ClassifyRowBaseline(SWARMCARE_ROW_PARAMETERS) {
  ClassifyRowBody<kCones>(SWARMCARE_ROW_ARGUMENTS);
}
#if defined(__x86_64__)
template <int kCones>
__attribute__((target("avx2"))) void ClassifyRowAvx2(SWARMCARE_ROW_PARAMETERS) {
  ClassifyRowBody<kCones>(SWARMCARE_ROW_ARGUMENTS);
}
template <int kCones>
__attribute__((target("avx2,avx512f,avx512dq,avx512vl,avx512bw"))) void ClassifyRowAvx512(
    SWARMCARE_ROW_PARAMETERS) {
  ClassifyRowBody<kCones>(SWARMCARE_ROW_ARGUMENTS);
}
#endif
using ClassifyRowFunction = void (*)(SWARMCARE_ROW_PARAMETERS);
#undef SWARMCARE_ROW_PARAMETERS
#undef SWARMCARE_ROW_ARGUMENTS

// Per kernel set (DepthSectorProcessor::Kernels), per number of visible cones.
#define SWARMCARE_ROW_TABLE(Kernel) {Kernel<0>, Kernel<1>, Kernel<2>, Kernel<3>, Kernel<4>}
constexpr ClassifyRowFunction kClassifyRow[3][kProximitySectors + 1] = {
    SWARMCARE_ROW_TABLE(ClassifyRowBaseline),
#if defined(__x86_64__)
    SWARMCARE_ROW_TABLE(ClassifyRowAvx2),
    SWARMCARE_ROW_TABLE(ClassifyRowAvx512),
#else
    SWARMCARE_ROW_TABLE(ClassifyRowBaseline),
    SWARMCARE_ROW_TABLE(ClassifyRowBaseline),
#endif
};
#undef SWARMCARE_ROW_TABLE

#if defined(__x86_64__)
// Gathers a grid row for a stride of 4 or 8 pixels (the default grid of a 320- or 640-wide frame;
// AVX-512 BW), 64 / stride columns at a time: the 64 pixels from u − 1 on, in the row and in the
// rows above and below, hold them and their neighbours, and one two-source permute per output
// picks them out. Returns how many leading columns it gathered; the caller gathers the rest
// (whose 64 pixels would run past the end of the row) pixel by pixel.
template <int kStride>
__attribute__((target("avx2,avx512f,avx512dq,avx512vl,avx512bw"))) int GatherRowAvx512(
    const std::uint16_t* row, int width, int first_u, int cols, std::uint16_t* depth_row,
    std::uint16_t* left_row, std::uint16_t* right_row, std::uint16_t* up_row, std::uint16_t* down_row) {
  static_assert(kStride == 4 || kStride == 8, "64 pixels hold 16 or 8 grid columns");
  constexpr int kColumns = 64 / kStride;
  // Grid column i of the 64 pixels lies at kStride·i + 1; lane i of a permute picks it (or its
  // left or right neighbour).
  struct Lanes {
    alignas(64) std::uint16_t of[3][32];  // left neighbour, pixel, right neighbour
  };
  static constexpr Lanes kLanes = [] {
    Lanes lanes{};
    for (int i = 0; i < kColumns; ++i)
      for (int k = 0; k < 3; ++k) lanes.of[k][i] = static_cast<std::uint16_t>(kStride * i + k);
    return lanes;
  }();
  const __m512i left = _mm512_load_si512(kLanes.of[0]), centre = _mm512_load_si512(kLanes.of[1]),
                right = _mm512_load_si512(kLanes.of[2]);
  constexpr __mmask32 kFirstColumns = (__mmask32{1} << kColumns) - 1;
  int c = 0;
  for (; c + kColumns <= cols; c += kColumns) {
    const int start = first_u + kStride * c - 1;
    if (start + 64 > width) break;
    const std::uint16_t* p = row + start;
    const __m512i here_a = _mm512_loadu_si512(p), here_b = _mm512_loadu_si512(p + 32);
    const __m512i up_a = _mm512_loadu_si512(p - width), up_b = _mm512_loadu_si512(p - width + 32);
    const __m512i down_a = _mm512_loadu_si512(p + width), down_b = _mm512_loadu_si512(p + width + 32);
    std::uint16_t* const outputs[5] = {left_row + c, depth_row + c, right_row + c, up_row + c, down_row + c};
    const __m512i picked[5] = {
        _mm512_permutex2var_epi16(here_a, left, here_b), _mm512_permutex2var_epi16(here_a, centre, here_b),
        _mm512_permutex2var_epi16(here_a, right, here_b), _mm512_permutex2var_epi16(up_a, centre, up_b),
        _mm512_permutex2var_epi16(down_a, centre, down_b)};
    for (int k = 0; k < 5; ++k) _mm512_mask_storeu_epi16(outputs[k], kFirstColumns, picked[k]);
  }
  return c;
}
#endif

}  // namespace

DepthSectorProcessor::DepthSectorProcessor(const PerceptionSettings& settings)
    : settings_(settings) {
  if (auto error = settings_.Validate()) {
    throw std::invalid_argument("PerceptionSettings: " + *error);
  }
  sector_count_ = kProximitySectors + settings_.fine_sector_count;
  bin_count_ = static_cast<int>(std::ceil(settings_.max_range_m / settings_.range_bin_m)) + 1;
  bins_.assign(static_cast<std::size_t>(sector_count_) * static_cast<std::size_t>(bin_count_),
               Bin{0.0f, 0.0f, 0.0f, 0.0f});
  sector_valid_.assign(static_cast<std::size_t>(kSectorNone) + 1, 0);
  sector_obstacle_.assign(static_cast<std::size_t>(sector_count_), 0);
  bins_top_.assign(static_cast<std::size_t>(sector_count_), bin_count_ - 1);  // all dirty: clear once
  rate_filters_.assign(static_cast<std::size_t>(sector_count_), ApproachRateFilter(settings_.rate));
  geometry_readings_.assign(static_cast<std::size_t>(sector_count_), SectorReading{});
  set_kernels(Kernels::kAvx512);
}

void DepthSectorProcessor::set_kernels(Kernels requested) { kernels_ = AvailableKernels(requested); }

int DepthSectorProcessor::StrideFor(int width_px) const {
  return std::max(1, width_px / settings_.processing_width_px);
}

namespace {
// Every stride-th position from stride/2 (at least 1), keeping one pixel of border for the
// neighbour test.
std::vector<int> GridPositions(int stride, int size) {
  std::vector<int> positions;
  for (int p = std::max(1, stride / 2); p <= size - 2; p += stride) positions.push_back(p);
  return positions;
}
// The positions and (with_self) themselves and their neighbours on both sides, or (without) only
// the neighbours that are no position; increasing and without repeats.
std::vector<int> Neighbours(const std::vector<int>& positions, bool with_self) {
  std::vector<int> out;
  for (const int p : positions)
    for (int q = p - 1; q <= p + 1; ++q) {
      if (!with_self && std::binary_search(positions.begin(), positions.end(), q)) continue;
      if (out.empty() || q > out.back()) out.push_back(q);
    }
  return out;
}
}  // namespace

DepthSectorProcessor::GridFootprint DepthSectorProcessor::FootprintFor(int width_px, int height_px) const {
  const int stride = StrideFor(width_px);
  const std::vector<int> grid_rows = GridPositions(stride, height_px);
  const std::vector<int> grid_columns = GridPositions(stride, width_px);
  if (grid_rows.empty() || grid_columns.empty()) return {};
  return {grid_rows, Neighbours(grid_columns, true), Neighbours(grid_rows, false), grid_columns};
}

void DepthSectorProcessor::Reset() {
  has_stamp_ = false;
  has_previous_columns_ = false;
  for (auto& filter : rate_filters_) filter.Reset();
}

bool DepthSectorProcessor::GeometryMatches(const DepthFrame& frame,
                                           const CameraMount& mount) const {
  return geometry_valid_ && frame.width == width_ && frame.height == height_ &&
         SameIntrinsics(frame.intrinsics, intrinsics_) && SameMount(mount, mount_);
}

void DepthSectorProcessor::RebuildGeometry(const DepthFrame& frame, const CameraMount& mount) {
  width_ = frame.width;
  height_ = frame.height;
  intrinsics_ = frame.intrinsics;
  mount_ = mount;
  stride_ = StrideFor(width_);

  // Grid: every stride-th pixel, keeping one pixel of border for the neighbour test.
  grid_cols_u_ = GridPositions(stride_, width_);
  grid_rows_v_ = GridPositions(stride_, height_);

  // Camera-to-robot rotation columns (optical x right, y down, z forward), yaw then pitch-down.
  const double cy = std::cos(mount.yaw_rad), sy = std::sin(mount.yaw_rad);
  const double ct = std::cos(mount.pitch_down_rad), st = std::sin(mount.pitch_down_rad);
  const double r0[3] = {sy, -cy, 0.0};
  const double r1[3] = {-st * cy, -st * sy, -ct};
  const double r2[3] = {ct * cy, ct * sy, -st};
  for (int k = 0; k < 3; ++k) column_dir_[k] = static_cast<float>(r0[k]);
  camera_pos_[0] = static_cast<float>(mount.x_m);
  camera_pos_[1] = static_cast<float>(mount.y_m);
  camera_pos_[2] = static_cast<float>(mount.z_m);

  const CameraIntrinsics& in = frame.intrinsics;
  column_term_.resize(grid_cols_u_.size());
  for (std::size_t c = 0; c < grid_cols_u_.size(); ++c) {
    column_term_[c] = static_cast<float>((grid_cols_u_[c] - in.cx_px) / in.fx_px);
  }
  scratch_.assign(grid_cols_u_.size() * 3, 0.0f);
  gathered_.assign(grid_cols_u_.size() * 5, 0);
  codes_.assign(grid_cols_u_.size(), 0);
  row_ray_.resize(grid_rows_v_.size() * 3);
  for (std::size_t r = 0; r < grid_rows_v_.size(); ++r) {
    const double b = (grid_rows_v_[r] - in.cy_px) / in.fy_px;
    for (int k = 0; k < 3; ++k) row_ray_[r * 3 + static_cast<std::size_t>(k)] =
        static_cast<float>(b * r1[k] + r2[k]);
  }

  // Fine sectors: equal bearings across the horizontal field of view at the principal row.
  auto bearing_of_column = [&](double u) {
    const double a = (u - in.cx_px) / in.fx_px;
    return Bearing(a * r0[0] + r2[0], a * r0[1] + r2[1]);
  };
  const double right_edge_rad = bearing_of_column(width_ - 0.5);
  const double left_edge_rad = bearing_of_column(-0.5);
  fine_first_bearing_rad_ = right_edge_rad;
  const int fine_count = settings_.fine_sector_count;
  // Counter-clockwise from the right edge to the left one, across ±π for a camera facing
  // backwards (yaw near π: the plain difference was negative and no pixel found a sector).
  auto ccw_from_right_edge = [&](double bearing_rad) {
    const double d = bearing_rad - right_edge_rad;
    return d - 2.0 * std::numbers::pi * std::floor(d / (2.0 * std::numbers::pi));
  };
  fine_width_rad_ = fine_count > 0 ? ccw_from_right_edge(left_edge_rad) / fine_count : 0.0;
  fine_sector_of_column_.assign(grid_cols_u_.size(), static_cast<std::uint8_t>(kSectorNone));
  for (std::size_t c = 0; c < grid_cols_u_.size() && fine_count > 0; ++c) {
    const double index = std::floor(ccw_from_right_edge(bearing_of_column(grid_cols_u_[c])) / fine_width_rad_);
    if (index >= 0.0 && index < fine_count) fine_sector_of_column_[c] = static_cast<std::uint8_t>(index);
  }
  fine_sector_of_pixel_.assign(grid_cols_u_.size() * grid_rows_v_.size(),
                               static_cast<std::uint8_t>(kSectorNone));
  horizontal_scale_.assign(grid_cols_u_.size() * grid_rows_v_.size(), 0.0f);
  for (std::size_t r = 0; r < grid_rows_v_.size(); ++r) {
    const double b = (grid_rows_v_[r] - in.cy_px) / in.fy_px;
    for (std::size_t c = 0; c < grid_cols_u_.size(); ++c) {
      const double a = (grid_cols_u_[c] - in.cx_px) / in.fx_px;
      const double hx = a * r0[0] + b * r1[0] + r2[0];
      const double hy = a * r0[1] + b * r1[1] + r2[1];
      // Horizontal range from the camera per metre of depth.
      horizontal_scale_[r * grid_cols_u_.size() + c] = static_cast<float>(std::hypot(hx, hy));
      if (fine_count == 0 || std::hypot(hx, hy) < 1e-6) continue;  // straight down: no bearing
      const double index = std::floor(ccw_from_right_edge(Bearing(hx, hy)) / fine_width_rad_);
      if (index >= 0.0 && index < fine_count) {
        fine_sector_of_pixel_[r * grid_cols_u_.size() + c] =
            static_cast<std::uint8_t>(kProximitySectors + static_cast<int>(index));
      }
    }
  }

  // A proximity sector is visible if some point of its cone lies within the camera's bearings.
  const double half = settings_.proximity_sector_half_angle_rad;
  for (int i = 0; i < kProximitySectors; ++i) {
    const ProximityMount& m = settings_.proximity_layout[static_cast<std::size_t>(i)];
    bool visible = false;
    for (int a = -4; a <= 4 && !visible; ++a) {
      const double heading = m.heading_rad + half * a / 4.0;
      for (int d = 1; d <= 20 && !visible; ++d) {
        const double range = settings_.max_range_m * d / 20.0;
        const double bearing = Bearing(m.x_m + range * std::cos(heading) - mount.x_m,
                                       m.y_m + range * std::sin(heading) - mount.y_m);
        const double from_right = WrapAngle(bearing - right_edge_rad);
        visible = from_right >= 0.0 && from_right <= WrapAngle(left_edge_rad - right_edge_rad);
      }
    }
    proximity_visible_[static_cast<std::size_t>(i)] = visible;
    SectorReading& g = geometry_readings_[static_cast<std::size_t>(i)];
    g.origin_m = {m.x_m, m.y_m};
    g.centre_bearing_rad = m.heading_rad;
    g.half_angle_rad = half;
  }
  for (int k = 0; k < fine_count; ++k) {
    SectorReading& g = geometry_readings_[static_cast<std::size_t>(kProximitySectors + k)];
    g.origin_m = {mount.x_m, mount.y_m};
    g.centre_bearing_rad = right_edge_rad + (k + 0.5) * fine_width_rad_;
    g.half_angle_rad = 0.5 * fine_width_rad_;
  }
  geometry_valid_ = true;
}

template <bool kWithLabels, bool kTrackColumns>
void DepthSectorProcessor::Accumulate(const DepthFrame& frame, FrameStats* stats,
                                      cv::Mat* labels) {
  // Clear only the bins the previous frame touched (usually a small part of 0..max_range).
  for (int sector = 0; sector < sector_count_; ++sector) {
    int& top = bins_top_[static_cast<std::size_t>(sector)];
    if (top < 0) continue;
    Bin* first = bins_.data() + static_cast<std::ptrdiff_t>(sector) * bin_count_;
    std::fill(first, first + top + 1, Bin{0.0f, 0.0f, 0.0f, 0.0f});
    top = -1;
  }
  std::fill(sector_valid_.begin(), sector_valid_.end(), 0);
  std::fill(sector_obstacle_.begin(), sector_obstacle_.end(), 0);
  if constexpr (kTrackColumns)
    column_nearest_.assign(grid_cols_u_.size() * kColumnRank,
                           ColumnPoint{std::numeric_limits<float>::infinity(), 0.0f, 0.0f});

  const int cols = static_cast<int>(grid_cols_u_.size());
  const int rows = static_cast<int>(grid_rows_v_.size());
  if constexpr (kWithLabels) {
    labels->create(rows, cols, CV_8UC1);
    labels->setTo(static_cast<int>(PixelLabel::kInvalid));
  }

  const float metres_per_unit = static_cast<float>(frame.metres_per_unit);
  const float floor_margin_m = static_cast<float>(settings_.floor_margin_m);
  const float floor_slope = static_cast<float>(settings_.floor_margin_per_range);
  const float robot_height_m = static_cast<float>(settings_.robot_height_m);
  const float max_range_m = static_cast<float>(settings_.max_range_m);
  const float inv_bin = static_cast<float>(1.0 / settings_.range_bin_m);
  const int bin_count = bin_count_;

  // Proximity cones: origin, beam direction, tan(half-angle), for the sectors the camera can see,
  // compacted into the first cone_count slots (slot k is proximity sector cone_sector[k]).
  float cone_x[kProximitySectors] = {}, cone_y[kProximitySectors] = {}, cone_c[kProximitySectors] = {},
        cone_s[kProximitySectors] = {}, cone_tan[kProximitySectors] = {-1.0f, -1.0f, -1.0f, -1.0f};
  int cone_sector[kProximitySectors] = {0, 0, 0, 0};
  int cone_count = 0;
  const float tan_half = static_cast<float>(std::tan(settings_.proximity_sector_half_angle_rad));
  for (int i = 0; i < kProximitySectors; ++i) {
    if (!proximity_visible_[static_cast<std::size_t>(i)]) continue;
    const ProximityMount& m = settings_.proximity_layout[static_cast<std::size_t>(i)];
    cone_x[cone_count] = static_cast<float>(m.x_m);
    cone_y[cone_count] = static_cast<float>(m.y_m);
    cone_c[cone_count] = static_cast<float>(std::cos(m.heading_rad));
    cone_s[cone_count] = static_cast<float>(std::sin(m.heading_rad));
    cone_tan[cone_count] = tan_half;
    cone_sector[cone_count] = i;
    ++cone_count;
  }

  const float cam_x = camera_pos_[0], cam_y = camera_pos_[1], cam_z = camera_pos_[2];
  const float dir_x = column_dir_[0], dir_y = column_dir_[1], dir_z = column_dir_[2];
  const std::uint16_t* data = frame.data.data();
  const int width = frame.width;
  const int first_u = grid_cols_u_.empty() ? 0 : grid_cols_u_.front();
  const int stride = stride_;
  Bin* bins = bins_.data();
  int* sector_valid = sector_valid_.data();  // slot kSectorNone collects pixels of no fine sector
  int* sector_obstacle = sector_obstacle_.data();
  const float* column_term = column_term_.data();

  column_zero_.assign(grid_cols_u_.size(), 0);
  int* column_zero = column_zero_.data();
  int* bins_top = bins_top_.data();
  // Each stream of additions (one per cone slot, one for the fine sectors; no two share a sector)
  // keeps its latest bin open in a register and writes it back when a pixel of the stream falls
  // into another: neighbouring pixels mostly share a bin, and adding to it in memory would wait
  // for the previous pixel's store every time. The same additions in the same order: the sums are
  // the same to the bit.
  struct OpenBin {
    int index = -1, sector = 0;  // into bins; its sector
    int added = 0;               // pixels added since it was opened
    Bin sum{0.0f, 0.0f, 0.0f, 0.0f};
  };
  OpenBin open_cone[kProximitySectors], open_fine;
  auto close = [&](OpenBin& stream) {
    if (stream.index < 0) return;
    bins[stream.index] = stream.sum;
    sector_obstacle[stream.sector] += stream.added;
  };
  const float bin_limit = static_cast<float>(bin_count);
  auto add_obstacle = [&](OpenBin& stream, int sector, float range_m, float x_m, float y_m) {
    // (Also false for NaN: the cast below is only defined for a bin in range.)
    const float scaled = range_m * inv_bin;
    if (!(scaled >= 0.0f && scaled < bin_limit)) return;
    const int bin = static_cast<int>(scaled);
    const int index = sector * bin_count + bin;
    if (index != stream.index) {
      close(stream);
      bins_top[sector] = std::max(bins_top[sector], bin);
      stream.index = index;
      stream.sector = sector;
      stream.added = 0;
      stream.sum = bins[index];
    }
    stream.sum += Bin{1.0f, range_m, x_m, y_m};
    ++stream.added;
  };

  // Flying-pixel tolerance abs + rel·d in raw units. A missing (0) neighbour never agrees: that
  // would need d ≤ tol, i.e. d·(1 − rel) ≤ abs, below 0.14 m within the validated ranges.
  const float abs_tolerance = static_cast<float>(settings_.flying_abs_tolerance_m / frame.metres_per_unit);
  const float rel_tolerance = static_cast<float>(settings_.flying_rel_tolerance);
  const int keep_all = settings_.reject_flying_pixels ? 0 : 1;

  // Row-wise in three passes so that the middle one (all the per-pixel arithmetic) is a plain
  // loop over contiguous arrays that the compiler vectorises: gather the grid row and its four
  // full-resolution neighbours; classify branch-free (real frames have holes and noise
  // everywhere, so data-dependent branches would mispredict); then accumulate sectors, where only
  // kept pixels do work.
  std::uint16_t* depth_row = gathered_.data();
  std::uint16_t* left_row = depth_row + cols;
  std::uint16_t* right_row = left_row + cols;
  std::uint16_t* up_row = right_row + cols;
  std::uint16_t* down_row = up_row + cols;
  float* x_row = scratch_.data();
  float* y_row = x_row + cols;
  float* range_row = y_row + cols;
  int* code_row = codes_.data();

  RowConstants constants;
  constants.abs_tolerance = abs_tolerance;
  constants.rel_tolerance = rel_tolerance;
  constants.keep_all = keep_all;
  constants.metres_per_unit = metres_per_unit;
  constants.cam_x = cam_x;
  constants.cam_y = cam_y;
  constants.cam_z = cam_z;
  constants.dir_x = dir_x;
  constants.dir_y = dir_y;
  constants.dir_z = dir_z;
  constants.floor_margin_m = floor_margin_m;
  constants.floor_slope = floor_slope;
  constants.robot_height_m = robot_height_m;
  constants.max_range_m = max_range_m;
  for (int k = 0; k < kProximitySectors; ++k) {
    constants.cone_x[k] = cone_x[k];
    constants.cone_y[k] = cone_y[k];
    constants.cone_c[k] = cone_c[k];
    constants.cone_s[k] = cone_s[k];
    constants.cone_tan[k] = cone_tan[k];
  }
  const ClassifyRowFunction classify_row =
      kClassifyRow[static_cast<int>(kernels_)][std::min(cone_count, kProximitySectors)];
  RowCounts counts;
  for (int r = 0; r < rows; ++r) {
    const std::uint16_t* row = data + static_cast<std::ptrdiff_t>(grid_rows_v_[static_cast<std::size_t>(r)]) * width;
    const float ray_x = row_ray_[static_cast<std::size_t>(r) * 3 + 0];
    const float ray_y = row_ray_[static_cast<std::size_t>(r) * 3 + 1];
    const float ray_z = row_ray_[static_cast<std::size_t>(r) * 3 + 2];
    const float* horizontal_row = horizontal_scale_.data() + static_cast<std::ptrdiff_t>(r) * cols;
    int gathered = 0;
#if defined(__x86_64__)
    if (kernels_ == Kernels::kAvx512 && stride == 8)
      gathered = GatherRowAvx512<8>(row, width, first_u, cols, depth_row, left_row, right_row, up_row, down_row);
    else if (kernels_ == Kernels::kAvx512 && stride == 4)
      gathered = GatherRowAvx512<4>(row, width, first_u, cols, depth_row, left_row, right_row, up_row, down_row);
#endif
    for (int c = gathered, u = first_u + gathered * stride; c < cols; ++c, u += stride) {
      depth_row[c] = row[u];
      left_row[c] = row[u - 1];
      right_row[c] = row[u + 1];
      up_row[c] = row[u - width];
      down_row[c] = row[u + width];
    }
    classify_row(constants, ray_x, ray_y, ray_z, cols, depth_row, left_row, right_row, up_row, down_row,
                 column_term, horizontal_row, code_row, x_row, y_row, range_row, &counts);
    const std::uint8_t* fine_row = fine_sector_of_pixel_.data() + static_cast<std::ptrdiff_t>(r) * cols;
    std::uint8_t* label_row = nullptr;
    if constexpr (kWithLabels) label_row = labels->ptr<std::uint8_t>(r);
    int run_sector = fine_row[0], run_count = 0;
    for (int c = 0; c < cols; ++c) column_zero[c] += depth_row[c] == 0;
    for (int c = 0; c < cols; ++c) {
      const int code = code_row[c];
      const int label = code & 7;
      if constexpr (kWithLabels) label_row[c] = static_cast<std::uint8_t>(label);
      const int fine = fine_row[c];
      if (fine != run_sector) {  // a few times per row: predictable
        sector_valid[run_sector] += run_count;
        run_sector = fine;
        run_count = 0;
      }
      run_count += label >= static_cast<int>(PixelLabel::kFloor);
      if (label != static_cast<int>(PixelLabel::kObstacle)) continue;
      const float x_m = x_row[c], y_m = y_row[c];
      for (int k = 0; k < kProximitySectors; ++k) {  // (a fixed count: unrolled, streams in registers)
        if (k >= cone_count) break;
        if (((code >> (4 + k)) & 1) == 0) continue;
        const float dx = x_m - cone_x[k], dy = y_m - cone_y[k];
        add_obstacle(open_cone[k], cone_sector[k], std::sqrt(dx * dx + dy * dy), x_m, y_m);
      }
      if (fine != kSectorNone) {
        add_obstacle(open_fine, fine, range_row[c], x_m, y_m);
        if constexpr (!kTrackColumns) continue;
        // The column's kColumnRank-th nearest point stands for it: a speckle pixel or two cannot
        // (as the sector's own range needs min_obstacle_pixels).
        ColumnPoint* nearest = column_nearest_.data() + static_cast<std::ptrdiff_t>(c) * kColumnRank;
        if (range_row[c] < nearest[kColumnRank - 1].range_m) {
          int i = kColumnRank - 1;
          for (; i > 0 && range_row[c] < nearest[i - 1].range_m; --i) nearest[i] = nearest[i - 1];
          nearest[i] = {range_row[c], x_m, y_m};
        }
      }
    }
    sector_valid[run_sector] += run_count;
  }
  for (OpenBin& stream : open_cone) close(stream);
  close(open_fine);
  const int cone_valid[kProximitySectors] = {counts.cone0, counts.cone1, counts.cone2, counts.cone3};
  for (int k = 0; k < cone_count; ++k) sector_valid[cone_sector[k]] += cone_valid[k];
  const int valid = counts.valid, kept = counts.kept, floor = counts.floor, above = counts.above,
            beyond = counts.beyond, obstacles = counts.obstacles;
  const int flying = valid - kept;
  stats->grid_pixels = rows * cols;
  stats->valid_pixels = valid;
  stats->flying_pixels = flying;
  stats->floor_pixels = floor;
  stats->above_pixels = above;
  stats->beyond_pixels = beyond;
  stats->obstacle_pixels = obstacles;
  stats->stride_px = stride_;
}

void DepthSectorProcessor::Evaluate(int sector, double stamp_s, const EgoMotion& ego,
                                    SectorReading* reading) {
  const std::size_t s = static_cast<std::size_t>(sector);
  const SectorReading& geometry = geometry_readings_[s];
  *reading = SectorReading{};
  reading->origin_m = geometry.origin_m;
  reading->centre_bearing_rad = geometry.centre_bearing_rad;
  reading->half_angle_rad = geometry.half_angle_rad;
  reading->valid_pixels = sector_valid_[s];
  reading->obstacle_pixels = sector_obstacle_[s];
  ApproachRateFilter& filter = rate_filters_[s];

  if (sector < kProximitySectors && !proximity_visible_[s]) {
    reading->status = SectorStatus::kOutsideFieldOfView;
    filter.Reset();
    return;
  }
  const Bin* bins = bins_.data() + s * static_cast<std::size_t>(bin_count_);
  const std::uint32_t k = static_cast<std::uint32_t>(settings_.min_obstacle_pixels);
  std::uint32_t cumulative = 0;
  int first_bin = -1;
  for (int b = 0; b < bin_count_; ++b) {
    cumulative += static_cast<std::uint32_t>(bins[b][0]);
    if (cumulative >= k) {
      first_bin = b;
      break;
    }
  }
  if (first_bin < 0) {
    reading->status =
        sector_valid_[s] >= settings_.min_valid_pixels ? SectorStatus::kClear : SectorStatus::kNoData;
    filter.Reset();
    return;
  }
  // Nearest cluster: from the k-th point's bin to cluster_band_sigmas·σ(r) + half a bin beyond
  // its centre.
  const double bin_m = settings_.range_bin_m;
  const double start_m = (first_bin + 0.5) * bin_m;
  const double sigma_m = settings_.depth_noise_at_1m_m * start_m * start_m;
  const double end_m = start_m + settings_.cluster_band_sigmas * sigma_m + 0.5 * bin_m;
  const int last_bin = std::min(bin_count_ - 1, static_cast<int>(end_m / bin_m));
  double count = 0.0, sum_range = 0.0, sum_x = 0.0, sum_y = 0.0;
  for (int b = first_bin; b <= last_bin; ++b) {
    count += bins[b][0];
    sum_range += bins[b][1];
    sum_x += bins[b][2];
    sum_y += bins[b][3];
  }
  reading->status = SectorStatus::kObstacle;
  reading->range_m = sum_range / count;
  reading->nearest_point_m = {sum_x / count, sum_y / count};

  // ḋ_ego of a static point p seen from origin o while the robot moves (v, ω):
  // ṗ = (−v + ω·p_y, −ω·p_x) in the robot frame, ḋ = u·ṗ with u = (p − o)/|p − o|.
  const Vec2 p = reading->nearest_point_m;
  const Vec2 offset = p - geometry.origin_m;
  const double length = Norm(offset);
  const double off_centre_rad = std::abs(WrapAngle(std::atan2(offset.y, offset.x) - geometry.centre_bearing_rad));
  reading->nearest_on_edge = off_centre_rad > 0.7 * geometry.half_angle_rad;
  double ego_rate_mps = 0.0;
  if (length > 1e-9) {
    const double ux = offset.x / length, uy = offset.y / length;
    ego_rate_mps = -ego.forward_speed_mps * ux + ego.yaw_rate_radps * (ux * p.y - uy * p.x);
  }
  const bool ego_ok = ego.valid && Finite(ego.forward_speed_mps) && Finite(ego.yaw_rate_radps);
  const double against_previous_mps =
      sector >= kProximitySectors ? fine_compensated_sample_mps_[s - kProximitySectors] : std::nan("");
  // Compared with the previous frame but no ray of the sector had both (what it sees came into
  // the view this frame, or out of the camera's near limit): no compensated sample this frame
  // rather than the point formula, which that very case misleads (the edge sector turning into a
  // parked robot read −0.5 m/s).
  const bool unpaired = sector >= kProximitySectors && compared_with_previous_ && !std::isfinite(against_previous_mps);
  const ApproachRateFilter::Output rate =
      std::isfinite(against_previous_mps)
          ? filter.UpdateWithCompensatedSample(stamp_s, reading->range_m, against_previous_mps)
          : filter.Update(stamp_s, reading->range_m, ego_rate_mps, ego_ok && !unpaired);
  reading->rate_valid = rate.rate_valid;
  if (rate.rate_valid) reading->approach_rate_raw_mps = rate.raw_mps;
  reading->compensated_rate_valid = rate.compensated_valid;
  if (rate.compensated_valid) reading->approach_rate_compensated_mps = rate.compensated_mps;
}

void DepthSectorProcessor::RejectFrame(FrameError error, double stamp_s, PerceptionResult* result) {
  result->error = error;
  result->stamp_s = stamp_s;
  for (int s = 0; s < sector_count_; ++s) {
    SectorReading reading;
    if (geometry_valid_) {
      const SectorReading& g = geometry_readings_[static_cast<std::size_t>(s)];
      reading.origin_m = g.origin_m;
      reading.centre_bearing_rad = g.centre_bearing_rad;
      reading.half_angle_rad = g.half_angle_rad;
    }
    if (s < kProximitySectors) {
      result->proximity_sectors[static_cast<std::size_t>(s)] = reading;
    } else {
      result->fine_sectors[static_cast<std::size_t>(s - kProximitySectors)] = reading;
    }
    rate_filters_[static_cast<std::size_t>(s)].Reset();
  }
  has_previous_columns_ = false;
}

void DepthSectorProcessor::MarkTooCloseFineSectors(PerceptionResult* result) {
  const std::size_t fine_count = static_cast<std::size_t>(settings_.fine_sector_count);
  if (settings_.near_blank_sector_share <= 0.0 || fine_count == 0 || grid_rows_v_.empty()) return;
  const double rows = static_cast<double>(grid_rows_v_.size());
  std::array<int, 64> blank{}, columns{};  // fine_sector_count ≤ 64 (settings.h): no allocation per frame
  std::size_t seeing = 0;
  for (std::size_t c = 0; c < column_zero_.size(); ++c) {
    // (A real Kinect's invalid band at the image's left edge is a column or two of the grid: far
    // less than a sector.)
    const bool is_blank = column_zero_[c] >= settings_.near_blank_column_share * rows;
    seeing += !is_blank;
    const std::size_t k = fine_sector_of_column_[c];
    if (k >= fine_count) continue;
    ++columns[k];
    blank[k] += is_blank;
  }
  if (static_cast<double>(seeing) < settings_.near_min_seeing_share * static_cast<double>(column_zero_.size())) return;
  for (std::size_t k = 0; k < fine_count; ++k) {
    if (columns[k] == 0 || blank[k] < settings_.near_blank_sector_share * columns[k]) continue;
    SectorReading& reading = result->fine_sectors[k];
    // Whatever it saw beyond is farther than what fills most of its columns: dropped.
    reading.status = SectorStatus::kTooClose;
    reading.range_m = std::nan("");
    reading.nearest_point_m = {std::nan(""), std::nan("")};
    reading.nearest_on_edge = false;
    reading.rate_valid = false;
    reading.approach_rate_raw_mps = std::nan("");
    reading.compensated_rate_valid = false;
    reading.approach_rate_compensated_mps = std::nan("");
    rate_filters_[static_cast<std::size_t>(kProximitySectors) + k].Reset();
  }
}

void DepthSectorProcessor::CompareFineSectorsWithPreviousFrame(double stamp_s, const EgoMotion& ego) {
  const int count = settings_.fine_sector_count;
  fine_compensated_sample_mps_.assign(static_cast<std::size_t>(count), std::nan(""));
  compared_with_previous_ = false;
  const double dt_s = stamp_s - previous_columns_stamp_s_;
  const std::size_t columns = grid_cols_u_.size();
  if (!settings_.fine_rate_against_previous_frame || !has_previous_columns_ || !ego.valid ||
      !Finite(ego.forward_speed_mps) || !Finite(ego.yaw_rate_radps) || !(dt_s > 0.0) ||
      dt_s > settings_.rate.max_gap_s || previous_column_point_.size() != columns || columns < 2)
    return;
  compared_with_previous_ = true;
  // The robot's motion since the previous frame, at the present speeds: where it is now in the
  // previous frame's robot frame (dead reckoning); a static point p then is there seen from it.
  const double turn = ego.yaw_rate_radps * dt_s;
  const double travel = ego.forward_speed_mps * dt_s;
  const Pose2D now_in_previous = AdvanceAlongArc(Pose2D{}, travel, turn);
  const Vec2 camera{camera_pos_[0], camera_pos_[1]};
  auto bearing = [&](Vec2 p) { return Bearing(p.x - camera.x, p.y - camera.y); };
  const double infinity = std::numeric_limits<double>::infinity();

  // This frame's column rays (each through its column's point) and what each sees now.
  rays_.assign(columns, Ray{});
  for (std::size_t j = 0; j < columns; ++j) {
    const ColumnPoint& p = column_nearest_[j * kColumnRank + kColumnRank - 1];
    if (!std::isfinite(p.range_m)) continue;
    const Vec2 offset = Vec2{p.x_m, p.y_m} - camera;
    const double length = Norm(offset);
    if (length < 1e-6) continue;
    rays_[j].bearing_rad = Bearing(offset.x, offset.y);
    rays_[j].direction = (1.0 / length) * offset;
    rays_[j].seen_m = p.range_m;
  }
  // The previous frame's points, moved as a static scene would move, and their bearings.
  moved_.resize(columns);
  moved_bearing_rad_.resize(columns);
  for (std::size_t i = 0; i < columns; ++i) {
    const ColumnPoint& p = previous_column_point_[i];
    const bool seen = std::isfinite(p.range_m);
    moved_[i] = seen ? WorldToRobot(now_in_previous, {p.x_m, p.y_m}) : Vec2{std::nan(""), std::nan("")};
    moved_bearing_rad_[i] = seen ? bearing(moved_[i]) : 0.0;
  }
  auto valid = [&](std::size_t i) { return std::isfinite(moved_[i].x); };
  auto joined = [&](std::size_t i) {  // the points of columns i and i + 1 lie on one surface
    if (!valid(i) || !valid(i + 1)) return false;
    const double a = previous_column_point_[i].range_m, b = previous_column_point_[i + 1].range_m;
    return std::abs(a - b) <= 0.03 + 0.02 * std::min(a, b);
  };
  // Where the ray along unit vector u crosses segment a→b (+inf if it misses).
  auto crossing = [&](Vec2 a, Vec2 b, Vec2 u) {
    const Vec2 ab = b - a, ao = a - camera;
    const double denominator = u.x * ab.y - u.y * ab.x;
    if (std::abs(denominator) < 1e-12) return infinity;
    const double t = -(u.x * ao.y - u.y * ao.x) / denominator;
    if (t < -1e-9 || t > 1.0 + 1e-9) return infinity;
    const double along = (ao.x + t * ab.x) * u.x + (ao.y + t * ab.y) * u.y;
    return along > 0.0 ? along : infinity;
  };
  // Only rays as far from a point as the scene can move between frames are looked at: the turn,
  // the parallax of the travel at 0.3 m, and two columns more (1.5 rad/s at 30 Hz is 0.05 rad,
  // 3.4 columns of the default grid).
  const double spacing_rad = std::abs(fine_width_rad_) * count / static_cast<double>(columns);
  const std::size_t reach = static_cast<std::size_t>(
      std::min(static_cast<double>(columns), std::ceil((std::abs(turn) + std::abs(travel) / 0.3) / spacing_rad) + 2.0));
  for (std::size_t i = 0; i < columns; ++i) {
    if (!valid(i)) continue;
    const std::size_t from = i >= reach ? i - reach : 0, to = std::min(columns, i + reach + 1);
    if (i + 1 < columns && joined(i)) {  // the surface between the two points
      const double b0 = moved_bearing_rad_[i], b1 = moved_bearing_rad_[i + 1];
      const double lo = std::min(b0, b1), hi = std::max(b0, b1);
      for (std::size_t j = from; j < to; ++j)
        if (std::isfinite(rays_[j].seen_m) && rays_[j].bearing_rad >= lo && rays_[j].bearing_rad <= hi)
          rays_[j].predicted_m = std::min(rays_[j].predicted_m, crossing(moved_[i], moved_[i + 1], rays_[j].direction));
    }
    // A surface's end point against a farther surface (a silhouette; one alone has two) also
    // stands for the half column beyond it, as the pixels it was seen in do: an edge moving a
    // fraction of a column off its ray stays. Not an end at a hole or the edge of the view: the
    // surface may go on there unseen (nearer than the camera's near limit: a parked robot's side
    // turning into view comes nearer than the extended end).
    const bool left_end = i == 0 || !joined(i - 1), right_end = i + 1 == columns || !joined(i);
    if (!left_end && !right_end) continue;
    if ((left_end && (i == 0 || !valid(i - 1))) || (right_end && (i + 1 == columns || !valid(i + 1)))) continue;
    const double b = moved_bearing_rad_[i];
    for (std::size_t j = from; j < to; ++j)
      if (std::isfinite(rays_[j].seen_m) && std::abs(rays_[j].bearing_rad - b) <= 0.5 * spacing_rad)
        rays_[j].predicted_m = std::min(rays_[j].predicted_m, Norm(moved_[i] - camera));
  }
  // Per sector, over the rays that see something now and had it predicted: the nearest seen
  // minus the nearest predicted. Rays with only one of the two (the edge of the view; what the
  // camera's near limit hides in one frame only) are left out of both.
  seen_m_.assign(static_cast<std::size_t>(count), infinity);
  predicted_m_.assign(static_cast<std::size_t>(count), infinity);
  paired_.assign(static_cast<std::size_t>(count), 0);
  for (const Ray& ray : rays_) {
    if (!std::isfinite(ray.seen_m) || !std::isfinite(ray.predicted_m)) continue;
    const double index = std::floor((ray.bearing_rad - fine_first_bearing_rad_) / fine_width_rad_);
    if (!(index >= 0.0 && index < count)) continue;
    const std::size_t k = static_cast<std::size_t>(index);
    seen_m_[k] = std::min(seen_m_[k], ray.seen_m);
    predicted_m_[k] = std::min(predicted_m_[k], ray.predicted_m);
    ++paired_[k];
  }
  for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k)
    if (paired_[k] > 0) fine_compensated_sample_mps_[k] = (seen_m_[k] - predicted_m_[k]) / dt_s;
}

void DepthSectorProcessor::Process(const DepthFrame& frame, const CameraMount& mount,
                                   const EgoMotion& ego, PerceptionResult* result,
                                   cv::Mat* labels) {
  result->fine_sectors.resize(static_cast<std::size_t>(settings_.fine_sector_count));
  result->stats = FrameStats{};
  if (labels != nullptr) labels->release();

  // Timestamp first: it decides whether the processor's clock advances.
  if (!Finite(frame.stamp_s)) return RejectFrame(FrameError::kBadTimestamp, frame.stamp_s, result);
  if (has_stamp_ && frame.stamp_s <= last_stamp_s_) {
    return RejectFrame(FrameError::kNonMonotonicTimestamp, frame.stamp_s, result);
  }
  has_stamp_ = true;
  last_stamp_s_ = frame.stamp_s;

  const long long expected_pixels = static_cast<long long>(frame.width) * frame.height;
  if (frame.width < 3 || frame.height < 3 || static_cast<long long>(frame.data.size()) != expected_pixels) {
    return RejectFrame(FrameError::kBadSize, frame.stamp_s, result);
  }
  // Bounds, not only finiteness: the per-pixel loop works in float, where a focal length of
  // 1e-37 px overflows the horizontal scale and a unit of 1e-50 m underflows to 0, and 0 · inf
  // ranges then indexed the range bins out of bounds (a fuzzed frame crashed the service).
  const CameraIntrinsics& in = frame.intrinsics;
  auto within = [](double value, double lo, double hi) { return value >= lo && value <= hi; };  // false for NaN
  if (!within(in.fx_px, kMinFocalPx, kMaxFocalPx) || !within(in.fy_px, kMinFocalPx, kMaxFocalPx) ||
      !within(in.cx_px, -kMaxPrincipalPointPx, kMaxPrincipalPointPx) ||
      !within(in.cy_px, -kMaxPrincipalPointPx, kMaxPrincipalPointPx)) {
    return RejectFrame(FrameError::kBadIntrinsics, frame.stamp_s, result);
  }
  if (!within(frame.metres_per_unit, kMinMetresPerUnit, kMaxMetresPerUnit)) {
    return RejectFrame(FrameError::kBadScale, frame.stamp_s, result);
  }
  // A camera on the robot, looking no steeper than straight down or up (beyond, the image is
  // upside down and the sectors' order flips).
  if (!within(mount.x_m, -kMaxMountOffsetM, kMaxMountOffsetM) ||
      !within(mount.y_m, -kMaxMountOffsetM, kMaxMountOffsetM) ||
      !within(mount.z_m, -kMaxMountOffsetM, kMaxMountOffsetM) || !Finite(mount.yaw_rad) ||
      !(std::abs(mount.pitch_down_rad) < 0.5 * std::numbers::pi)) {
    return RejectFrame(FrameError::kBadMount, frame.stamp_s, result);
  }

  if (!GeometryMatches(frame, mount)) RebuildGeometry(frame, mount);
  // (Four instances: the per-pixel loop pays for neither labels nor column points unless asked.)
  const bool track_columns = settings_.fine_rate_against_previous_frame;
  if (labels != nullptr) {
    track_columns ? Accumulate<true, true>(frame, &result->stats, labels)
                  : Accumulate<true, false>(frame, &result->stats, labels);
  } else {
    track_columns ? Accumulate<false, true>(frame, &result->stats, nullptr)
                  : Accumulate<false, false>(frame, &result->stats, nullptr);
  }
  if (result->stats.valid_pixels == 0) {
    const FrameStats stats = result->stats;
    RejectFrame(FrameError::kAllInvalid, frame.stamp_s, result);
    result->stats = stats;
    return;
  }

  result->error = FrameError::kNone;
  result->stamp_s = frame.stamp_s;
  CompareFineSectorsWithPreviousFrame(frame.stamp_s, ego);
  for (int s = 0; s < kProximitySectors; ++s) {
    Evaluate(s, frame.stamp_s, ego, &result->proximity_sectors[static_cast<std::size_t>(s)]);
  }
  for (int k = 0; k < settings_.fine_sector_count; ++k) {
    Evaluate(kProximitySectors + k, frame.stamp_s, ego,
             &result->fine_sectors[static_cast<std::size_t>(k)]);
  }
  MarkTooCloseFineSectors(result);
  if (settings_.fine_rate_against_previous_frame) {
    previous_column_point_.resize(grid_cols_u_.size());
    for (std::size_t c = 0; c < previous_column_point_.size(); ++c)
      previous_column_point_[c] = column_nearest_[c * kColumnRank + kColumnRank - 1];
  }
  previous_columns_stamp_s_ = frame.stamp_s;
  has_previous_columns_ = true;
}

PerceptionResult DepthSectorProcessor::Process(const DepthFrame& frame, const CameraMount& mount,
                                               const EgoMotion& ego) {
  PerceptionResult result;
  Process(frame, mount, ego, &result, nullptr);
  return result;
}

}  // namespace swarmcare::perception
