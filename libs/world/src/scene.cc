#include "swarmcare/world/scene.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "swarmcare/world/geometry.h"

namespace swarmcare::world {

const char* BodyKindName(BodyKind kind) {
  switch (kind) {
    case BodyKind::kWall: return "wall";
    case BodyKind::kTable: return "table";
    case BodyKind::kBox: return "box";
    case BodyKind::kPerson: return "person";
    case BodyKind::kPasserBy: return "passer-by";
    case BodyKind::kRobot: return "robot";
  }
  return "unknown";
}

TableSpec DiningTable(Vec2 centre_m, double yaw_rad) {
  TableSpec t;
  t.centre_m = centre_m;
  t.yaw_rad = yaw_rad;
  return t;
}

TableSpec LowTable(Vec2 centre_m, double yaw_rad) {
  TableSpec t;
  t.centre_m = centre_m;
  t.yaw_rad = yaw_rad;
  t.height_m = 0.3;
  t.solid = true;
  return t;
}

namespace {
void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("swarmcare::world::Scene: " + what);
}
bool Finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
}  // namespace

Scene::Scene(const SceneDescription& description) {
  for (const WallSpec& w : description.walls) AddWall(w.a_m, w.b_m, description.wall_height_m);
  for (const TableSpec& t : description.tables) AddTable(t);
  for (const BoxSpec& b : description.boxes) AddBox(b);
}

int Scene::BeginBody(BodyKind kind) {
  const int id = body_count();
  body_first_.push_back(static_cast<int>(primitives_.size()));
  body_count_.push_back(0);
  body_kind_.push_back(kind);
  return id;
}

void Scene::AddPrismPrimitive(int body_id, BodyKind kind, Vec2 centre, double length_m,
                              double width_m, double yaw_rad, double z_min_m, double z_max_m) {
  Require(Finite(centre) && std::isfinite(yaw_rad), "non-finite prism pose");
  Require(length_m > 0.0 && width_m > 0.0, "prism sizes must be > 0");
  Require(z_max_m > z_min_m, "prism height range must be non-empty");
  Primitive p;
  p.body_id = body_id;
  p.kind = kind;
  p.shape = ShapeType::kRectangle;
  p.a = centre;
  p.axis = {std::cos(yaw_rad), std::sin(yaw_rad)};
  p.half_length_m = 0.5 * length_m;
  p.half_width_m = 0.5 * width_m;
  p.z_min_m = z_min_m;
  p.z_max_m = z_max_m;
  primitives_.push_back(p);
  ++body_count_[body_id];
}

int Scene::AddWall(Vec2 a_m, Vec2 b_m, double height_m) {
  Require(Finite(a_m) && Finite(b_m), "non-finite wall end");
  Require(Norm(b_m - a_m) > 0.0, "zero-length wall");
  Require(height_m > 0.0, "wall height must be > 0");
  const int id = BeginBody(BodyKind::kWall);
  Primitive p;
  p.body_id = id;
  p.kind = BodyKind::kWall;
  p.shape = ShapeType::kSegment;
  p.a = a_m;
  p.b = b_m;
  p.z_min_m = 0.0;
  p.z_max_m = height_m;
  primitives_.push_back(p);
  ++body_count_[id];
  return id;
}

int Scene::AddTable(const TableSpec& t) {
  Require(t.length_m > 0.0 && t.width_m > 0.0 && t.height_m > 0.0, "table sizes must be > 0");
  const int id = BeginBody(BodyKind::kTable);
  if (t.solid) {
    AddPrismPrimitive(id, BodyKind::kTable, t.centre_m, t.length_m, t.width_m, t.yaw_rad, 0.0,
                      t.height_m);
    return id;
  }
  Require(t.top_thickness_m > 0.0 && t.top_thickness_m < t.height_m, "table top thickness");
  Require(t.leg_size_m > 0.0 && t.leg_inset_m >= 0.0 &&
              2.0 * (t.leg_inset_m + t.leg_size_m) <= std::min(t.length_m, t.width_m),
          "table legs must fit under the top");
  const double leg_top_m = t.height_m - t.top_thickness_m;
  AddPrismPrimitive(id, BodyKind::kTable, t.centre_m, t.length_m, t.width_m, t.yaw_rad, leg_top_m,
                    t.height_m);
  const Vec2 axis{std::cos(t.yaw_rad), std::sin(t.yaw_rad)};
  const Vec2 perp{-axis.y, axis.x};
  const double du = 0.5 * t.length_m - t.leg_inset_m - 0.5 * t.leg_size_m;
  const double dv = 0.5 * t.width_m - t.leg_inset_m - 0.5 * t.leg_size_m;
  for (const double su : {-1.0, 1.0}) {
    for (const double sv : {-1.0, 1.0}) {
      AddPrismPrimitive(id, BodyKind::kTable, t.centre_m + (su * du) * axis + (sv * dv) * perp,
                        t.leg_size_m, t.leg_size_m, t.yaw_rad, 0.0, leg_top_m);
    }
  }
  return id;
}

