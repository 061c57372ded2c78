// The swept-path speed limit (swept_path.h): its geometry, and in closed loop (controller at
// 100 Hz, plant eq 1-4 RK4 at 1 kHz, the four proximity rangers ray-cast noiselessly against a
// world::Scene, the paper's front-corner layout) a robot that drives at a table leg one front
// sensor sees.
#include "swarmcare/control/swept_path.h"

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
constexpr double kHalfTrack = 0.14;  // deploy/config/robot_default.pbtxt
constexpr double kBodyRadius = 0.2;

SweptPathParams On() {
  SweptPathParams p;
  p.deceleration_mps2 = 1.0;
  p.body_radius_m = kBodyRadius;
  p.lateral_margin_m = 0.05;
  p.stop_margin_m = 0.02;
  return p;
}

TEST(SweptPath, NothingInThePathOrSwitchedOffLimitsNothing) {
  const ProximityLayout layout = PaperProximityLayout(kHalfTrack);
  EXPECT_EQ(SweptPathSpeedLimit({kFar, kFar, kFar, kFar}, layout, On()), kFar);
  // A wall 0.3 m beside each side sensor: beside the path, not in it.
  EXPECT_EQ(SweptPathSpeedLimit({0.3, kFar, kFar, 0.3}, layout, On()), kFar);
  SweptPathParams off = On();
  off.deceleration_mps2 = 0.0;
  EXPECT_EQ(SweptPathSpeedLimit({0.05, 0.05, 0.05, 0.05}, layout, off), kFar);
}

TEST(SweptPath, TheLimitIsTheSpeedThatStopsWithinTheGap) {
  const ProximityLayout layout = PaperProximityLayout(kHalfTrack);
  const double reach = kBodyRadius + 0.05;
  // Front-right sensor (0.14, −0.14) sees something 0.3 m ahead: the point (0.44, −0.14).
  const double gap = 0.44 - std::sqrt(reach * reach - 0.14 * 0.14);
  EXPECT_NEAR(SweptPathSpeedLimit({kFar, 0.3, kFar, kFar}, layout, On()), std::sqrt(2.0 * 1.0 * (gap - 0.02)), 1e-12);
  // The nearer of two counts.
  EXPECT_NEAR(SweptPathSpeedLimit({kFar, 0.3, 0.5, kFar}, layout, On()), std::sqrt(2.0 * (gap - 0.02)), 1e-12);
  // Something 10 cm beside the front-right corner, seen by the right side sensor: (0.14, −0.24),
  // inside the path (R + margin = 0.25), 0.14 − √(0.25² − 0.24²) ahead of the body's reach there;
  // 4 cm beside the corner it is already inside that reach: no forward speed.
  const double side_gap = 0.14 - std::sqrt(reach * reach - 0.24 * 0.24);
  EXPECT_NEAR(SweptPathSpeedLimit({0.10, kFar, kFar, kFar}, layout, On()), std::sqrt(2.0 * (side_gap - 0.02)), 1e-12);
  EXPECT_EQ(SweptPathSpeedLimit({0.04, kFar, kFar, kFar}, layout, On()), 0.0);
  // Touching (NaN, the shape function's rule) or within the stop margin: no forward speed at all.
  EXPECT_EQ(SweptPathSpeedLimit({kFar, std::nan(""), kFar, kFar}, layout, On()), 0.0);
  EXPECT_EQ(SweptPathSpeedLimit({kFar, 0.0, kFar, kFar}, layout, On()), 0.0);
  // Far enough ahead the limit is above v_max (0.8 m/s): the law is unchanged.
  EXPECT_GT(SweptPathSpeedLimit({kFar, 0.5, 0.5, kFar}, layout, On()), 0.8);
}

TEST(SweptPath, ADiscToKeepOffLimitsTheSpeedByTheGapToItsEdge) {
  // Her centre 1 m ahead, her radius plus the allowed distance 0.6 m: the body's edge reaches that
  // circle after 1 − (0.2 + 0.6) = 0.2 m.
  EXPECT_NEAR(SpeedLimitBeforeDisc({1.0, 0.0}, 0.6, On()), std::sqrt(2.0 * 1.0 * (0.2 - 0.02)), 1e-12);
  // 0.5 m to the side: the straight path meets the circle √(0.8² − 0.5²) before her centre.
  EXPECT_NEAR(SpeedLimitBeforeDisc({1.0, 0.5}, 0.6, On()),
              std::sqrt(2.0 * (1.0 - std::sqrt(0.64 - 0.25) - 0.02)), 1e-12);
  // Beside the path (0.8 m off the line), behind the axle, or switched off: no limit.
  EXPECT_EQ(SpeedLimitBeforeDisc({0.5, 0.8}, 0.6, On()), kFar);
  EXPECT_EQ(SpeedLimitBeforeDisc({-0.5, 0.0}, 0.6, On()), kFar);
  SweptPathParams off = On();
  off.deceleration_mps2 = 0.0;
  EXPECT_EQ(SpeedLimitBeforeDisc({0.5, 0.0}, 0.6, off), kFar);
  // Already inside the circle with her ahead, or ahead to the side: no forward speed.
  EXPECT_EQ(SpeedLimitBeforeDisc({0.7, 0.0}, 0.6, On()), 0.0);
  EXPECT_EQ(SpeedLimitBeforeDisc({0.3, 0.7}, 0.6, On()), 0.0);
  // The lateral margin for points does not widen a disc: 0.82 m off the line is beside the path.
  EXPECT_EQ(SpeedLimitBeforeDisc({0.5, 0.82}, 0.6, On()), kFar);
}

