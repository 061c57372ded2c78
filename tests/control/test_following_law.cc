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

}  // namespace
}  // namespace swarmcare::control
