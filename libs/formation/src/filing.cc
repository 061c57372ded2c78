#include "swarmcare/formation/filing.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmcare::formation {

FilingPlan::FilingPlan(const std::vector<Vec2>& follower_offsets) : offsets_(follower_offsets) {
  double nearest_m = std::numeric_limits<double>::infinity();
  for (const Vec2& o : offsets_) nearest_m = std::min(nearest_m, std::hypot(o.x, o.y));
  if (std::isfinite(nearest_m)) column_spacing_m_ = std::max(kMinColumnSpacingM, nearest_m);
  for (std::size_t i = 0; i < offsets_.size(); ++i) {
    depth_phase_m_ = std::max(depth_phase_m_, std::abs(column_depth_m(i) + offsets_[i].x));
    side_phase_m_ = std::max(side_phase_m_, std::abs(offsets_[i].y));
  }
}

double FilingPlan::column_depth_m(std::size_t follower) const {
  return static_cast<double>(follower + 1) * column_spacing_m_;
}

double FilingPlan::needed_width_m(double body_radius_m, double margin_m) const {
  double widest_left_m = 0.0, widest_right_m = 0.0;
  for (const Vec2& o : offsets_) {
    widest_left_m = std::max(widest_left_m, o.y);
    widest_right_m = std::max(widest_right_m, -o.y);
  }
  return widest_left_m + widest_right_m + 2.0 * (body_radius_m + margin_m);
}

Vec2 FilingPlan::OffsetAt(std::size_t follower, double progress_m) const {
  const Vec2 formation = offsets_.at(follower);
  const double p = std::clamp(progress_m, 0.0, full_progress_m());
  // Phase 1: depth moves towards the column place, by at most p.
  const double from_depth_m = -formation.x, to_depth_m = column_depth_m(follower);
  const double depth_step_m = std::min(std::abs(to_depth_m - from_depth_m), p);
  const double depth_m = from_depth_m + std::copysign(depth_step_m, to_depth_m - from_depth_m);
  // Phase 2: the side offset shrinks once every follower has its depth.
  const double side_step_m = std::max(0.0, p - depth_phase_m_);
  const double side_m = std::copysign(std::max(0.0, std::abs(formation.y) - side_step_m), formation.y);
  return {-depth_m, side_m};
}

}  // namespace swarmcare::formation
