// Helpers shared by the loader, the setup conversion and the families (not installed).
#pragma once

#include <string>
#include <vector>

#include "swarmcare/common/types.h"
#include "swarmcare/scenario/scenario.pb.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::scenario::detail {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

inline Vec2 ToVec(const Point& p) { return {p.x_m(), p.y_m()}; }

world::TableSpec TableSpecOf(const Table& table);
world::BoxSpec BoxSpecOf(const Box& box);
// Walls, tables, boxes in file order: body id i is walls[i], then tables, then boxes.
world::SceneDescription SceneDescriptionOf(const Scenario& scenario);
// "room.walls[3]", "tables[1]", "boxes[0]" for a body id of SceneDescriptionOf's scene.
std::string BodyName(const Scenario& scenario, int body_id);

// Where and facing where the person starts (path: towards waypoint 1; random walk: +x).
Pose2D PersonStartPose(const Scenario& scenario);
// Explicit team.robots, or the formation slots around the person's start.
std::vector<Pose2D> RobotStartPoses(const Scenario& scenario);

// The walls' bounding box.
struct Bounds {
  Vec2 min_m;
  Vec2 max_m;
};
Bounds RoomBounds(const Scenario& scenario);

}  // namespace swarmcare::scenario::detail

#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/pedestrians.h"

namespace swarmcare::scenario::detail {
world::RandomWalkParams RandomWalkParamsOf(const Person& person);
world::KinectModel KinectModelOf(const Scenario& scenario);
}  // namespace swarmcare::scenario::detail
