// The swarm supervisor's core: turns a team's robot nodes into a team that survives the loss of
// any one process. Wired to topics through transport::Bus (DDS in services/supervisor/src/main.cc,
// the in-process bus in tests).
//
// Topics (the team's partition):
//   reads  RobotPose, RobotStatus (every robot of the team), PersonPose, RoleAssignment (the one
//          in effect), SupervisorHeartbeat (the team's other supervisors);
//   writes RoleAssignment (only while active; exclusive ownership with its strength), the
//          FormationHealth (while active, every health_period_s), SupervisorHeartbeat (always).
//
// Roles and epochs. The active supervisor assigns the leader (formation::LeaderPolicy: the healthy
// robot closest to the person, with hysteresis) and a slot per follower (formation::Shape) to the
// robots that are alive — a robot is dead when its pose has not arrived for robot_lease_s (kill -9,
// SIGSTOP, lost network all look the same) — and writes the assignment with a new epoch whenever
// it changes, and again every assignment_refresh_s. Epochs only grow: a new epoch is one more than
// the highest epoch the supervisor has seen anywhere (its own, other supervisors' heartbeats and
// assignments, and the epochs robots report acting on), so a standby taking over continues the
// sequence and never reuses an epoch. A robot that is alive again after being replaced rejoins at
// the end of the followers; it gets the lead back only through the leader policy.
//
// Active and standby. Every supervisor announces itself (SupervisorHeartbeat, heartbeat_period_s).
// A new supervisor listens startup_listen_s first. A standby becomes active when no active
// supervisor was heard for takeover_s; of two active ones (one resumed after a stall) the one
// with the lower epoch, then the lower strength, then the higher id steps down: it deletes its
// RoleAssignment writer, so DDS exclusive ownership moves to the other writer at once and a stale
// supervisor can never take the team back.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "swarmcare/control/trail.h"
#include "swarmcare/formation/leader_policy.h"
#include "swarmcare/msgs/messages.h"
#include "swarmcare/supervisor/settings.h"
#include "swarmcare/transport/bus.h"

namespace swarmcare::supervisor {

class SupervisorCore {
 public:
  // Called for what an operator wants in the log: taking over, stepping down, a new epoch.
  using EventCallback = std::function<void(const std::string&)>;

  SupervisorCore(transport::Bus& bus, const SupervisorSettings& settings, EventCallback on_event = {});
  ~SupervisorCore();

  // One cycle at now_ns (real time: CLOCK_REALTIME ns, as the robots stamp; lockstep: ignored,
  // simulated time is taken from the pose stamps). Takes what arrived, decides, publishes.
  void Step(std::int64_t now_ns);

  // What to block on between cycles (poses arrive at 100 Hz per robot).
  transport::ReaderBase* wake() { return pose_reader_.get(); }

  bool active() const { return active_; }
  std::uint64_t highest_epoch() const { return highest_epoch_; }
  const msgs::RoleAssignment& assignment() const { return assignment_; }  // epoch 0: none
  const msgs::FormationHealth& health() const { return health_; }

 private:
  struct RobotTrack {
    std::optional<msgs::RobotPose> pose;
    std::int64_t pose_arrival_ns = -1;
    std::optional<msgs::RobotStatus> status;
    std::int64_t status_arrival_ns = -1;
    control::Trail trail;  // for column slots along the leader's trail
    std::int64_t unhealthy_since_ns = -1;  // reports stale inputs since (-1: healthy)
    std::int64_t returned_ns = -1;  // alive again after its lease expired, since (-1: never died)
  };
  struct PeerTrack {
    msgs::SupervisorHeartbeat heartbeat;
    std::int64_t arrival_ns = -1;
  };

  void TakeInputs(std::int64_t now_ns);
  void UpdateActivity(std::int64_t now_ns);
  void BecomeActive(const std::string& why);
  void StepDown(const std::string& why);
  bool Alive(std::uint32_t robot_id, std::int64_t now_ns) const;
  bool HealthyToLead(std::uint32_t robot_id, std::int64_t now_ns) const;
  bool OnProbation(std::uint32_t robot_id, std::int64_t now_ns) const;  // rejoin_probation_s
  std::optional<double> DistanceToPerson(std::uint32_t robot_id, std::int64_t now_ns) const;
  // The assignment the team should have now (leader 0: none possible, keep the current one).
  msgs::RoleAssignment Desired(std::int64_t now_ns);
  void PublishAssignment(std::int64_t now_ns);
  void PublishHealth(std::int64_t now_ns);
  double Age(std::int64_t arrival_ns, std::int64_t now_ns) const;
  void Event(const std::string& what);

  transport::Bus& bus_;
  SupervisorSettings settings_;
  EventCallback on_event_;
  formation::LeaderPolicy leader_policy_;

  std::unique_ptr<transport::Reader<msgs::RobotPose>> pose_reader_;
  std::unique_ptr<transport::Reader<msgs::RobotStatus>> status_reader_;
  std::unique_ptr<transport::Reader<msgs::PersonPose>> person_reader_;
  std::unique_ptr<transport::Reader<msgs::RoleAssignment>> assignment_reader_;
  std::unique_ptr<transport::Reader<msgs::SupervisorHeartbeat>> heartbeat_reader_;
  std::unique_ptr<transport::Writer<msgs::RoleAssignment>> assignment_writer_;  // while active
  std::unique_ptr<transport::Writer<msgs::FormationHealth>> health_writer_;
  std::unique_ptr<transport::Writer<msgs::SupervisorHeartbeat>> heartbeat_writer_;

  std::map<std::uint32_t, RobotTrack> robots_;  // the configured robots
  std::map<std::uint32_t, PeerTrack> peers_;    // other supervisors of the team
  std::optional<msgs::PersonPose> person_;
  std::int64_t person_arrival_ns_ = -1;
  control::Trail person_trail_;

  bool active_ = false;
  bool force_new_epoch_ = false;     // another active supervisor may share our epoch
  std::int64_t started_ns_ = -1;
  std::uint64_t highest_epoch_ = 0;
  msgs::RoleAssignment in_effect_;   // the newest assignment seen on the topic (any supervisor)
  msgs::RoleAssignment assignment_;  // ours while active
  std::int64_t last_assignment_write_ns_ = -1;
  std::int64_t last_heartbeat_ns_ = -1;
  std::int64_t last_health_ns_ = -1;
  std::int64_t sim_now_ns_ = 0;      // lockstep: newest pose stamp
  msgs::FormationHealth health_;
};

}  // namespace swarmcare::supervisor
