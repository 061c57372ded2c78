#include <gtest/gtest.h>

#include <cmath>

#include "swarmcare/formation/filing.h"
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

// Filing: the wedge of four followers (spacing 0.6 m) becomes a column of 0.6 m steps, depth first.
TEST(FilingPlan, AWedgeFilesIntoAColumnDepthFirstThenSideAndNoTwoFollowersEverComeClose) {
  const auto wedge = FollowerSlotOffsets(Shape::kWedge, 4, 0.6);
  const FilingPlan plan(wedge);
  EXPECT_NEAR(plan.column_spacing_m(), 0.6, 1e-12);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(plan.column_depth_m(i), 0.6 * static_cast<double>(i + 1), 1e-12);
  // Depth phase: the last follower drops from 1.039 to 2.4 m; then the widest side offset, 0.6 m.
  EXPECT_NEAR(plan.full_progress_m(), (2.4 - 0.6 * std::cos(M_PI / 6) * 2) + 0.6, 1e-9);
  // 2 * 0.6 side offsets + 2 * (0.2 body + 0.1 margin).
  EXPECT_NEAR(plan.needed_width_m(0.2, 0.1), 1.8, 1e-12);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(plan.OffsetAt(i, 0.0).x, wedge[i].x, 1e-12);
    EXPECT_NEAR(plan.OffsetAt(i, 0.0).y, wedge[i].y, 1e-12);
    EXPECT_NEAR(plan.OffsetAt(i, plan.full_progress_m()).x, -plan.column_depth_m(i), 1e-12);
    EXPECT_NEAR(plan.OffsetAt(i, plan.full_progress_m()).y, 0.0, 1e-12);
    EXPECT_NEAR(plan.OffsetAt(i, 1e9).x, -plan.column_depth_m(i), 1e-12);  // clamped
  }
  // Until every depth is reached nobody moves sideways.
  EXPECT_NEAR(plan.OffsetAt(0, 1.0).y, wedge[0].y, 1e-12);
  // Along the whole way every two followers stay at least 0.5 m apart (bodies of 0.4 m).
  double closest_m = 1e9;
  for (double p = 0.0; p <= plan.full_progress_m(); p += 0.01)
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = i + 1; j < 4; ++j) {
        const Vec2 a = plan.OffsetAt(i, p), b = plan.OffsetAt(j, p);
        closest_m = std::min(closest_m, std::hypot(a.x - b.x, a.y - b.y));
      }
  EXPECT_GE(closest_m, 0.5);
}

TEST(FilingPlan, AColumnHasNothingToDoAndLineAbreastFilesBehindTheLeader) {
  const FilingPlan column(FollowerSlotOffsets(Shape::kColumn, 3, 0.8));
  EXPECT_NEAR(column.full_progress_m(), 0.0, 1e-12);
  EXPECT_NEAR(column.OffsetAt(2, 0.0).x, -2.4, 1e-12);
  const FilingPlan abreast(FollowerSlotOffsets(Shape::kLineAbreast, 2, 1.0));
  EXPECT_NEAR(abreast.OffsetAt(0, 0.0).y, 1.0, 1e-12);
  EXPECT_NEAR(abreast.OffsetAt(1, abreast.full_progress_m()).x, -2.0, 1e-12);
  // Degenerate offsets (a corrupt assignment would have been dropped; still no crash).
  const FilingPlan tight({{0.0, 0.0}});
  EXPECT_NEAR(tight.column_spacing_m(), FilingPlan::kMinColumnSpacingM, 1e-12);
  const FilingPlan none({});
  EXPECT_EQ(none.follower_count(), 0u);
  EXPECT_NEAR(none.full_progress_m(), 0.0, 1e-12);
}

}  // namespace
}  // namespace swarmcare::formation
