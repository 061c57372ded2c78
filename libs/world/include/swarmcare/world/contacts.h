// Exact clearance and collision between a body (a vertical cylinder: robot, person) and the scene.
//
// Clearance is the signed distance between the body's disc boundary and the nearest footprint of a
// primitive whose height range overlaps the body's (open intervals: touching heights do not count).
// So a robot 0.4 m tall meets table legs and low tables but passes under a table top at 0.70 m.
// Negative clearance = penetration depth; collision = clearance < 0 (touching is not a collision).
#pragma once

#include <limits>

#include "swarmcare/common/types.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::world {

struct BodyDisc {
  Vec2 centre_m;
  double radius_m = 0.2;
  double z_min_m = 0.0;
  double z_max_m = 0.4;
  int self_body_id = -1;  // this body's own id in the scene, skipped (−1: none)
};

struct ClearanceResult {
  double clearance_m = std::numeric_limits<double>::infinity();
  int body_id = -1;  // the closest body, −1 if nothing qualifies
  BodyKind kind = BodyKind::kWall;
  Vec2 closest_point_m;  // on the closest body's footprint boundary
  bool collision = false;
};

// Closest body of a kind in `kinds` (default: everything) to the disc.
ClearanceResult Clearance(const Scene& scene, const BodyDisc& body, KindMask kinds = kAllKinds);

// True if the disc overlaps any body of a kind in `kinds`.
inline bool InCollision(const Scene& scene, const BodyDisc& body, KindMask kinds = kAllKinds) {
  return Clearance(scene, body, kinds).collision;
}

}  // namespace swarmcare::world
