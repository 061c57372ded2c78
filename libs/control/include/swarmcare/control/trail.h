// The path a target has walked, for a "trail" slot: the point `distance` behind the target's
// current position measured along its own path. Following it, a leader walks where the person
// walked (no corner cutting, no lateral offset: the ripple of paper-setups.md measures exactly
// that deviation) instead of aiming straight at the person. Points closer than min_spacing_m to
// the previous one are not stored; the trail keeps max_length_m of path.
#pragma once

#include <deque>
#include <optional>

#include "swarmcare/common/types.h"

namespace swarmcare::control {

class Trail {
 public:
  explicit Trail(double max_length_m = 20.0, double min_spacing_m = 0.02);

  void Add(Vec2 point);
  void Clear();

  struct Point {
    Vec2 position;
    double heading_rad = 0.0;  // direction of travel along the trail there
  };
  // The point `distance_m` behind the newest point along the trail; empty while the trail is
  // shorter than that.
  std::optional<Point> PointBehind(double distance_m) const;
  double length_m() const { return length_m_; }
  // All the path ever added (since the last Clear), also what max_length_m dropped: a point's
  // odometer_m() - distance-behind stays fixed as the trail grows.
  double odometer_m() const { return odometer_m_; }
  // Of the part of the trail between min_behind_m and max_behind_m behind the newest point, the
  // point nearest to p: its distance behind the newest point along the trail. Empty for a trail
  // with fewer than two points or nothing in that part.
  std::optional<double> NearestDistanceBehind(Vec2 p, double min_behind_m, double max_behind_m) const;

 private:
  double max_length_m_, min_spacing_m_;
  std::deque<Vec2> points_;
  double length_m_ = 0.0;
  double odometer_m_ = 0.0;
};

}  // namespace swarmcare::control
