// The 2.5-D world a simulated team lives in: every body is a vertical prism, a 2-D footprint
// (segment, oriented rectangle or circle) extruded over a height range [z_min_m, z_max_m].
//
// - Walls: segments of zero thickness, full height (SceneDescription::wall_height_m).
// - Tables: a dining table is a top slab (default 0.70–0.75 m) on four square legs, so a proximity
//   ray at 0.1 m passes between the legs while the Kinect sees the top; a low table (0.3 m, the
//   person steps over it) is one solid box. Boxes are generic prisms.
// - People (the rehabilitee, passers-by) and robots: vertical cylinders that move; their centre and
//   velocity are updated every tick with SetCylinderState.
//
// A body (one id, one kind) may consist of several primitives (a dining table has five); its
// primitives are stored contiguously. Body ids are dense, starting at 0, in the order of creation.
//
// Convention for closed shapes (rectangles, circles): a ray that starts inside the footprint does not
// see that footprint's vertical sides (back faces are not visible). This is what lets a sensor or a
// camera mounted inside its own robot's body cylinder look out of it.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "swarmcare/common/types.h"

namespace swarmcare::world {

enum class BodyKind : std::uint8_t { kWall, kTable, kBox, kPerson, kPasserBy, kRobot };
inline constexpr int kBodyKindCount = 6;
const char* BodyKindName(BodyKind kind);

// Bit mask over body kinds, for queries restricted to some kinds (e.g. "clearance to any person").
using KindMask = std::uint32_t;
constexpr KindMask MaskOf(BodyKind kind) { return KindMask{1} << static_cast<int>(kind); }
inline constexpr KindMask kAllKinds = (KindMask{1} << kBodyKindCount) - 1;
inline constexpr KindMask kPeopleKinds = MaskOf(BodyKind::kPerson) | MaskOf(BodyKind::kPasserBy);

enum class ShapeType : std::uint8_t { kSegment, kRectangle, kCircle };

// One vertical prism. Which fields are used depends on `shape`:
// segment: a (start), b (end); rectangle: a (centre), axis (unit vector along its length),
// half_length_m, half_width_m; circle: a (centre), radius_m, velocity_mps (for moving bodies).
struct Primitive {
  int body_id = -1;
  BodyKind kind = BodyKind::kWall;
  ShapeType shape = ShapeType::kSegment;
  Vec2 a;
  Vec2 b;
  Vec2 axis{1.0, 0.0};
  double half_length_m = 0.0;
  double half_width_m = 0.0;
  double radius_m = 0.0;
  Vec2 velocity_mps;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

// What a walking person cannot pass: a wall, or a body taller than she steps over (low tables she
// steps over). The one rule of her walk planner, her walker and the metrics' check of her walk.
inline bool PersonCannotStepOver(const Primitive& q, double step_over_height_m) {
  return q.kind == BodyKind::kWall || q.z_max_m > step_over_height_m;
}

// ---- Scene description: plain vectors that a scenario loader fills in --------------------------

struct WallSpec {
  Vec2 a_m;
  Vec2 b_m;
};

// A table. solid = false: top slab [height − top_thickness, height] on four legs of leg_size square
// whose outer faces are leg_inset inside the top's edges; solid = true: one box [0, height].
struct TableSpec {
  Vec2 centre_m;
  double length_m = 1.2;
  double width_m = 0.6;
  double yaw_rad = 0.0;
  double height_m = 0.75;
  bool solid = false;
  double top_thickness_m = 0.05;
  double leg_size_m = 0.05;
  double leg_inset_m = 0.05;
};

// A generic obstacle: an oriented rectangle extruded over [z_min_m, z_max_m].
struct BoxSpec {
  Vec2 centre_m;
  double length_m = 0.5;
  double width_m = 0.5;
  double yaw_rad = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.5;
};

struct SceneDescription {
  double wall_height_m = 2.5;
  std::vector<WallSpec> walls;
  std::vector<TableSpec> tables;
  std::vector<BoxSpec> boxes;
};

// The paper-setups.md tables: dining 1.2 × 0.6 × 0.75 on legs; low 1.2 × 0.6 × 0.3, solid.
TableSpec DiningTable(Vec2 centre_m, double yaw_rad = 0.0);
TableSpec LowTable(Vec2 centre_m, double yaw_rad = 0.0);

// Result of a horizontal ray cast.
struct RayHit {
  bool hit = false;
  double range_m = std::numeric_limits<double>::infinity();
  int body_id = -1;
  BodyKind kind = BodyKind::kWall;
  int primitive_index = -1;
};

class Scene {
 public:
  Scene() = default;
  // Builds the static geometry of a description. Throws std::invalid_argument on a malformed spec
  // (non-positive sizes, empty height ranges, zero-length walls).
  explicit Scene(const SceneDescription& description);

  // Each returns the new body's id. Throw std::invalid_argument on malformed input.
  int AddWall(Vec2 a_m, Vec2 b_m, double height_m);
  int AddTable(const TableSpec& table);
  int AddBox(const BoxSpec& box, BodyKind kind = BodyKind::kBox);
  int AddCylinder(BodyKind kind, Vec2 centre_m, double radius_m, double height_m);

  // Moves a cylinder body (person, passer-by, robot). Throws std::invalid_argument if body_id is not
  // a cylinder of this scene.
  void SetCylinderState(int body_id, Vec2 centre_m, Vec2 velocity_mps = {});
  const Primitive& Cylinder(int body_id) const;

  int body_count() const { return static_cast<int>(body_first_.size()); }
  BodyKind body_kind(int body_id) const;
  std::span<const Primitive> BodyPrimitives(int body_id) const;
  const std::vector<Primitive>& primitives() const { return primitives_; }

  // Nearest hit of a horizontal ray from origin along direction (need not be unit; range_m is in
  // metres along the ray either way) at height height_m, among primitives whose height range
  // contains height_m and whose kind is in `kinds`, skipping body exclude_body_id. Hits beyond
  // max_range_m are reported as no hit.
  RayHit CastRay(Vec2 origin_m, Vec2 direction, double height_m, double max_range_m,
                 int exclude_body_id = -1, KindMask kinds = kAllKinds) const;

 private:
  int BeginBody(BodyKind kind);
  void AddPrismPrimitive(int body_id, BodyKind kind, Vec2 centre, double length_m, double width_m,
                         double yaw_rad, double z_min_m, double z_max_m);

  std::vector<Primitive> primitives_;
  std::vector<int> body_first_;   // first primitive index of each body
  std::vector<int> body_count_;   // number of primitives of each body
  std::vector<BodyKind> body_kind_;
};

}  // namespace swarmcare::world
