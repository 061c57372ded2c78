// The supervisor core over the in-process bus with a synthetic clock: the test plays the robots
// (poses at 100 Hz, statuses at 10 Hz) and the person, and reads the assignments as a robot does.
#include "swarmcare/supervisor/supervisor_core.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "swarmcare/transport/in_process_bus.h"

namespace swarmcare::supervisor {
namespace {

using transport::Partition;
constexpr std::uint32_t kTeam = 4;
constexpr std::int64_t kMs = 1'000'000;

SupervisorSettings Settings(std::uint32_t id = 1, std::int32_t strength = 100) {
  SupervisorSettings s;
  s.team_id = kTeam;
  s.supervisor_id = id;
  s.ownership_strength = strength;
  s.robot_ids = {3, 2, 1};
  s.shape = formation::Shape::kWedge;
  s.spacing_m = 0.8;
  return s;
}

// The team's robots and person as seen on the bus, plus a robot's view of the assignments.
struct Team {
  explicit Team(transport::Bus& bus)
      : poses(bus.CreateWriter<msgs::RobotPose>(Partition::Team(kTeam))),
        statuses(bus.CreateWriter<msgs::RobotStatus>(Partition::Team(kTeam))),
        person(bus.CreateWriter<msgs::PersonPose>(Partition::Team(kTeam))),
        assignments(bus.CreateReader<msgs::RoleAssignment>(Partition::Team(kTeam))),
        health(bus.CreateReader<msgs::FormationHealth>(Partition::Team(kTeam))) {}

  // Publishes what is due at time t (ms) for the robots in `alive`.
  void Publish(std::int64_t t_ms) {
    const std::int64_t t = t_ms * kMs;
    for (auto& [id, x] : x_m) {
      if (!alive.count(id)) continue;
      poses->Write({kTeam, id, t, 0, x, 0.0, 0.0, 0.0, 0.0, {}});
      if (t_ms % 100 == 0) {
        msgs::RobotStatus s;
        s.team_id = kTeam;
        s.robot_id = id;
        s.stamp_ns = t;
        s.mode = msgs::RobotMode::kFollowing;
        if (const auto cause = stopped_by.find(id); cause != stopped_by.end()) {
          s.mode = msgs::RobotMode::kStopped;
          s.stop_reason = msgs::StopReason::kPersonTooClose;
          s.stop_cause = cause->second;
        }
        s.role_epoch = acted_epoch[id];
        s.role_supervisor_id = acted_supervisor[id];
        statuses->Write(s);
      }
    }
    if (t_ms % 100 == 0) person->Write({kTeam, t, 0, person_x_m, 0.0, 0.0, 0.0, 0.0, {}});
  }
  // What a robot node would act on: the highest epoch.
  void Collect() {
    for (auto& s : assignments->Take()) {
      seen.push_back(s.data);
      if (s.data.epoch > current.epoch) current = s.data;
      for (const auto& slot : current.slots) {
        acted_epoch[slot.robot_id] = current.epoch;
        acted_supervisor[slot.robot_id] = current.supervisor_id;
      }
    }
  }

