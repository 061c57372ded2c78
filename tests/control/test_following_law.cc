// The E11 following law.
#include "swarmcare/control/following_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swarmcare::control {
namespace {

const FollowingParams kFollow{1.0, 3.0, 1.0, 0.15};
const ReferenceModelParams kRef{2.0, 20.0, 2.5, 2.5, 20.0, 20.0};
const MotionLimits kLimits{0.8, 1.5, 24.0};

TEST(FollowingLaw, AtTheSlotItMatchesTheTargetSpeed) {
  const FollowingInputs in =
      ComputeFollowingInputs({0, 0, 0}, {{0, 0}, 0.0, 0.5}, kFollow, kRef, kLimits);
  EXPECT_NEAR(in.speed_command_mps, 0.5, 1e-12);
  EXPECT_NEAR(in.f_u_n, 20.0 * 0.5, 1e-12);  // F_u = C_v·v_target: no steady lag in eq 7
  EXPECT_NEAR(in.tau_u_nm, 0.0, 1e-12);
}

TEST(FollowingLaw, BehindTheSlotItClosesInAheadItSlowsDown) {
  const FollowingInputs behind =
      ComputeFollowingInputs({0, 0, 0}, {{0.2, 0}, 0.0, 0.4}, kFollow, kRef, kLimits);
  EXPECT_NEAR(behind.speed_command_mps, 0.4 + 1.0 * 0.2, 1e-12);
  const FollowingInputs ahead =
      ComputeFollowingInputs({0, 0, 0}, {{-0.2, 0}, 0.0, 0.4}, kFollow, kRef, kLimits);
  EXPECT_LT(ahead.speed_command_mps, 0.4);
}

TEST(FollowingLaw, TurnsTowardsASlotOnTheLeft) {
  const FollowingInputs in =
      ComputeFollowingInputs({0, 0, 0}, {{1.0, 1.0}, 0.0, 0.0}, kFollow, kRef, kLimits);
  EXPECT_NEAR(in.slot_bearing_rad, std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(in.tau_u_nm, 3.0 * std::numbers::pi / 4, 1e-12);
}

TEST(FollowingLaw, DoesNotDriveTowardsASlotBehind) {
  const FollowingInputs in =
      ComputeFollowingInputs({0, 0, 0}, {{-2.0, 0.1}, 0.0, 0.5}, kFollow, kRef, kLimits);
  EXPECT_EQ(in.speed_command_mps, 0.0);
}

TEST(FollowingLaw, Slots) {
  const Pose2D target{2.0, 1.0, std::numbers::pi / 2};
  const Vec2 behind = SlotBehind(target, 1.0);
  EXPECT_NEAR(behind.x, 2.0, 1e-12);
  EXPECT_NEAR(behind.y, 0.0, 1e-12);
  const Vec2 los = SlotOnLineOfSight({0, 0}, {3, 4}, 1.0);
  EXPECT_NEAR(los.x, 0.6, 1e-12);
  EXPECT_NEAR(los.y, 0.8, 1e-12);
  const Vec2 wedge = SlotAtOffset(target, {-1.0, -1.0});  // behind-right in the target frame
  EXPECT_NEAR(wedge.x, 3.0, 1e-12);
  EXPECT_NEAR(wedge.y, 0.0, 1e-12);
}

TEST(FollowingLaw, ASlotNearerThanTheMinimumDistanceIsPushedOutAlongItsDirection) {
  const Vec2 her{1.0, 1.0}, robot{-2.0, 1.0};
  // Far enough: unchanged.
  const Vec2 far = SlotOutside({1.0, 2.0}, her, robot, 0.9);
  EXPECT_EQ(far.x, 1.0);
  EXPECT_EQ(far.y, 2.0);
  // Her trail turned back: the slot 0.72 m from her (0.4 east, 0.6 south) goes out to 0.9 m.
  const Vec2 pushed = SlotOutside({1.4, 0.4}, her, robot, 0.9);
  EXPECT_NEAR(Norm(pushed - her), 0.9, 1e-12);
  EXPECT_NEAR((pushed.x - her.x) / (pushed.y - her.y), 0.4 / -0.6, 1e-12);  // same direction
  // On top of her (within 5 cm): on the line of sight to the robot.
  const Vec2 sight = SlotOutside({1.02, 1.0}, her, robot, 0.9);
  EXPECT_NEAR(sight.x, 0.1, 1e-12);
  EXPECT_NEAR(sight.y, 1.0, 1e-12);
}

TEST(FollowingLaw, ThePullYieldsToTheSideSensorOnTheSideItTurnsTowards) {
  // s(d_0) = 0.5 on the right, s(d_3) = 0.25 on the left (eq 8 order: d_0 right side, d_3 left side).
  const std::array<double, 4> s{0.5, 1.0, 1.0, 0.25};
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(-4.0, s, 1.0), -2.0);  // right turn: the right side's s
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(4.0, s, 1.0), 3.0);    // left turn: the left side's s
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(-4.0, s, 0.5), -3.0);  // half the yield
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(-4.0, s, 0.0), -4.0);  // 0: E11 as printed
  // The front sensors (d_1, d_2) brake through F1 and do not enter; nothing at the side, no yield.
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(-4.0, {0.0, 1.0, 1.0, 1.0}, 1.0), -4.0);
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(4.0, {1.0, 1.0, 1.0, 0.0}, 1.0), 4.0);
  // At d ≤ d̄ (s = 1) nothing of the turn towards that side is left; the turn away is untouched.
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(-4.0, {1.0, 0.0, 0.0, 0.0}, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(YieldToSideObstacle(4.0, {1.0, 0.0, 0.0, 0.0}, 1.0), 4.0);
}

}  // namespace
}  // namespace swarmcare::control

