#include "swarmcare/control/trail.h"

#include <cmath>

namespace swarmcare::control {

Trail::Trail(double max_length_m, double min_spacing_m)
    : max_length_m_(max_length_m), min_spacing_m_(min_spacing_m) {}

void Trail::Clear() {
  points_.clear();
  length_m_ = 0.0;
}

void Trail::Add(Vec2 p) {
  if (!points_.empty()) {
    const double step = Norm(p - points_.back());
    if (step < min_spacing_m_) return;
    length_m_ += step;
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

}  // namespace swarmcare::control
