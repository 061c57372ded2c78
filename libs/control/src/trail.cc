#include "swarmcare/control/trail.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::control {

Trail::Trail(double max_length_m, double min_spacing_m)
    : max_length_m_(max_length_m), min_spacing_m_(min_spacing_m) {}

void Trail::Clear() {
  points_.clear();
  length_m_ = 0.0;
  odometer_m_ = 0.0;
}

void Trail::Add(Vec2 p) {
  if (!points_.empty()) {
    const double step = Norm(p - points_.back());
    if (step < min_spacing_m_) return;
    length_m_ += step;
    odometer_m_ += step;
  }
  points_.push_back(p);
  while (points_.size() > 2 && length_m_ - Norm(points_[1] - points_[0]) > max_length_m_) {
    length_m_ -= Norm(points_[1] - points_[0]);
    points_.pop_front();
  }
}

std::optional<Trail::Point> Trail::PointBehind(double distance_m) const {
  if (points_.size() < 2 || length_m_ < distance_m) return std::nullopt;
  double remaining = distance_m;
  for (std::size_t i = points_.size() - 1; i > 0; --i) {
    const Vec2 a = points_[i - 1], b = points_[i];
    const double segment = Norm(b - a);
    if (segment >= remaining) {
      const double f = segment > 0.0 ? remaining / segment : 0.0;
      return Point{b - f * (b - a), std::atan2(b.y - a.y, b.x - a.x)};
    }
    remaining -= segment;
  }
  return std::nullopt;
}

std::optional<double> Trail::NearestDistanceBehind(Vec2 p, double min_behind_m, double max_behind_m) const {
  std::optional<double> best_behind_m;
  double best_gap_m = 0.0;
  double behind_b_m = 0.0;  // distance of segment end b behind the newest point
  for (std::size_t i = points_.size(); i-- > 1;) {
    const Vec2 a = points_[i - 1], b = points_[i];
    const double segment = Norm(b - a);
    const double behind_a_m = behind_b_m + segment;
    if (behind_b_m > max_behind_m) break;
    if (behind_a_m >= min_behind_m && segment > 0.0) {
      // Projection of p onto the segment, limited to the part inside [min_behind, max_behind].
      // (t: 0 at a, 1 at b; the distance behind is behind_a_m - t * segment.)
      const double t_high = std::clamp((behind_a_m - min_behind_m) / segment, 0.0, 1.0);
      const double t_low = std::clamp((behind_a_m - max_behind_m) / segment, 0.0, 1.0);
      const double t = std::clamp(Dot(p - a, b - a) / (segment * segment), t_low, t_high);
      const double gap_m = Norm(p - (a + t * (b - a)));
      if (!best_behind_m || gap_m < best_gap_m) {
        best_gap_m = gap_m;
        best_behind_m = behind_a_m - t * segment;
      }
    }
    behind_b_m = behind_a_m;
  }
  return best_behind_m;
}

}  // namespace swarmcare::control