#include "swarmcare/control/trail.h"

namespace swarmcare::control {
namespace {

TEST(Trail, PointBehindFollowsThePathAroundACorner) {
  Trail trail;
  for (int i = 0; i <= 100; ++i) trail.Add({0.02 * i, 0.0});  // 2 m east
  for (int i = 1; i <= 50; ++i) trail.Add({2.0, 0.02 * i});   // then 1 m north
  EXPECT_NEAR(trail.length_m(), 3.0, 1e-9);
  const auto on_leg = trail.PointBehind(0.5);
  ASSERT_TRUE(on_leg);
  EXPECT_NEAR(on_leg->position.x, 2.0, 1e-9);
  EXPECT_NEAR(on_leg->position.y, 0.5, 1e-9);
  EXPECT_NEAR(on_leg->heading_rad, std::numbers::pi / 2, 1e-9);
  const auto round_corner = trail.PointBehind(1.5);  // 0.5 m before the corner, on the first leg
  ASSERT_TRUE(round_corner);
  EXPECT_NEAR(round_corner->position.x, 1.5, 1e-9);
  EXPECT_NEAR(round_corner->position.y, 0.0, 1e-9);
  EXPECT_FALSE(trail.PointBehind(3.5));
}

TEST(Trail, NearestDistanceBehindProjectsOntoThePathWithinTheGivenPart) {
  Trail trail;
  for (int i = 0; i <= 100; ++i) trail.Add({0.02 * i, 0.0});  // 2 m east
  for (int i = 1; i <= 50; ++i) trail.Add({2.0, 0.02 * i});   // then 1 m north
  // Beside the first leg, 0.3 m off it at x = 0.7: 2.3 m behind the newest point.
  auto d = trail.NearestDistanceBehind({0.7, -0.3}, 0.0, 10.0);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 2.3, 1e-9);
  // Beside the second leg.
  d = trail.NearestDistanceBehind({2.4, 0.6}, 0.0, 10.0);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 0.4, 1e-9);
  // Limited to [1.0, 1.2] m behind: the nearest allowed point is 1.0 m behind (the corner).
  d = trail.NearestDistanceBehind({0.7, -0.3}, 1.0, 1.2);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 1.2, 1e-9);
  d = trail.NearestDistanceBehind({2.4, 0.6}, 1.0, 1.2);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 1.0, 1e-9);
  EXPECT_FALSE(trail.NearestDistanceBehind({0.0, 0.0}, 5.0, 6.0));  // beyond the trail
  EXPECT_FALSE(Trail().NearestDistanceBehind({0.0, 0.0}, 0.0, 1.0));
}

TEST(Trail, KeepsItsMaximumLength) {
  Trail trail(5.0, 0.02);
  for (int i = 0; i <= 1000; ++i) trail.Add({0.05 * i, 0.0});
  EXPECT_LE(trail.length_m(), 5.0 + 0.05);
  EXPECT_TRUE(trail.PointBehind(4.9));
}

}  // namespace
}  // namespace swarmcare::control
