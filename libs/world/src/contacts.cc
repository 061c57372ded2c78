#include "swarmcare/world/contacts.h"

#include "swarmcare/world/geometry.h"

namespace swarmcare::world {

ClearanceResult Clearance(const Scene& scene, const BodyDisc& body, KindMask kinds) {
  ClearanceResult best;
  for (const Primitive& p : scene.primitives()) {
    if (p.body_id == body.self_body_id || (kinds & MaskOf(p.kind)) == 0) continue;
    if (!(p.z_min_m < body.z_max_m && body.z_min_m < p.z_max_m)) continue;  // heights miss
    Vec2 closest;
    const double clearance = SignedDistance(body.centre_m, p, &closest) - body.radius_m;
    if (clearance < best.clearance_m) {
      best.clearance_m = clearance;
      best.body_id = p.body_id;
      best.kind = p.kind;
      best.closest_point_m = closest;
    }
  }
  best.collision = best.clearance_m < 0.0;
  return best;
}

}  // namespace swarmcare::world
