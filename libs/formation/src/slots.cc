#include "swarmcare/formation/slots.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace swarmcare::formation {

std::string_view ShapeName(Shape shape) {
  switch (shape) {
    case Shape::kColumn: return "column";
    case Shape::kWedge: return "wedge";
    case Shape::kLineAbreast: return "line abreast";
  }
  return "?";
}

std::vector<Vec2> FollowerSlotOffsets(Shape shape, int follower_count, double spacing_m) {
  if (follower_count < 0) throw std::invalid_argument("negative follower count");
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("formation spacing must be positive");
  // Each arm of the wedge is 30° off the leader's backward axis (a 60° V).
  const double half_angle = std::numbers::pi / 6.0;
  std::vector<Vec2> offsets;
  offsets.reserve(static_cast<std::size_t>(follower_count));
  for (int k = 1; k <= follower_count; ++k) {
    const double rank = static_cast<double>((k + 1) / 2);
    const double side = k % 2 == 1 ? 1.0 : -1.0;  // odd followers left, even right
    switch (shape) {
      case Shape::kColumn:
        offsets.push_back({-static_cast<double>(k) * spacing_m, 0.0});
        break;
      case Shape::kWedge:
        offsets.push_back({-rank * spacing_m * std::cos(half_angle),
                           side * rank * spacing_m * std::sin(half_angle)});
        break;
      case Shape::kLineAbreast:
        offsets.push_back({0.0, side * rank * spacing_m});
        break;
    }
  }
  return offsets;
}

}  // namespace swarmcare::formation
