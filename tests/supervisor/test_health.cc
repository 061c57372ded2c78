// The team verdict of FormationHealth from hand-made robot entries.
#include <gtest/gtest.h>

#include "swarmcare/supervisor/health.h"

namespace swarmcare::supervisor {
namespace {

msgs::RobotHealthEntry Healthy(std::uint32_t id, msgs::RobotRole role) {
  msgs::RobotHealthEntry e;
  e.robot_id = id;
  e.role = role;
  e.mode = msgs::RobotMode::kFollowing;
  e.alive = true;
  e.slot_error_m = 0.1;
  e.pose_age_s = 0.01;
  e.status_age_s = 0.05;
  e.input_age_s = 0.02;
  return e;
}

std::vector<msgs::RobotHealthEntry> Team() {
  return {Healthy(1, msgs::RobotRole::kLeader), Healthy(2, msgs::RobotRole::kFollower),
          Healthy(3, msgs::RobotRole::kFollower)};
}

TEST(FormationHealthVerdict, AllHealthyIsOkWithoutReason) {
  const TeamVerdict v = AssessTeam(Team(), 1, 1.0, {});
  EXPECT_EQ(v.status, msgs::TeamStatus::kOk);
  EXPECT_EQ(v.reason, "");
}

TEST(FormationHealthVerdict, AStaleRobotDegradesTheTeamAndIsNamedWithItsAge) {
  auto team = Team();
  team[2].alive = false;
  team[2].pose_age_s = 1.4;
  const TeamVerdict v = AssessTeam(team, 1, 1.0, {});
  EXPECT_EQ(v.status, msgs::TeamStatus::kDegraded);
  EXPECT_EQ(v.reason, "robot 3 stale 1.4 s");
}

TEST(FormationHealthVerdict, LeaderFarFromThePersonOrDeadMeansLost) {
  TeamVerdict v = AssessTeam(Team(), 1, 2.6, {});
  EXPECT_EQ(v.status, msgs::TeamStatus::kLost);
  EXPECT_EQ(v.reason, "leader 1 is 2.6 m from the person");
  auto team = Team();
  team[0].alive = false;
  team[0].pose_age_s = 0.7;
  v = AssessTeam(team, 1, 1.0, {});
  EXPECT_EQ(v.status, msgs::TeamStatus::kLost);
  EXPECT_EQ(v.reason, "leader 1 stale 0.7 s");
  EXPECT_EQ(AssessTeam(Team(), 0, -1.0, {}).status, msgs::TeamStatus::kLost);
}

TEST(FormationHealthVerdict, EveryLiveRobotStoppedIsStopped) {
  auto team = Team();
  for (auto& r : team) {
    r.mode = msgs::RobotMode::kStopped;
    r.stop_reason = msgs::StopReason::kPersonTooClose;
  }
  team[1].stop_cause = msgs::StopCause::kSideBeam;
  const TeamVerdict v = AssessTeam(team, 1, 0.5, {});
  EXPECT_EQ(v.status, msgs::TeamStatus::kStopped);
  // What fired each stop, where the robot reported it: a side beam is often a wall's range noise.
  EXPECT_NE(v.reason.find("robot 1 person too close;"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("robot 2 person too close (side beam)"), std::string::npos) << v.reason;
}

TEST(FormationHealthVerdict, SlotErrorInputAgeAndProtectiveStopsAreEachReported) {
  auto team = Team();
  team[1].slot_error_m = 0.9;
  team[2].input_age_s = 0.45;
  team[0].mode = msgs::RobotMode::kProtectiveStop;
  team[0].stop_reason = msgs::StopReason::kObstacleDataStale;
  HealthThresholds t;
  const TeamVerdict v = AssessTeam(team, 1, 1.0, t);
  EXPECT_EQ(v.status, msgs::TeamStatus::kDegraded);
  EXPECT_EQ(v.reason,
            "robot 1 protective stop (obstacle data stale); robot 2 0.90 m off its slot; robot 3 input 0.45 s old");
}

}  // namespace
}  // namespace swarmcare::supervisor