// A range marked not to keep (the node's "something nearer than the camera ranges": how near is
// unknown) holds the robot while it is read and not a step longer; the others are kept as ever.
TEST(SweptPath, ARangeMarkedNotToKeepCountsOnlyWhileItIsRead) {
  const ProximityLayout layout = PaperProximityLayout(kHalfTrack);
  SweptPathLimiter limiter(On(), layout, 0.01);
  EXPECT_EQ(limiter.Step({kFar, kFar, 0.05, kFar}, 0.0, 0.0, {true, true, false, true}), 0.0);
  EXPECT_EQ(limiter.remembered(), 0u);
  EXPECT_EQ(limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), kFar);
  EXPECT_EQ(limiter.Step({kFar, 0.05, 0.05, kFar}, 0.0, 0.0, {true, true, false, true}), 0.0);
  EXPECT_EQ(limiter.remembered(), 1u);  // the front-right one
  EXPECT_EQ(limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), 0.0);
}

TEST(SweptPath, TheLimiterRemembersWhatSlippedOutOfTheBeamsForMemorySOfMotion) {
  const ProximityLayout layout = PaperProximityLayout(kHalfTrack);
  SweptPathLimiter limiter(On(), layout, 0.01);  // 1 s of motion, at most 5 s; nearer than 0.3 m; 10 ms steps
  const double seen = limiter.Step({kFar, 0.15, kFar, kFar}, 0.0, 0.0);
  EXPECT_NEAR(seen, SweptPathSpeedLimit({kFar, 0.15, kFar, kFar}, layout, On()), 1e-12);
  // Turning left on the spot the point (0.29, −0.14) moves to the right, out of the beam; still in
  // the path for a while, then beside it. The limit follows the remembered point.
  const double turned = 0.2;
  const double after_turn = limiter.Step({kFar, kFar, kFar, kFar}, 0.0, turned);
  const Vec2 point{(kHalfTrack + 0.15) * std::cos(turned) + (-kHalfTrack) * std::sin(turned),
                   -(kHalfTrack + 0.15) * std::sin(turned) + (-kHalfTrack) * std::cos(turned)};
  EXPECT_NEAR(after_turn, SweptPathSpeedLimit(std::vector<Vec2>{point}, On()), 1e-12);
  EXPECT_LT(after_turn, 0.8);
  // Standing (the body's edge slower than 2 cm/s) it does not age: 3 s later it is still there.
  double limit = after_turn;
  for (int k = 0; k < 300; ++k) limit = limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.00005);  // 1 mm/s
  EXPECT_EQ(limiter.remembered(), 1u);
  EXPECT_LT(limit, 0.8);
  // Moving, it is forgotten once memory_s of motion has passed (the turn was the first moving step).
  for (int k = 0; k < 99; ++k) limit = limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.002);  // 4 cm/s at R
  EXPECT_EQ(limiter.remembered(), 1u);
  limit = limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.002);
  EXPECT_EQ(limiter.remembered(), 0u);
  EXPECT_EQ(limit, kFar);
  // Farther ranges are not remembered.
  SweptPathLimiter far(On(), layout, 0.01);
  far.Step({kFar, 0.35, kFar, kFar}, 0.0, 0.0);
  EXPECT_EQ(far.remembered(), 0u);
  EXPECT_EQ(far.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), kFar);
  // Nor what could not be measured: touching now (no forward speed), nothing once measured again.
  SweptPathLimiter unknown(On(), layout, 0.01);
  EXPECT_EQ(unknown.Step({kFar, std::nan(""), kFar, kFar}, 0.0, 0.0), 0.0);
  EXPECT_EQ(unknown.remembered(), 0u);
  EXPECT_EQ(unknown.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), kFar);
}

// A passer-by who stood in the path of a standing robot and walked off: nothing ages the point
// while the robot stands, and with the slot straight ahead the law would not turn it either. It is
// forgotten max_memory_s after it was seen, and the robot drives again.
TEST(SweptPath, AStandingRobotForgetsAfterMaxMemoryS) {
  const ProximityLayout layout = PaperProximityLayout(kHalfTrack);
  SweptPathLimiter limiter(On(), layout, 0.01);
  EXPECT_EQ(limiter.Step({kFar, 0.05, 0.05, kFar}, 0.0, 0.0), 0.0);  // 5 cm ahead: no forward speed
  double limit = 0.0;
  for (int k = 1; k < 500; ++k) limit = limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0);
  EXPECT_EQ(limit, 0.0) << "held 4.99 s";
  EXPECT_EQ(limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), 0.0) << "5.00 s: still kept";
  EXPECT_EQ(limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), kFar) << "5.01 s: forgotten";
  EXPECT_EQ(limiter.remembered(), 0u);
}

