#include <gtest/gtest.h>

#include <cmath>

#include "swarmcare/formation/leader_policy.h"
#include "swarmcare/formation/slots.h"

namespace swarmcare::formation {
namespace {

TEST(FormationSlots, ColumnPutsEachFollowerOneSpacingBehindThePrevious) {
  const auto slots = FollowerSlotOffsets(Shape::kColumn, 4, 0.8);
  ASSERT_EQ(slots.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(slots[static_cast<std::size_t>(k)].x, -0.8 * (k + 1));
    EXPECT_DOUBLE_EQ(slots[static_cast<std::size_t>(k)].y, 0.0);
  }
}

TEST(FormationSlots, WedgeArmsAreThirtyDegreesOffTheBackwardAxisAndAlternateSides) {
  const auto slots = FollowerSlotOffsets(Shape::kWedge, 4, 1.0);
  ASSERT_EQ(slots.size(), 4u);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const double rank = static_cast<double>(i / 2 + 1);
    EXPECT_NEAR(std::hypot(slots[i].x, slots[i].y), rank, 1e-12) << i;  // r·spacing along the arm
    EXPECT_NEAR(std::atan2(std::abs(slots[i].y), -slots[i].x), M_PI / 6, 1e-12) << i;
    EXPECT_EQ(slots[i].y > 0, i % 2 == 0) << i;  // left, right, left, right
  }
}

TEST(FormationSlots, LineAbreastIsBesideTheLeader) {
  const auto slots = FollowerSlotOffsets(Shape::kLineAbreast, 3, 0.6);
  ASSERT_EQ(slots.size(), 3u);
  EXPECT_DOUBLE_EQ(slots[0].y, 0.6);
  EXPECT_DOUBLE_EQ(slots[1].y, -0.6);
  EXPECT_DOUBLE_EQ(slots[2].y, 1.2);
  for (const Vec2& s : slots) EXPECT_DOUBLE_EQ(s.x, 0.0);
}

TEST(FormationSlots, SlotsNeverCoincideForTeamsUpToSix) {
  for (Shape shape : {Shape::kColumn, Shape::kWedge, Shape::kLineAbreast}) {
    auto slots = FollowerSlotOffsets(shape, 5, 0.5);
    slots.push_back({0.0, 0.0});  // the leader
    for (std::size_t i = 0; i < slots.size(); ++i)
      for (std::size_t j = i + 1; j < slots.size(); ++j)
        EXPECT_GE(std::hypot(slots[i].x - slots[j].x, slots[i].y - slots[j].y), 0.5 - 1e-9)
            << ShapeName(shape) << " " << i << " " << j;
  }
}

TEST(FormationSlots, RejectsBadArguments) {
  EXPECT_THROW(FollowerSlotOffsets(Shape::kColumn, -1, 1.0), std::invalid_argument);
  EXPECT_THROW(FollowerSlotOffsets(Shape::kColumn, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(FollowerSlotOffsets(Shape::kColumn, 2, NAN), std::invalid_argument);
  EXPECT_TRUE(FollowerSlotOffsets(Shape::kWedge, 0, 1.0).empty());
}

LeaderCandidate C(std::uint32_t id, bool healthy, std::optional<double> d) { return {id, healthy, d}; }

TEST(LeaderPolicy, WithoutALeaderTheClosestHealthyRobotLeads) {
  LeaderPolicy policy;
  EXPECT_EQ(policy.Choose(0.0, 0, {C(1, true, 3.0), C(2, true, 1.0), C(3, false, 0.5)}), 2u);
}

TEST(LeaderPolicy, UnknownDistancesAndTiesGoToThePreferredRobot) {
  LeaderPolicy policy;
  EXPECT_EQ(policy.Choose(0.0, 0, {C(4, true, std::nullopt), C(2, true, std::nullopt)}), 4u);
  EXPECT_EQ(policy.Choose(0.0, 0, {C(4, true, 1.0), C(2, true, 1.0)}), 4u);
  EXPECT_EQ(policy.Choose(0.0, 0, {C(4, false, 1.0), C(2, false, 1.0)}), 0u);
}

TEST(LeaderPolicy, AnUnhealthyLeaderIsReplacedAtOnce) {
  LeaderPolicy policy;
  EXPECT_EQ(policy.Choose(5.0, 1, {C(1, false, 0.5), C(2, true, 2.0), C(3, true, 1.5)}), 3u);
}

TEST(LeaderPolicy, AHealthyLeaderKeepsTheRoleUntilAnotherIsClearlyCloserForTheHoldTime) {
  LeaderPolicy policy({1.0, 3.0});
  // Closer, but not by the margin: no switch however long.
  for (double t = 0; t < 10; t += 0.5) EXPECT_EQ(policy.Choose(t, 1, {C(1, true, 2.0), C(2, true, 1.2)}), 1u);
  // Closer by more than the margin: switch only after 3 s without interruption.
  EXPECT_EQ(policy.Choose(10.0, 1, {C(1, true, 2.5), C(2, true, 1.0)}), 1u);
  EXPECT_EQ(policy.Choose(12.0, 1, {C(1, true, 2.5), C(2, true, 1.0)}), 1u);
  EXPECT_EQ(policy.Choose(12.5, 1, {C(1, true, 2.5), C(2, true, 2.0)}), 1u);  // interrupted
  EXPECT_EQ(policy.Choose(13.0, 1, {C(1, true, 2.5), C(2, true, 1.0)}), 1u);
  EXPECT_EQ(policy.Choose(15.9, 1, {C(1, true, 2.5), C(2, true, 1.0)}), 1u);
  EXPECT_EQ(policy.Choose(16.0, 1, {C(1, true, 2.5), C(2, true, 1.0)}), 2u);
}

}  // namespace
}  // namespace swarmcare::formation
