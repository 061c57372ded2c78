// The paper's home (../shared/paper-setups.md) as scene descriptions, for tests, benchmarks, the
// perception tests and as the reference for the scenario loader. Origin at the lower-left outer
// corner, x right, y up, metres.
#pragma once

#include <array>

#include "swarmcare/common/types.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::world {

// Body sizes of paper-setups.md (robot height is this project's choice: the Kinect sits on top).
inline constexpr double kPaperRobotRadiusM = 0.2;
inline constexpr double kPaperRobotHeightM = 0.4;
inline constexpr double kPaperPersonRadiusM = 0.25;
inline constexpr double kPaperPersonHeightM = 1.7;

// Outer walls 10 × 6; interior wall at x = 5 with a 1.2 m doorway at y ∈ [2.4, 3.6].
SceneDescription PaperHomeDescription();

// The doorway's centre: the via point a random walk through both rooms needs
// (RandomWalkParams::via_points_m), since a straight segment rarely threads the door.
inline constexpr Vec2 kPaperDoorwayCentre{5.0, 3.0};

// The home plus setup h's five tables (three dining, two low); positions are this project's choice
// (the paper gives none): room 1 dining (1.2, 1.2) and (3.5, 4.4), low (3.6, 1.8); room 2 dining
// (6.5, 1.9) turned 90°, low (8.0, 4.5).
SceneDescription SetupHDescription();

// Where this project mounts the Kinect on a robot: on top of the 0.4 m body, 0.1 m ahead of the
// axle, 0.45 m above the floor, tilted 10° down (floor visible from ≈0.73 m ahead).
CameraMount PaperKinectMount();

// A snapshot of setup h: the tables, the person walking towards the doorway, the leader robot 1 m
// behind, the follower 1 m behind the leader (the observer of the benchmarks), and three
// passers-by, two of them in the follower's field of view.
struct SetupHSnapshot {
  Scene scene;
  int person_body_id = -1;
  int leader_body_id = -1;
  int follower_body_id = -1;
  std::array<int, 3> passer_by_body_ids{};
  Pose2D leader_pose;
  Pose2D follower_pose;
};
SetupHSnapshot BuildSetupHSnapshot();

}  // namespace swarmcare::world
