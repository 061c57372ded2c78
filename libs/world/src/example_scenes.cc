#include "swarmcare/world/example_scenes.h"

#include <numbers>

namespace swarmcare::world {

SceneDescription PaperHomeDescription() {
  SceneDescription d;
  d.walls = {
      {{0.0, 0.0}, {10.0, 0.0}}, {{10.0, 0.0}, {10.0, 6.0}}, {{10.0, 6.0}, {0.0, 6.0}},
      {{0.0, 6.0}, {0.0, 0.0}},  {{5.0, 0.0}, {5.0, 2.4}},   {{5.0, 3.6}, {5.0, 6.0}},
  };
  return d;
}

SceneDescription SetupHDescription() {
  SceneDescription d = PaperHomeDescription();
  const double quarter = std::numbers::pi / 2.0;
  d.tables = {DiningTable({1.2, 1.2}), DiningTable({3.5, 4.4}), LowTable({3.6, 1.8}),
              DiningTable({6.5, 1.9}, quarter), LowTable({8.0, 4.5})};
  return d;
}

CameraMount PaperKinectMount() {
  CameraMount m;
  m.x_m = 0.1;
  m.z_m = 0.45;
  m.pitch_down_rad = 10.0 * std::numbers::pi / 180.0;
  return m;
}

SetupHSnapshot BuildSetupHSnapshot() {
  SetupHSnapshot s;
  s.scene = Scene(SetupHDescription());
  s.follower_pose = {2.0, 3.0, 0.0};
  s.leader_pose = {3.0, 3.15, 0.0};
  s.person_body_id = s.scene.AddCylinder(BodyKind::kPerson, {4.0, 3.0}, kPaperPersonRadiusM,
                                         kPaperPersonHeightM);
  s.scene.SetCylinderState(s.person_body_id, {4.0, 3.0}, {0.5, 0.0});
  s.leader_body_id = s.scene.AddCylinder(BodyKind::kRobot, {s.leader_pose.x_m, s.leader_pose.y_m},
                                         kPaperRobotRadiusM, kPaperRobotHeightM);
  s.follower_body_id = s.scene.AddCylinder(
      BodyKind::kRobot, {s.follower_pose.x_m, s.follower_pose.y_m}, kPaperRobotRadiusM,
      kPaperRobotHeightM);
  const Vec2 passers[3] = {{2.8, 2.45}, {6.1, 3.3}, {8.6, 2.8}};
  const Vec2 velocities[3] = {{0.0, 1.0}, {-1.0, 0.0}, {0.0, -0.9}};
  for (int i = 0; i < 3; ++i) {
    s.passer_by_body_ids[i] = s.scene.AddCylinder(BodyKind::kPasserBy, passers[i],
                                                  kPaperPersonRadiusM, kPaperPersonHeightM);
    s.scene.SetCylinderState(s.passer_by_body_ids[i], passers[i], velocities[i]);
  }
  return s;
}

}  // namespace swarmcare::world