// A robot starting up keeps nothing (ControlInputs::keep_range, false until the node has had
// every input once): what stands at its front then is often whom it is about to follow, and
// standing it could not age the point, which held it max_memory_s after that body walked off.
// What the rangers see counts all the same.
TEST(SweptPath, WhatTheRangersSawWhileNotKeepingIsNotHeld) {
  const ProximityLayout layout = PaperProximityLayout(kHalfTrack);
  SweptPathLimiter limiter(On(), layout, 0.01);
  EXPECT_EQ(limiter.Step({kFar, 0.05, 0.05, kFar}, 0.0, 0.0, {false, false, false, false}), 0.0);  // counted now
  EXPECT_EQ(limiter.remembered(), 0u);
  EXPECT_EQ(limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), kFar);  // walked off: free at once
  // Kept as before once keeping.
  EXPECT_EQ(limiter.Step({kFar, 0.05, 0.05, kFar}, 0.0, 0.0), 0.0);
  EXPECT_EQ(limiter.remembered(), 2u);
  EXPECT_EQ(limiter.Step({kFar, kFar, kFar, kFar}, 0.0, 0.0), 0.0);
}

// A robot driving at 0.6 m/s towards its slot 3 m ahead; a table leg (5 cm square, 0.7 m tall) lies
// on the front-right sensor's beam, 1.2 m ahead, so that only that sensor sees it. The printed law
// brakes with F1 = β1·s1 = 20 N against F_u = C_v·v_cmd ≤ 16 N and turns away with τ1 = α1·s1, too
// little and too late: it touches the leg. With the limit it stops short of it, turns away (τ1), the
// leg slips out of the beam into the unseen wedge between the front and the side beam of that
// corner, and without the limiter's memory the robot drives on into it.
double MinClearanceDrivingAtALeg(double deceleration_mps2, double memory_s) {
  world::Scene scene;
  world::BoxSpec leg;
  leg.centre_m = {1.2, -kHalfTrack};
  leg.length_m = 0.05;
  leg.width_m = 0.05;
  leg.z_max_m = 0.7;
  scene.AddBox(leg);
  ControllerParams p;
  p.body = {10.0, 0.2, kHalfTrack, 0.05, 0.005, 0.05, 0.5};
  p.proximity = PaperProximityLayout(kHalfTrack);
  p.swept_path = On();
  p.swept_path.deceleration_mps2 = deceleration_mps2;
  p.swept_path.memory_s = memory_s;
  world::ProximityModel rangers;
  rangers.layout = PaperProximityLayout(kHalfTrack);
  rangers.min_range_m = 0.04;
  rangers.max_range_m = 0.8;
  rangers.relative_sigma = 0.0;
  const world::ProximitySensors sensors(rangers, 1);
  Controller controller(p);
  dynamics::PlantState plant;
  double min_clearance = kFar;
  for (int k = 0; k < 400; ++k) {  // 4 s
    const Pose2D pose{plant.x_m, plant.y_m, plant.heading_rad};
    ControlInputs in;
    in.pose = pose;
    in.measured_wheel_rates = {plant.wheel_rate_right_radps, plant.wheel_rate_left_radps};
    in.obstacle_distance_m = {kFar, kFar, kFar, kFar};
    const world::ProximityReadings r = sensors.ReadNoiseless(scene, pose, -1);
    for (std::size_t i = 0; i < 4; ++i)
      if (r[i].valid) in.obstacle_distance_m[i] = r[i].range_m;
    in.target = {{3.0, 0.0}, 0.0, 0.6};
    const ControlOutputs out = controller.Step(in, ControlMode::kFollow);
    for (int i = 0; i < 10; ++i) plant = dynamics::StepPlant(plant, out.voltages, p.body, 0.001);
    min_clearance = std::min(
        min_clearance, world::Clearance(scene, {{plant.x_m, plant.y_m}, kBodyRadius, 0.0, 0.45}).clearance_m);
  }
  return min_clearance;
}

TEST(SweptPath, ARobotStopsShortOfALegOneFrontSensorSees) {
  const double printed = MinClearanceDrivingAtALeg(0.0, 1.0);
  const double forgetful = MinClearanceDrivingAtALeg(1.0, 0.0);
  const double limited = MinClearanceDrivingAtALeg(1.0, 1.0);
  std::printf("leg on the front-right beam: min clearance %.3f m with the law alone, %.3f m with the limit "
              "but no memory, %.3f m with the limit\n", printed, forgetful, limited);
  EXPECT_LT(printed, 0.0);
  EXPECT_LT(forgetful, 0.0);
  EXPECT_GT(limited, 0.04);
}

}  // namespace
}  // namespace swarmcare::control
