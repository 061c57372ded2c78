// The local-minimum escape (local_minimum_escape.h) in closed loop: controller at 100 Hz, plant
// (eq 1-4) RK4 at 1 kHz, the four proximity rangers ray-cast noiselessly against a world::Scene
// (the paper's front-corner layout, 0.04-0.8 m, mounted 0.1 m high). The same loop checks the
// following law's yield to the side sensors (following_law.h, YieldToSideObstacle).
#include "swarmcare/control/local_minimum_escape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "swarmcare/control/controller.h"
#include "swarmcare/dynamics/plant.h"
#include "swarmcare/world/contacts.h"
#include "swarmcare/world/scene.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::control {
namespace {

constexpr double kFar = std::numeric_limits<double>::infinity();
constexpr double kBodyRadius = 0.2;

// deploy/config/robot_default.pbtxt's values (ControllerParams' defaults are the same elsewhere).
ControllerParams Params(EscapeMethod method) {
  ControllerParams p;
  p.body = {10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5};
  p.proximity = PaperProximityLayout(0.14);
  p.escape.method = method;
  return p;
}

world::ProximityModel Rangers() {
  world::ProximityModel m;
  m.layout = PaperProximityLayout(0.14);
  m.min_range_m = 0.04;
  m.max_range_m = 0.8;
  m.relative_sigma = 0.0;
  return m;
}

// One robot in a static scene.
struct Loop {
  Loop(const ControllerParams& p, const world::Scene* s, Pose2D start)
      : params(p), controller(p), scene(s), sensors(Rangers(), 1) {
    plant.x_m = start.x_m;
    plant.y_m = start.y_m;
    plant.heading_rad = start.heading_rad;
  }
  Pose2D pose() const { return {plant.x_m, plant.y_m, plant.heading_rad}; }
  std::array<double, 4> Ranges() const {
    std::array<double, 4> d{kFar, kFar, kFar, kFar};
    const world::ProximityReadings r = sensors.ReadNoiseless(*scene, pose(), -1);
    for (int i = 0; i < 4; ++i)
      if (r[static_cast<std::size_t>(i)].valid) d[static_cast<std::size_t>(i)] = r[static_cast<std::size_t>(i)].range_m;
    return d;
  }
  ControlOutputs Step(const FollowTarget& target) {
    ControlInputs in;
    in.pose = pose();
    in.measured_wheel_rates = {plant.wheel_rate_right_radps, plant.wheel_rate_left_radps};
    in.obstacle_distance_m = Ranges();
    if (with_approach_rates) {
      // ḋ1, ḋ2 by backward difference over one control period (what the obstacle fusion does
      // with the front readings); an echo appearing or vanishing counts as no approach.
      for (int i = 0; i < 2; ++i) {
        const double now = in.obstacle_distance_m[static_cast<std::size_t>(i + 1)];
        const double before = previous_ranges[static_cast<std::size_t>(i + 1)];
        in.approach_rate_mps[static_cast<std::size_t>(i)] =
            std::isfinite(now) && std::isfinite(before) ? (now - before) / params.control_period_s : 0.0;
      }
      previous_ranges = in.obstacle_distance_m;
    }
    in.target = target;
    in.detour_allowed = detour_allowed;
    const ControlOutputs out = controller.Step(in, ControlMode::kFollow);
    for (int i = 0; i < 10; ++i) plant = dynamics::StepPlant(plant, out.voltages, params.body, 0.001);
    min_clearance_m = std::min(min_clearance_m,
                               world::Clearance(*scene, {{plant.x_m, plant.y_m}, kBodyRadius, 0.0, 0.45}).clearance_m);
    return out;
  }
  double Speed() const {
    return dynamics::BodyVelocityFromWheels(plant.wheel_rate_right_radps, plant.wheel_rate_left_radps,
                                            params.body).speed_mps;
  }
  ControllerParams params;
  Controller controller;
  const world::Scene* scene;
  world::ProximitySensors sensors;
  dynamics::PlantState plant;
  double min_clearance_m = kFar;
  bool with_approach_rates = false;  // F2 (eq 8) from the ranges; off: ḋ = 0
  bool detour_allowed = true;
  std::array<double, 4> previous_ranges{kFar, kFar, kFar, kFar};
};

// A wide low box (0.3 m high, the person could step over it) straight across the way:
//
//        y
//        ^     +--+
//        |     |  |  1.6 m wide, 0.6 m deep, x ∈ [1.2, 1.8]
//   robot o--> |  |        x slot (3, 0)
//        |     |  |
//              +--+
world::Scene LowBoxScene() {
  world::Scene scene;
  world::BoxSpec box;
  box.centre_m = {1.5, 0.0};
  box.length_m = 0.6;
  box.width_m = 1.6;
  box.z_max_m = 0.3;
  scene.AddBox(box);
  return scene;
}

constexpr Vec2 kSlotBehindTheBox{3.0, 0.0};

double DistanceToSlot(const Loop& loop) {
  return Norm(kSlotBehindTheBox - Vec2{loop.plant.x_m, loop.plant.y_m});
}

TEST(LocalMinimumEscape, ThePrintedLawStallsInFrontOfAWideLowBox) {
  const world::Scene scene = LowBoxScene();
  Loop loop(Params(EscapeMethod::kNone), &scene, {0.0, 0.0, 0.0});
  for (int k = 0; k < 2000; ++k) loop.Step({kSlotBehindTheBox, 0.0, 0.0});  // 20 s
  // In front of the box, at rest, facing it, 1.2 m short of the slot: a local minimum.
  EXPECT_LT(loop.plant.x_m, 1.2 - kBodyRadius);
  EXPECT_GT(loop.plant.x_m, 0.5);
  EXPECT_NEAR(loop.plant.y_m, 0.0, 1e-6);
  EXPECT_NEAR(loop.plant.heading_rad, 0.0, 1e-6);
  EXPECT_LT(std::abs(loop.Speed()), 0.01);
  EXPECT_GT(DistanceToSlot(loop), 1.5);
  EXPECT_GT(loop.min_clearance_m, 0.0);
  EXPECT_FALSE(loop.controller.escape().detouring());
  EXPECT_EQ(loop.controller.escape().detours_started, 0);
}

TEST(LocalMinimumEscape, BoundaryFollowingGetsRoundTheBoxToTheSlot) {
  const world::Scene scene = LowBoxScene();
  Loop loop(Params(EscapeMethod::kBoundaryFollowing), &scene, {0.0, 0.0, 0.0});
  double first_detour_s = -1.0, reached_s = -1.0, max_lateral_m = 0.0;
  for (int k = 0; k < 3000 && reached_s < 0.0; ++k) {  // at most 30 s
    const ControlOutputs out = loop.Step({kSlotBehindTheBox, 0.0, 0.0});
    if (out.escape.detouring() && first_detour_s < 0.0) first_detour_s = k * 0.01;
    max_lateral_m = std::max(max_lateral_m, std::abs(loop.plant.y_m));
    if (DistanceToSlot(loop) < 0.3) reached_s = k * 0.01;
  }
  ASSERT_GT(reached_s, 0.0) << "stuck at (" << loop.plant.x_m << ", " << loop.plant.y_m << ")";
  EXPECT_GT(first_detour_s, 1.0);  // blocked first: the printed law ran until the stall
  EXPECT_LT(reached_s, 25.0);
  EXPECT_GT(max_lateral_m, 0.8 + kBodyRadius);  // it went round the box's end, not through it
  EXPECT_GT(loop.min_clearance_m, 0.05);        // never touched it
  EXPECT_EQ(loop.controller.escape().detours_given_up, 0);
  std::printf("box: detour from %.2f s, slot reached after %.2f s, min clearance %.3f m, widest %.2f m\n",
              first_detour_s, reached_s, loop.min_clearance_m, max_lateral_m);
}

// A target without detour (ControlInputs::detour_allowed = false: a robot making room for the
// rehabilitee) gets the printed law bit for bit, and a detour under way ends on the next step.
TEST(LocalMinimumEscape, ATargetWithoutDetourGetsThePrintedLaw) {
  const world::Scene scene = LowBoxScene();
  Loop printed(Params(EscapeMethod::kNone), &scene, {0.0, 0.0, 0.0});
  Loop without(Params(EscapeMethod::kBoundaryFollowing), &scene, {0.0, 0.0, 0.0});
  without.detour_allowed = false;
  for (int k = 0; k < 2000; ++k) {  // 20 s: the printed law stalls in front of the box
    const ControlOutputs a = printed.Step({kSlotBehindTheBox, 0.0, 0.0});
    const ControlOutputs b = without.Step({kSlotBehindTheBox, 0.0, 0.0});
    ASSERT_EQ(a.voltages.right_v, b.voltages.right_v) << "step " << k;
    ASSERT_EQ(a.voltages.left_v, b.voltages.left_v) << "step " << k;
    ASSERT_FALSE(b.escape.detouring()) << "step " << k;
  }
  EXPECT_EQ(without.controller.escape().detours_started, 0);

  Loop with(Params(EscapeMethod::kBoundaryFollowing), &scene, {0.0, 0.0, 0.0});
  int k = 0;
  while (k < 1000 && !with.Step({kSlotBehindTheBox, 0.0, 0.0}).escape.detouring()) ++k;
  ASSERT_LT(k, 1000) << "no detour within 10 s";
  with.detour_allowed = false;
  EXPECT_FALSE(with.Step({kSlotBehindTheBox, 0.0, 0.0}).escape.detouring());
}

TEST(LocalMinimumEscape, TheSameRunTwiceIsBitIdentical) {
  const world::Scene scene = LowBoxScene();
  std::vector<double> trajectories[2];
  for (auto& trajectory : trajectories) {
    Loop loop(Params(EscapeMethod::kBoundaryFollowing), &scene, {0.0, 0.05, 0.02});
    for (int k = 0; k < 1500; ++k) {
      const ControlOutputs out = loop.Step({kSlotBehindTheBox, 0.0, 0.0});
      trajectory.insert(trajectory.end(), {loop.plant.x_m, loop.plant.y_m, loop.plant.heading_rad,
                                           out.voltages.right_v, static_cast<double>(out.escape.phase)});
    }
  }
  ASSERT_EQ(trajectories[0].size(), trajectories[1].size());
  for (std::size_t i = 0; i < trajectories[0].size(); ++i)
    ASSERT_EQ(trajectories[0][i], trajectories[1][i]) << "at " << i;
}

// The escape on and off, the same inputs: every output equal to 1e-12, and it never engaged.
void ExpectPrintedLaw(const world::Scene& scene, Pose2D start, const std::vector<FollowTarget>& targets) {
  Loop printed(Params(EscapeMethod::kNone), &scene, start);
  Loop escape(Params(EscapeMethod::kBoundaryFollowing), &scene, start);
  double worst = 0.0;
  bool saw_obstacle = false;
  for (const FollowTarget& target : targets) {
    const ControlOutputs a = printed.Step(target);
    const ControlOutputs b = escape.Step(target);
    ASSERT_FALSE(b.escape.detouring());
    for (double s : a.shape_values) saw_obstacle = saw_obstacle || s > 0.0;
    worst = std::max({worst, std::abs(a.voltages.right_v - b.voltages.right_v),
                      std::abs(a.voltages.left_v - b.voltages.left_v),
                      std::abs(a.reference.speed_mps - b.reference.speed_mps),
                      std::abs(a.reference.turn_rate_radps - b.reference.turn_rate_radps),
                      std::abs(printed.plant.x_m - escape.plant.x_m),
                      std::abs(printed.plant.y_m - escape.plant.y_m),
                      std::abs(printed.plant.heading_rad - escape.plant.heading_rad)});
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_EQ(escape.controller.escape().detours_started, 0);
  EXPECT_GT(escape.min_clearance_m, 0.0);
  if (!scene.primitives().empty()) {
    EXPECT_TRUE(saw_obstacle) << "the walls were never in range";
  }
}

// A person walking at 0.5 m/s along a polyline; the slot 1 m behind along it.
std::vector<FollowTarget> WalkAlong(const std::vector<Vec2>& waypoints, double duration_s) {
  std::vector<FollowTarget> targets;
  for (int k = 0; k * 0.01 < duration_s; ++k) {
    double s = std::max(0.5 * k * 0.01 - 1.0, 0.0);  // arc length of the slot
    std::size_t i = 0;
    while (i + 2 < waypoints.size() && s > Norm(waypoints[i + 1] - waypoints[i])) {
      s -= Norm(waypoints[i + 1] - waypoints[i]);
      ++i;
    }
    const Vec2 a = waypoints[i], b = waypoints[i + 1];
    const double length = Norm(b - a);
    s = std::min(s, length);
    const bool walking = 0.5 * k * 0.01 - 1.0 < 0.0 || i + 2 < waypoints.size() || s < length;
    targets.push_back({a + (s / length) * (b - a), std::atan2(b.y - a.y, b.x - a.x), walking ? 0.5 : 0.0});
  }
  return targets;
}

TEST(LocalMinimumEscape, DoesNotEngageInOpenSpace) {
  const world::Scene empty;
  ExpectPrintedLaw(empty, {0.0, 0.0, 0.0},
                   WalkAlong({{1.0, 0.0}, {4.0, 0.0}, {5.0, 2.0}, {3.0, 4.0}, {0.0, 3.0}}, 30.0));
}

// A corridor 1.0 m wide (sensors 0.36 m from either wall: inside the shape band, section 3.3's
// W), the robot starting 10° off its axis, the person walking down it and stopping.
TEST(LocalMinimumEscape, DoesNotEngageInAStraightCorridor) {
  world::Scene corridor;
  corridor.AddWall({-1.0, -0.5}, {12.0, -0.5}, 2.5);
  corridor.AddWall({-1.0, 0.5}, {12.0, 0.5}, 2.5);
  ExpectPrintedLaw(corridor, {0.0, 0.05, 0.17}, WalkAlong({{1.0, 0.0}, {9.0, 0.0}}, 25.0));
}

// An L-shaped corridor 1.2 m wide: the wall ahead comes into range at the bend while the robot
// turns and keeps moving (section 3.3's wall ahead at D).
TEST(LocalMinimumEscape, DoesNotEngageAtACorridorBend) {
  world::Scene corridor;
  corridor.AddWall({-1.0, -0.6}, {5.6, -0.6}, 2.5);
  corridor.AddWall({5.6, -0.6}, {5.6, 6.0}, 2.5);
  corridor.AddWall({-1.0, 0.6}, {4.4, 0.6}, 2.5);
  corridor.AddWall({4.4, 0.6}, {4.4, 6.0}, 2.5);
  ExpectPrintedLaw(corridor, {0.0, 0.0, 0.0}, WalkAlong({{1.0, 0.0}, {5.0, 0.0}, {5.0, 5.0}}, 25.0));
}

TEST(LocalMinimumEscape, SwitchedOffItIsThePrintedLaw) {
  ControllerParams p = Params(EscapeMethod::kNone);
  LocalMinimumEscape escape(p);
  EscapeInputs in;
  in.printed = {1.25, 9.0, 2.0, 0.0, 0.45};
  in.obstacle_distance_m = {kFar, 0.3, 0.3, kFar};
  for (int k = 0; k < 500; ++k) {  // 5 s blocked
    const FollowingInputs out = escape.Step(in);
    ASSERT_EQ(out.tau_u_nm, in.printed.tau_u_nm);
    ASSERT_EQ(out.f_u_n, in.printed.f_u_n);
  }
  EXPECT_FALSE(escape.status().detouring());
  EXPECT_FALSE(escape.enabled());
}

// The decision rules on hand-made inputs (no plant): blocked for blocked_time_s, side choice,
// the turn in place, leaving when the way is open.
TEST(LocalMinimumEscape, EntersAfterBlockedTimeTurnsAwayAndLeavesWhenTheWayIsOpen) {
  ControllerParams p = Params(EscapeMethod::kBoundaryFollowing);
  LocalMinimumEscape escape(p);
  EscapeInputs blocked;
  blocked.printed.slot_distance_m = 2.0;
  blocked.printed.slot_bearing_rad = 0.0;
  blocked.printed.f_u_n = 16.0;
  blocked.obstacle_distance_m = {kFar, 0.36, 0.36, kFar};  // symmetric: τ1 = τ2 = 0
  blocked.reference_speed_mps = 0.0;
  for (int k = 0; k < 49; ++k) {
    EXPECT_EQ(escape.Step(blocked).f_u_n, 16.0);
    ASSERT_FALSE(escape.status().detouring()) << "step " << k;
  }
  const FollowingInputs turn = escape.Step(blocked);  // the 50th step: blocked_time_s = 0.5 s
  ASSERT_TRUE(escape.status().detouring());
  EXPECT_EQ(escape.status().phase, EscapePhase::kTurnAway);
  EXPECT_EQ(escape.status().side, +1);  // symmetric, slot dead ahead: default side, left
  EXPECT_DOUBLE_EQ(turn.tau_u_nm, 6.0 * 0.8);  // k_θ·turn_away
  EXPECT_EQ(turn.f_u_n, 0.0);

  EscapeInputs along = blocked;  // turned: front free, boundary at the right side sensor
  along.printed.slot_bearing_rad = -1.0;
  along.obstacle_distance_m = {0.5, kFar, kFar, kFar};
  const FollowingInputs follow = escape.Step(along);
  EXPECT_EQ(escape.status().phase, EscapePhase::kFollow);
  EXPECT_NEAR(follow.tau_u_nm, -6.0 * 0.6, 1e-12);  // 8·(0.5 − 0.4) = 0.8 → clamped at 0.6, towards it
  EXPECT_NEAR(follow.f_u_n, 20.0 * 0.5 * std::cos(0.6), 1e-12);  // C_v·detour speed·cos e

  EscapeInputs open = along;  // the slot in view, nothing ahead
  open.printed.slot_bearing_rad = 0.2;
  EXPECT_EQ(escape.Step(open).tau_u_nm, open.printed.tau_u_nm);
  EXPECT_FALSE(escape.status().detouring());
  EXPECT_EQ(escape.status().detours_started, 1);

  // Blocked again soon after: the same side (memory), even with the slot now on the right.
  blocked.printed.slot_bearing_rad = -0.3;
  for (int k = 0; k < 100; ++k) escape.Step(blocked);
  EXPECT_TRUE(escape.status().detouring());
  EXPECT_EQ(escape.status().side, +1);
}

TEST(LocalMinimumEscape, PicksTheFreeSideThenTheSlotsSide) {
  ControllerParams p = Params(EscapeMethod::kBoundaryFollowing);
  auto side_after_block = [&](std::array<double, 4> ranges, double bearing_rad) {
    LocalMinimumEscape escape(p);
    EscapeInputs in;
    in.printed.slot_distance_m = 2.0;
    in.printed.slot_bearing_rad = bearing_rad;
    in.obstacle_distance_m = ranges;
    for (int k = 0; k < 100; ++k) escape.Step(in);
    return escape.status().side;
  };
  EXPECT_EQ(side_after_block({kFar, 0.36, 0.36, 0.3}, 0.5), -1);   // left side occupied: right
  EXPECT_EQ(side_after_block({0.3, 0.36, 0.36, kFar}, -0.5), +1);  // right occupied: left
  EXPECT_EQ(side_after_block({kFar, 0.36, 0.36, kFar}, -0.5), -1); // slot on the right
  EXPECT_EQ(side_after_block({kFar, 0.36, 0.36, kFar}, 0.5), +1);
  EXPECT_EQ(side_after_block({kFar, 0.30, 0.40, kFar}, 0.0), +1);  // nearer on the right: left
  EXPECT_EQ(side_after_block({kFar, 0.40, 0.30, kFar}, 0.0), -1);
  EXPECT_EQ(side_after_block({kFar, 0.34, 0.38, kFar}, 0.0), +1);  // within 5 cm: default, left
  EXPECT_EQ(side_after_block({kFar, 0.38, 0.34, kFar}, 0.0), +1);
  p.escape.default_side = -1;
  EXPECT_EQ(side_after_block({kFar, 0.36, 0.36, kFar}, 0.0), -1);
}

TEST(LocalMinimumEscape, NotBlockedAtTheSlotOrWhileMoving) {
  ControllerParams p = Params(EscapeMethod::kBoundaryFollowing);
  LocalMinimumEscape at_slot(p), moving(p), open(p);
  EscapeInputs in;
  in.printed.slot_distance_m = 0.25;  // arrived: a wall just behind the slot is no local minimum
  in.obstacle_distance_m = {kFar, 0.36, 0.36, kFar};
  for (int k = 0; k < 1000; ++k) at_slot.Step(in);
  in.printed.slot_distance_m = 2.0;
  in.reference_speed_mps = 0.06;  // slow, but making progress
  for (int k = 0; k < 1000; ++k) moving.Step(in);
  in.reference_speed_mps = 0.0;
  in.obstacle_distance_m = {kFar, 0.61, 0.61, kFar};  // stopped, nothing inside d_max ahead
  for (int k = 0; k < 1000; ++k) open.Step(in);
  EXPECT_EQ(at_slot.status().detours_started + moving.status().detours_started +
                open.status().detours_started, 0);
}

TEST(LocalMinimumEscape, GivesUpAfterMaxDetourAndWaitsForTheSlotToMove) {
  ControllerParams p = Params(EscapeMethod::kBoundaryFollowing);
  p.escape.max_detour_s = 2.0;
  LocalMinimumEscape escape(p);
  EscapeInputs in;
  in.printed.slot_distance_m = 2.0;
  in.target.slot = {5.0, 0.0};
  in.obstacle_distance_m = {kFar, 0.36, 0.36, kFar};
  for (int k = 0; k < 50 + 200; ++k) escape.Step(in);  // 0.5 s blocked + 2 s detour
  EXPECT_FALSE(escape.status().detouring());
  EXPECT_EQ(escape.status().detours_given_up, 1);
  for (int k = 0; k < 500; ++k) escape.Step(in);  // still blocked, slot still there: wait
  EXPECT_EQ(escape.status().detours_started, 1);
  in.target.slot = {5.0, 1.1};  // moved 1.1 m > retry_slot_motion_m
  for (int k = 0; k < 100; ++k) escape.Step(in);
  EXPECT_EQ(escape.status().detours_started, 2);
}

// Driving along the boundary into a concave corner, F1 (eq 8) balances the detour's F_u just
// outside wall_distance_m (0.42 against 0.4 m with the default gains): no progress for
// blocked_time_s counts as the corner, and the robot turns away as at a nearer one.
TEST(LocalMinimumEscape, TurnsAwayWhenHeldShortOfACornerAlongTheBoundary) {
  ControllerParams p = Params(EscapeMethod::kBoundaryFollowing);
  LocalMinimumEscape escape(p);
  EscapeInputs in;
  in.printed.slot_distance_m = 2.0;
  in.obstacle_distance_m = {kFar, 0.36, 0.36, kFar};
  for (int k = 0; k < 50; ++k) escape.Step(in);  // blocked 0.5 s: detour, turning left
  ASSERT_EQ(escape.status().phase, EscapePhase::kTurnAway);
  ASSERT_EQ(escape.status().side, +1);
  in.printed.slot_bearing_rad = -1.0;  // turned: the slot on the boundary's side, not in view
  in.obstacle_distance_m = {0.4, kFar, kFar, kFar};
  escape.Step(in);
  ASSERT_EQ(escape.status().phase, EscapePhase::kFollow);
  in.obstacle_distance_m = {0.4, 0.45, 0.45, kFar};  // the corner ahead, outside wall_distance_m
  in.reference_speed_mps = 0.3;                     // driving: still following
  for (int k = 0; k < 100; ++k) escape.Step(in);
  EXPECT_EQ(escape.status().phase, EscapePhase::kFollow);
  in.reference_speed_mps = 0.04;  // held by F1 below blocked_speed_mps
  for (int k = 0; k < 49; ++k) {
    escape.Step(in);
    ASSERT_EQ(escape.status().phase, EscapePhase::kFollow) << "step " << k;
  }
  EXPECT_DOUBLE_EQ(escape.Step(in).tau_u_nm, 6.0 * 0.8);  // turning left in place, as at the start
  EXPECT_EQ(escape.status().phase, EscapePhase::kTurnAway);
  EXPECT_EQ(escape.status().detours_started, 1);  // the same detour
}

// A corner too close to arc round (setup g, seed 1: the leader stood 80 s between a low table's
// corner and the wall beside a doorway): each arc towards the boundary, which the side sensor does
// not see, turns the front into the corner and starts another turn away, with the robot on the
// spot. After switch_side_after_turns of them (the detour's first turn not counted) within
// progress_distance_m it goes round the other way; a robot that gets on along the boundary between
// the turns keeps its side, and counts anew from where it got to.
TEST(LocalMinimumEscape, GoesRoundTheOtherWayAfterTurningAwayOnTheSpot) {
  ControllerParams p = Params(EscapeMethod::kBoundaryFollowing);
  auto cycle = [&](LocalMinimumEscape& escape, EscapeInputs& in, double advance_m) {
    in.obstacle_distance_m = {kFar, kFar, kFar, kFar};  // turned: front free, no boundary echo
    escape.Step(in);
    EXPECT_EQ(escape.status().phase, EscapePhase::kFollow);
    in.pose.x_m += advance_m;
    in.obstacle_distance_m = {kFar, 0.35, 0.9, kFar};  // the arc ran the front into the corner
    escape.Step(in);
    EXPECT_EQ(escape.status().phase, EscapePhase::kTurnAway);
  };
  auto blocked_detour = [&](LocalMinimumEscape& escape, EscapeInputs& in) {
    in.printed.slot_distance_m = 2.0;
    in.printed.slot_bearing_rad = -1.5;
    in.obstacle_distance_m = {0.4, 0.36, 0.36, kFar};  // the right side occupied: turn left
    for (int k = 0; k < 50; ++k) escape.Step(in);
    ASSERT_EQ(escape.status().phase, EscapePhase::kTurnAway);
    ASSERT_EQ(escape.status().side, +1);
  };
  {
    LocalMinimumEscape escape(p);
    EscapeInputs in;
    blocked_detour(escape, in);
    cycle(escape, in, 0.0);
    cycle(escape, in, 0.01);
    EXPECT_EQ(escape.status().side, +1) << "two turns away: still this side";
    cycle(escape, in, 0.01);
    EXPECT_EQ(escape.status().side, -1) << "three on the spot: the other way";
    EXPECT_EQ(escape.status().side_switches, 1);
    EXPECT_DOUBLE_EQ(escape.Step(in).tau_u_nm, -6.0 * 0.8) << "turning right in place";
    EXPECT_EQ(escape.status().detours_started, 1) << "the same detour";
  }
  {
    LocalMinimumEscape escape(p);
    EscapeInputs in;
    blocked_detour(escape, in);
    for (int k = 0; k < 6; ++k) cycle(escape, in, 0.2);  // on along the boundary between corners
    EXPECT_EQ(escape.status().side, +1);
    EXPECT_EQ(escape.status().side_switches, 0);
    // Stuck from here: counted anew from where it got to, so three more on the spot switch.
    for (int k = 0; k < 3; ++k) cycle(escape, in, 0.0);
    EXPECT_EQ(escape.status().side, -1);
    EXPECT_EQ(escape.status().side_switches, 1);
  }
  p.escape.switch_side_after_turns = 0;  // never
  {
    LocalMinimumEscape escape(p);
    EscapeInputs in;
    blocked_detour(escape, in);
    for (int k = 0; k < 6; ++k) cycle(escape, in, 0.0);
    EXPECT_EQ(escape.status().side, +1);
  }
}

// A pocket open to the west and south: a wall across the way to the slot, joined at its north end
// by a wall running west. Boundary following turns left at the first wall, drives north along it
// into the corner and must turn there too, then runs west along the north wall, round its end
// and back east over it to the slot. With F2 from the ranges' approach rates, F1 + F2 hold the
// robot outside wall_distance_m of the north wall: without the stall rule it stood there until
// max_detour_s and gave up (setup g, seed 1: the leader in the corner of a wall and a low table).
//
//        y
//        ^   -----------+         north wall y = 1, x ∈ [−1.5, 1.2]
//        |              |
//   robot o-->          |   x slot (3, 0)
//        |              |         wall x = 1.2, y ∈ [−1, 1]
//                       +
TEST(LocalMinimumEscape, BoundaryFollowingGetsOutOfAConcaveCorner) {
  world::Scene scene;
  scene.AddWall({1.2, -1.0}, {1.2, 1.0}, 2.5);
  scene.AddWall({-1.5, 1.0}, {1.2, 1.0}, 2.5);
  Loop loop(Params(EscapeMethod::kBoundaryFollowing), &scene, {0.0, 0.0, 0.0});
  loop.with_approach_rates = true;
  double reached_s = -1.0, max_y_m = 0.0;
  for (int k = 0; k < 6000 && reached_s < 0.0; ++k) {  // at most 60 s
    loop.Step({kSlotBehindTheBox, 0.0, 0.0});
    max_y_m = std::max(max_y_m, loop.plant.y_m);
    if (DistanceToSlot(loop) < 0.3) reached_s = k * 0.01;
  }
  ASSERT_GT(reached_s, 0.0) << "stuck at (" << loop.plant.x_m << ", " << loop.plant.y_m << "), detours "
                            << loop.controller.escape().detours_started << ", given up "
                            << loop.controller.escape().detours_given_up;
  EXPECT_EQ(loop.controller.escape().detours_given_up, 0);
  EXPECT_GT(loop.min_clearance_m, 0.05);
  std::printf("pocket: slot reached after %.2f s, min clearance %.3f m, farthest north %.2f m\n", reached_s,
              loop.min_clearance_m, max_y_m);
}

// Passing a low table with the slot moved round its far corner (setup f, seed 278 of the family:
// the leader swung round a low table's corner towards its slot at 0.6 m/s, its right side sensor
// closing from 0.41 to 0.07 m while the front pair saw nothing within d_max, and stood pinned to
// the table for the rest of the run). The robot drives along the table's near side; once past
// x = 0.4 its slot is at (1.0, -1.5), round the corner (1, -0.35):
//
//   robot o------------->                 y = 0
//          +-----------------+            y = -0.35 .. -1.05, x in [-1, 1], 0.45 m high
//          |      table      |
//          +-----------------+
//                            x slot
// The swept-path limit (swept_path.h) is off here, to show the yield alone: with it on, the printed
// pull stays off the table too (min clearance 0.058 m), the limit braking for the side sensor's
// reading in the path.
double PassTheTableCorner(double side_yield) {
  world::Scene scene;
  world::BoxSpec table;
  table.centre_m = {0.0, -0.7};
  table.length_m = 2.0;
  table.width_m = 0.7;
  table.z_max_m = 0.45;
  scene.AddBox(table);
  ControllerParams p = Params(EscapeMethod::kBoundaryFollowing);
  p.following.side_yield = side_yield;
  p.swept_path.deceleration_mps2 = 0.0;
  Loop loop(p, &scene, {-1.5, 0.0, 0.0});
  loop.with_approach_rates = true;
  bool round_the_corner = false;
  for (int k = 0; k < 1500; ++k) {  // 15 s
    round_the_corner = round_the_corner || loop.plant.x_m > 0.4;
    const FollowTarget ahead{{loop.plant.x_m + 1.0, 0.0}, 0.0, 0.6};
    const FollowTarget beyond{{1.0, -1.5}, 0.0, 0.0};
    loop.Step(round_the_corner ? beyond : ahead);
  }
  return loop.min_clearance_m;
}

TEST(SideYield, ARobotSwingingRoundATableCornerDoesNotTurnIntoIt) {
  const double printed = PassTheTableCorner(0.0);
  const double yielding = PassTheTableCorner(1.0);
  std::printf("table corner: min clearance %.3f m with E11 as printed, %.3f m with the yield\n", printed,
              yielding);
  EXPECT_LT(printed, 0.0);    // the case: the pull (up to k_θ·π) beat τ1 + τ2 (at most α1 + α2) and it hit the table
  EXPECT_GT(yielding, 0.08);  // the yield: the turn fades as the side sensor closes in
}

}  // namespace
}  // namespace swarmcare::control