int Scene::AddBox(const BoxSpec& box, BodyKind kind) {
  Require(kind == BodyKind::kBox || kind == BodyKind::kTable, "a box is of kind box or table");
  const int id = BeginBody(kind);
  AddPrismPrimitive(id, kind, box.centre_m, box.length_m, box.width_m, box.yaw_rad, box.z_min_m,
                    box.z_max_m);
  return id;
}

int Scene::AddCylinder(BodyKind kind, Vec2 centre_m, double radius_m, double height_m) {
  Require(kind == BodyKind::kPerson || kind == BodyKind::kPasserBy || kind == BodyKind::kRobot,
          "cylinders are people or robots");
  Require(Finite(centre_m), "non-finite cylinder centre");
  Require(radius_m > 0.0 && height_m > 0.0, "cylinder radius and height must be > 0");
  const int id = BeginBody(kind);
  Primitive p;
  p.body_id = id;
  p.kind = kind;
  p.shape = ShapeType::kCircle;
  p.a = centre_m;
  p.radius_m = radius_m;
  p.z_min_m = 0.0;
  p.z_max_m = height_m;
  primitives_.push_back(p);
  ++body_count_[id];
  return id;
}

void Scene::SetCylinderState(int body_id, Vec2 centre_m, Vec2 velocity_mps) {
  Require(body_id >= 0 && body_id < body_count(), "no body " + std::to_string(body_id));
  Primitive& p = primitives_[body_first_[body_id]];
  Require(p.shape == ShapeType::kCircle, "body " + std::to_string(body_id) + " is not a cylinder");
  Require(Finite(centre_m) && Finite(velocity_mps), "non-finite cylinder state");
  p.a = centre_m;
  p.velocity_mps = velocity_mps;
}

const Primitive& Scene::Cylinder(int body_id) const {
  Require(body_id >= 0 && body_id < body_count(), "no body " + std::to_string(body_id));
  const Primitive& p = primitives_[body_first_[body_id]];
  Require(p.shape == ShapeType::kCircle, "body " + std::to_string(body_id) + " is not a cylinder");
  return p;
}

BodyKind Scene::body_kind(int body_id) const {
  Require(body_id >= 0 && body_id < body_count(), "no body " + std::to_string(body_id));
  return body_kind_[body_id];
}

std::span<const Primitive> Scene::BodyPrimitives(int body_id) const {
  Require(body_id >= 0 && body_id < body_count(), "no body " + std::to_string(body_id));
  return {primitives_.data() + body_first_[body_id], static_cast<std::size_t>(body_count_[body_id])};
}

RayHit Scene::CastRay(Vec2 origin_m, Vec2 direction, double height_m, double max_range_m,
                      int exclude_body_id, KindMask kinds) const {
  RayHit best;
  const double length = Norm(direction);
  if (!(length > 0.0)) return best;
  const Vec2 unit = (1.0 / length) * direction;
  double best_t = max_range_m;
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& p = primitives_[i];
    if (p.body_id == exclude_body_id || height_m < p.z_min_m || height_m > p.z_max_m ||
        (kinds & MaskOf(p.kind)) == 0) {
      continue;
    }
    const double t = RayPrimitive(origin_m, unit, p);
    if (t <= best_t) {
      best_t = t;
      best.hit = true;
      best.range_m = t;
      best.body_id = p.body_id;
      best.kind = p.kind;
      best.primitive_index = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace swarmcare::world
