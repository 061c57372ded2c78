#include "swarmcare/perception/depth_processor.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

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

}  // namespace

DepthSectorProcessor::DepthSectorProcessor(const PerceptionSettings& settings)
    : settings_(settings) {
  if (auto error = settings_.Validate()) {
    throw std::invalid_argument("PerceptionSettings: " + *error);
  }
  sector_count_ = kProximitySectors + settings_.fine_sector_count;
  bin_count_ = static_cast<int>(std::ceil(settings_.max_range_m / settings_.range_bin_m)) + 1;
  bins_.assign(static_cast<std::size_t>(sector_count_) * static_cast<std::size_t>(bin_count_),
               Bin{0, 0.0f, 0.0f, 0.0f});
  sector_valid_.assign(static_cast<std::size_t>(sector_count_), 0);
  sector_obstacle_.assign(static_cast<std::size_t>(sector_count_), 0);
  rate_filters_.assign(static_cast<std::size_t>(sector_count_), ApproachRateFilter(settings_.rate));
  geometry_readings_.assign(static_cast<std::size_t>(sector_count_), SectorReading{});
}

int DepthSectorProcessor::StrideFor(int width_px) const {
  return std::max(1, width_px / settings_.processing_width_px);
}

void DepthSectorProcessor::Reset() {
  has_stamp_ = false;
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
  const int first = std::max(1, stride_ / 2);
  grid_cols_u_.clear();
  for (int u = first; u <= width_ - 2; u += stride_) grid_cols_u_.push_back(u);
  grid_rows_v_.clear();
  for (int v = first; v <= height_ - 2; v += stride_) grid_rows_v_.push_back(v);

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
  fine_width_rad_ = fine_count > 0 ? (left_edge_rad - right_edge_rad) / fine_count : 0.0;
  fine_sector_of_pixel_.assign(grid_cols_u_.size() * grid_rows_v_.size(),
                               static_cast<std::uint8_t>(kSectorNone));
  for (std::size_t r = 0; r < grid_rows_v_.size() && fine_count > 0; ++r) {
    const double b = (grid_rows_v_[r] - in.cy_px) / in.fy_px;
    for (std::size_t c = 0; c < grid_cols_u_.size(); ++c) {
      const double a = (grid_cols_u_[c] - in.cx_px) / in.fx_px;
      const double hx = a * r0[0] + b * r1[0] + r2[0];
      const double hy = a * r0[1] + b * r1[1] + r2[1];
      if (std::hypot(hx, hy) < 1e-6) continue;  // looking straight down: no bearing
      const double index = std::floor((Bearing(hx, hy) - right_edge_rad) / fine_width_rad_);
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

template <bool kWithLabels>
void DepthSectorProcessor::Accumulate(const DepthFrame& frame, FrameStats* stats,
                                      cv::Mat* labels) {
  std::fill(bins_.begin(), bins_.end(), Bin{0, 0.0f, 0.0f, 0.0f});
  std::fill(sector_valid_.begin(), sector_valid_.end(), 0);
  std::fill(sector_obstacle_.begin(), sector_obstacle_.end(), 0);

  const int cols = static_cast<int>(grid_cols_u_.size());
  const int rows = static_cast<int>(grid_rows_v_.size());
  if constexpr (kWithLabels) {
    labels->create(rows, cols, CV_8UC1);
    labels->setTo(static_cast<int>(PixelLabel::kInvalid));
  }

  const float metres_per_unit = static_cast<float>(frame.metres_per_unit);
  const float abs_tolerance_units =
      static_cast<float>(settings_.flying_abs_tolerance_m / frame.metres_per_unit);
  const float rel_tolerance = static_cast<float>(settings_.flying_rel_tolerance);
  const float floor_margin_m = static_cast<float>(settings_.floor_margin_m);
  const float floor_slope = static_cast<float>(settings_.floor_margin_per_range);
  const float robot_height_m = static_cast<float>(settings_.robot_height_m);
  const float max_range_m = static_cast<float>(settings_.max_range_m);
  const float inv_bin = static_cast<float>(1.0 / settings_.range_bin_m);
  const int bin_count = bin_count_;

  // Proximity cones: origin, beam direction, tan(half-angle); only the visible ones are tested.
  struct Cone {
    float x, y, c, s;
    int sector;
  };
  Cone cones[kProximitySectors];
  int cone_count = 0;
  const float tan_half = static_cast<float>(std::tan(settings_.proximity_sector_half_angle_rad));
  for (int i = 0; i < kProximitySectors; ++i) {
    if (!proximity_visible_[static_cast<std::size_t>(i)]) continue;
    const ProximityMount& m = settings_.proximity_layout[static_cast<std::size_t>(i)];
    cones[cone_count++] = {static_cast<float>(m.x_m), static_cast<float>(m.y_m),
                           static_cast<float>(std::cos(m.heading_rad)),
                           static_cast<float>(std::sin(m.heading_rad)), i};
  }

  const float cam_x = camera_pos_[0], cam_y = camera_pos_[1], cam_z = camera_pos_[2];
  const float dir_x = column_dir_[0], dir_y = column_dir_[1], dir_z = column_dir_[2];
  const std::uint16_t* data = frame.data.data();
  const int width = frame.width;
  Bin* bins = bins_.data();
  int* sector_valid = sector_valid_.data();
  int* sector_obstacle = sector_obstacle_.data();

  auto agrees = [&](int depth, int neighbour) {
    const float tolerance = abs_tolerance_units + rel_tolerance * static_cast<float>(depth);
    return neighbour != 0 && static_cast<float>(std::abs(depth - neighbour)) <= tolerance;
  };
  auto add_obstacle = [&](int sector, float range_m, float x_m, float y_m) {
    const int bin = static_cast<int>(range_m * inv_bin);
    if (bin >= bin_count) return;
    Bin& b = bins[sector * bin_count + bin];
    ++b.count;
    b.sum_range_m += range_m;
    b.sum_x_m += x_m;
    b.sum_y_m += y_m;
    ++sector_obstacle[sector];
  };

  int valid = 0, flying = 0, floor = 0, above = 0, beyond = 0, obstacles = 0;
  for (int r = 0; r < rows; ++r) {
    const std::uint16_t* row = data + static_cast<std::ptrdiff_t>(grid_rows_v_[static_cast<std::size_t>(r)]) * width;
    const std::uint16_t* row_up = row - width;
    const std::uint16_t* row_down = row + width;
    const float ray_x = row_ray_[static_cast<std::size_t>(r) * 3 + 0];
    const float ray_y = row_ray_[static_cast<std::size_t>(r) * 3 + 1];
    const float ray_z = row_ray_[static_cast<std::size_t>(r) * 3 + 2];
    const std::uint8_t* fine_row = fine_sector_of_pixel_.data() + static_cast<std::ptrdiff_t>(r) * cols;
    std::uint8_t* label_row = nullptr;
    if constexpr (kWithLabels) label_row = labels->ptr<std::uint8_t>(r);
    for (int c = 0; c < cols; ++c) {
      const int u = grid_cols_u_[static_cast<std::size_t>(c)];
      const int depth = row[u];
      if (depth == 0) continue;
      ++valid;
      if (!(agrees(depth, row[u - 1]) || agrees(depth, row[u + 1])) ||
          !(agrees(depth, row_up[u]) || agrees(depth, row_down[u]))) {
        ++flying;
        if constexpr (kWithLabels) label_row[c] = static_cast<std::uint8_t>(PixelLabel::kFlying);
        continue;
      }
      const float z_m = static_cast<float>(depth) * metres_per_unit;
      const float a = column_term_[static_cast<std::size_t>(c)];
      const float off_x = z_m * (ray_x + a * dir_x);
      const float off_y = z_m * (ray_y + a * dir_y);
      const float height_m = cam_z + z_m * (ray_z + a * dir_z);
      const float x_m = cam_x + off_x, y_m = cam_y + off_y;
      const float camera_range_m = std::sqrt(off_x * off_x + off_y * off_y);
      const int fine = fine_row[c];

      PixelLabel label;
      if (height_m < floor_margin_m + floor_slope * camera_range_m) {
        label = PixelLabel::kFloor;
        ++floor;
      } else if (height_m > robot_height_m) {
        label = PixelLabel::kAboveRobot;
        ++above;
      } else if (camera_range_m > max_range_m) {
        label = PixelLabel::kBeyondRange;
        ++beyond;
      } else {
        label = PixelLabel::kObstacle;
        ++obstacles;
      }
      if constexpr (kWithLabels) label_row[c] = static_cast<std::uint8_t>(label);
      const bool is_obstacle = label == PixelLabel::kObstacle;

      if (fine != kSectorNone) {
        ++sector_valid[fine];
        if (is_obstacle) add_obstacle(fine, camera_range_m, x_m, y_m);
      }
      for (int k = 0; k < cone_count; ++k) {
        const Cone& cone = cones[k];
        const float dx = x_m - cone.x, dy = y_m - cone.y;
        const float ahead = dx * cone.c + dy * cone.s;
        const float lateral = dy * cone.c - dx * cone.s;
        if (ahead <= 0.0f || std::abs(lateral) > ahead * tan_half) continue;
        ++sector_valid[cone.sector];
        if (is_obstacle) add_obstacle(cone.sector, std::sqrt(ahead * ahead + lateral * lateral), x_m, y_m);
      }
    }
  }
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
    cumulative += bins[b].count;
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
    count += bins[b].count;
    sum_range += bins[b].sum_range_m;
    sum_x += bins[b].sum_x_m;
    sum_y += bins[b].sum_y_m;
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
  const ApproachRateFilter::Output rate = filter.Update(stamp_s, reading->range_m, ego_rate_mps, ego_ok);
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
  const CameraIntrinsics& in = frame.intrinsics;
  if (!Finite(in.fx_px) || !Finite(in.fy_px) || !Finite(in.cx_px) || !Finite(in.cy_px) ||
      in.fx_px <= 0.0 || in.fy_px <= 0.0) {
    return RejectFrame(FrameError::kBadIntrinsics, frame.stamp_s, result);
  }
  if (!Finite(frame.metres_per_unit) || frame.metres_per_unit <= 0.0) {
    return RejectFrame(FrameError::kBadScale, frame.stamp_s, result);
  }
  if (!Finite(mount.x_m) || !Finite(mount.y_m) || !Finite(mount.z_m) || !Finite(mount.yaw_rad) ||
      !Finite(mount.pitch_down_rad)) {
    return RejectFrame(FrameError::kBadMount, frame.stamp_s, result);
  }

  if (!GeometryMatches(frame, mount)) RebuildGeometry(frame, mount);
  if (labels != nullptr) {
    Accumulate<true>(frame, &result->stats, labels);
  } else {
    Accumulate<false>(frame, &result->stats, nullptr);
  }
  if (result->stats.valid_pixels == 0) {
    const FrameStats stats = result->stats;
    RejectFrame(FrameError::kAllInvalid, frame.stamp_s, result);
    result->stats = stats;
    return;
  }

  result->error = FrameError::kNone;
  result->stamp_s = frame.stamp_s;
  for (int s = 0; s < kProximitySectors; ++s) {
    Evaluate(s, frame.stamp_s, ego, &result->proximity_sectors[static_cast<std::size_t>(s)]);
  }
  for (int k = 0; k < settings_.fine_sector_count; ++k) {
    Evaluate(kProximitySectors + k, frame.stamp_s, ego,
             &result->fine_sectors[static_cast<std::size_t>(k)]);
  }
}

PerceptionResult DepthSectorProcessor::Process(const DepthFrame& frame, const CameraMount& mount,
                                               const EgoMotion& ego) {
  PerceptionResult result;
  Process(frame, mount, ego, &result, nullptr);
  return result;
}

}  // namespace swarmcare::perception