  std::map<std::uint32_t, double> x_m{{1, 2.0}, {2, 1.0}, {3, 0.0}};  // robot 1 nearest the person
  std::set<std::uint32_t> alive{1, 2, 3};
  std::map<std::uint32_t, msgs::StopCause> stopped_by;  // robots reporting a Figure-6 stop
  std::map<std::uint32_t, std::uint64_t> acted_epoch;
  std::map<std::uint32_t, std::uint32_t> acted_supervisor;
  double person_x_m = 3.0;
  msgs::RoleAssignment current;
  std::vector<msgs::RoleAssignment> seen;
  std::unique_ptr<transport::Writer<msgs::RobotPose>> poses;
  std::unique_ptr<transport::Writer<msgs::RobotStatus>> statuses;
  std::unique_ptr<transport::Writer<msgs::PersonPose>> person;
  std::unique_ptr<transport::Reader<msgs::RoleAssignment>> assignments;
  std::unique_ptr<transport::Reader<msgs::FormationHealth>> health;
};

// Advances the world in 10 ms steps to `end_ms`, stepping the supervisors every 20 ms.
void Advance(Team& team, std::vector<SupervisorCore*> supervisors, std::int64_t& t_ms, std::int64_t end_ms) {
  for (; t_ms < end_ms; t_ms += 10) {
    team.Publish(t_ms);
    if (t_ms % 20 == 0)
      for (SupervisorCore* s : supervisors) s->Step(t_ms * kMs);
    team.Collect();
  }
}

bool EpochsStrictlyGrowPerSupervisorAndNeverRepeatAcrossThem(const std::vector<msgs::RoleAssignment>& seen) {
  std::map<std::uint64_t, std::uint32_t> owner;  // epoch -> supervisor
  std::uint64_t last = 0;
  for (const auto& a : seen) {
    if (a.epoch < last) return false;
    last = a.epoch;
    auto [it, inserted] = owner.emplace(a.epoch, a.supervisor_id);
    if (!inserted && it->second != a.supervisor_id) return false;
  }
  return true;
}

TEST(Supervisor, AssignsTheRobotClosestToThePersonAsLeaderAndSlotsTheOthersInTheFormation) {
  transport::InProcessBus bus;
  Team team(bus);
  SupervisorCore sup(bus, Settings());
  std::int64_t t = 0;
  Advance(team, {&sup}, t, 1000);
  ASSERT_TRUE(sup.active());
  ASSERT_EQ(team.current.epoch, 1u);
  EXPECT_EQ(team.current.leader_robot_id, 1u);
  ASSERT_EQ(team.current.slots.size(), 3u);
  // Followers in preference order (3 before 2), on the wedge's arms: left then right.
  EXPECT_EQ(team.current.slots[1].robot_id, 3u);
  EXPECT_GT(team.current.slots[1].slot_offset_y_m, 0.0);
  EXPECT_EQ(team.current.slots[2].robot_id, 2u);
  EXPECT_LT(team.current.slots[2].slot_offset_y_m, 0.0);
  // Refreshed (same epoch) about every 0.2 s after the listening phase, and health published.
  EXPECT_GE(team.seen.size(), 2u);
  auto health = team.health->Take();
  ASSERT_FALSE(health.empty());
  EXPECT_EQ(health.back().data.epoch, 1u);
  EXPECT_EQ(health.back().data.robots.size(), 3u);
  EXPECT_NEAR(health.back().data.leader_to_person_m, 1.0, 1e-9);
}

// The health entries carry what fired a robot's stop, from its status.
TEST(Supervisor, HealthEntriesCarryWhatFiredARobotsStop) {
  transport::InProcessBus bus;
  Team team(bus);
  team.stopped_by[2] = msgs::StopCause::kSideBeam;
  SupervisorCore sup(bus, Settings());
  std::int64_t t = 0;
  Advance(team, {&sup}, t, 1000);
  auto health = team.health->Take();
  ASSERT_FALSE(health.empty());
  int seen = 0;
  for (const msgs::RobotHealthEntry& e : health.back().data.robots) {
    EXPECT_EQ(e.stop_cause, e.robot_id == 2 ? msgs::StopCause::kSideBeam : msgs::StopCause::kNone) << e.robot_id;
    if (e.robot_id == 2) {
      EXPECT_EQ(e.stop_reason, msgs::StopReason::kPersonTooClose);
    }
    ++seen;
  }
  EXPECT_EQ(seen, 3);
}

TEST(Supervisor, ADeadLeaderIsReplacedWithinTheLeaseAndRejoinsAsAFollower) {
  transport::InProcessBus bus;
  Team team(bus);
  SupervisorSettings settings = Settings();
  SupervisorCore sup(bus, settings);
  std::int64_t t = 0;
  Advance(team, {&sup}, t, 2000);
  ASSERT_EQ(team.current.leader_robot_id, 1u);
  const std::uint64_t before = team.current.epoch;
  team.alive.erase(1);  // kill -9: no more poses
  const std::int64_t killed_ms = t;
  while (team.current.leader_robot_id == 1u && t < killed_ms + 3000) Advance(team, {&sup}, t, t + 10);
  ASSERT_NE(team.current.leader_robot_id, 1u);
  const double reassigned_after_s = static_cast<double>(t - killed_ms) * 1e-3;
  EXPECT_LE(reassigned_after_s, settings.robot_lease_s + 0.05);
  EXPECT_EQ(team.current.leader_robot_id, 2u);  // now the closest to the person
  EXPECT_EQ(team.current.epoch, before + 1);
  for (const auto& slot : team.current.slots) EXPECT_NE(slot.robot_id, 1u);

  // Health names the lost robot... it is no longer assigned; the team is OK again.
  Advance(team, {&sup}, t, t + 500);
  // Robot 1 comes back: it rejoins as the last follower; the lead stays with robot 2.
  team.alive.insert(1);
  Advance(team, {&sup}, t, t + 500);
  EXPECT_EQ(team.current.leader_robot_id, 2u);
  EXPECT_EQ(team.current.epoch, before + 2);
  ASSERT_EQ(team.current.slots.size(), 3u);
  EXPECT_EQ(team.current.slots.back().robot_id, 1u);
  EXPECT_EQ(team.current.slots.back().role, msgs::RobotRole::kFollower);
  EXPECT_TRUE(EpochsStrictlyGrowPerSupervisorAndNeverRepeatAcrossThem(team.seen));
}

TEST(Supervisor, ARobotBackFromTheDeadMayNotLeadDuringItsProbationUnlessNobodyElseCan) {
  transport::InProcessBus bus;
  Team team(bus);
  SupervisorSettings settings = Settings();
  settings.rejoin_probation_s = 5.0;
  SupervisorCore sup(bus, settings);
  std::int64_t t = 0;
  Advance(team, {&sup}, t, 2000);
  ASSERT_EQ(team.current.leader_robot_id, 1u);
  team.alive.erase(1);  // SIGSTOP
  Advance(team, {&sup}, t, t + 1200);
  ASSERT_EQ(team.current.leader_robot_id, 2u);
  // SIGCONT: robot 1 is still 1.5 m nearer the person than the new leader (beyond the 1 m margin).
  team.x_m[2] = 0.5;
  team.alive.insert(1);
  const std::int64_t back_ms = t;
  Advance(team, {&sup}, t, back_ms + 4900);  // hysteresis alone would hand it back after 3 s
  EXPECT_EQ(team.current.leader_robot_id, 2u);
  bool follower = false;
  for (const auto& slot : team.current.slots) follower |= slot.robot_id == 1u && slot.role == msgs::RobotRole::kFollower;
  EXPECT_TRUE(follower);
  // After the probation (plus the 3 s hold) the policy applies again.
  Advance(team, {&sup}, t, back_ms + 5000 + 3200);
  EXPECT_EQ(team.current.leader_robot_id, 1u);

  // On probation but the only live robot: it leads rather than nobody.
  team.alive.erase(1);
  Advance(team, {&sup}, t, t + 1000);
  ASSERT_NE(team.current.leader_robot_id, 1u);
  team.alive.insert(1);
  team.alive.erase(2);
  team.alive.erase(3);
  Advance(team, {&sup}, t, t + 1000);
  EXPECT_EQ(team.current.leader_robot_id, 1u);
  EXPECT_TRUE(EpochsStrictlyGrowPerSupervisorAndNeverRepeatAcrossThem(team.seen));
}

TEST(Supervisor, LeaderHysteresisKeepsTheRoleUntilAnotherIsClearlyCloserForTheHoldTime) {
  transport::InProcessBus bus;
  Team team(bus);
  SupervisorCore sup(bus, Settings());
  std::int64_t t = 0;
  Advance(team, {&sup}, t, 1000);
  ASSERT_EQ(team.current.leader_robot_id, 1u);
  team.person_x_m = -1.5;  // the person turned round: robot 3 is now 1.5 m, robot 1 3.5 m away
  Advance(team, {&sup}, t, t + 2500);
  EXPECT_EQ(team.current.leader_robot_id, 1u);  // not yet: 3 s hold
  Advance(team, {&sup}, t, t + 1000);
  EXPECT_EQ(team.current.leader_robot_id, 3u);
}

TEST(Supervisor, StandbyTakesOverWhenThePrimaryDiesAndARestartedPrimaryDoesNotTakeItBack) {
  transport::InProcessBus bus;
  Team team(bus);
  auto primary = std::make_unique<SupervisorCore>(bus, Settings(1, 100));
  SupervisorSettings standby_settings = Settings(2, 50);
  standby_settings.startup_listen_s = 1.0;
  SupervisorCore standby(bus, standby_settings);
  std::int64_t t = 0;
  Advance(team, {primary.get(), &standby}, t, 2000);
  ASSERT_TRUE(primary->active());
  ASSERT_FALSE(standby.active());
  const std::uint64_t primary_epoch = team.current.epoch;
  EXPECT_EQ(team.current.supervisor_id, 1u);

  primary.reset();  // kill: its writers are gone
  const std::int64_t killed_ms = t;
  while (team.current.supervisor_id != 2u && t < killed_ms + 3000) Advance(team, {&standby}, t, t + 10);
  ASSERT_EQ(team.current.supervisor_id, 2u);
  EXPECT_LE(static_cast<double>(t - killed_ms) * 1e-3, standby_settings.takeover_s + 0.05);
  EXPECT_GT(team.current.epoch, primary_epoch);
  EXPECT_EQ(team.current.leader_robot_id, 1u);  // the same roles, under a newer epoch

  // The old primary restarts: it listens, hears the active standby and stays standby.
  SupervisorCore restarted(bus, Settings(1, 100));
  Advance(team, {&standby, &restarted}, t, t + 3000);
  EXPECT_TRUE(standby.active());
  EXPECT_FALSE(restarted.active());
  EXPECT_EQ(team.current.supervisor_id, 2u);
  EXPECT_TRUE(EpochsStrictlyGrowPerSupervisorAndNeverRepeatAcrossThem(team.seen));
}

TEST(Supervisor, AResumedStalePrimaryStepsDownBeforeWritingAgain) {
  transport::InProcessBus bus;
  Team team(bus);
  SupervisorCore primary(bus, Settings(1, 100));
  SupervisorSettings standby_settings = Settings(2, 50);
  standby_settings.startup_listen_s = 1.0;
  SupervisorCore standby(bus, standby_settings);
  std::int64_t t = 0;
  Advance(team, {&primary, &standby}, t, 2000);
  ASSERT_TRUE(primary.active());
  // SIGSTOP: the primary does not step for 1.5 s; the standby takes over with a newer epoch.
  Advance(team, {&standby}, t, t + 1500);
  ASSERT_TRUE(standby.active());
  const std::uint64_t standby_epoch = standby.assignment().epoch;
  EXPECT_GT(standby_epoch, 1u);
  // SIGCONT: the first cycle sees the newer active supervisor and steps down.
  primary.Step(t * kMs);
  EXPECT_FALSE(primary.active());
  EXPECT_GE(primary.highest_epoch(), standby_epoch);
  Advance(team, {&primary, &standby}, t, t + 1000);
  EXPECT_FALSE(primary.active());
  EXPECT_TRUE(standby.active());
}

TEST(Supervisor, LockstepAssignsTheConfiguredOrderAtOnce) {
  transport::InProcessBus bus;
  Team team(bus);
  SupervisorSettings s = Settings();
  s.lockstep = true;
  s.shape = formation::Shape::kColumn;
  SupervisorCore sup(bus, s);
  // Lockstep endpoints ask for no wall-clock lease (endpoint_options.h), as the nodes' readers do.
  transport::ReaderOptions lockstep_reader;
  lockstep_reader.deadline = lockstep_reader.liveliness_lease = transport::kInfinite;
  team.assignments = bus.CreateReader<msgs::RoleAssignment>(Partition::Team(kTeam), lockstep_reader);
  sup.Step(0);  // before any robot published anything
  team.Collect();
  ASSERT_EQ(team.current.epoch, 1u);
  EXPECT_EQ(team.current.leader_robot_id, 3u);
  ASSERT_EQ(team.current.slots.size(), 3u);
  EXPECT_EQ(team.current.slots[1].robot_id, 2u);
  EXPECT_DOUBLE_EQ(team.current.slots[1].slot_offset_x_m, -0.8);
  EXPECT_DOUBLE_EQ(team.current.slots[2].slot_offset_x_m, -1.6);
}

}  // namespace
}  // namespace swarmcare::supervisor
