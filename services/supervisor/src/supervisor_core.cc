#include "swarmcare/supervisor/supervisor_core.h"

#include <algorithm>
#include <cmath>

#include "swarmcare/control/following_law.h"
#include "swarmcare/services/endpoint_options.h"

namespace swarmcare::supervisor {

namespace {

double Seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
std::int64_t Nanos(double s) { return static_cast<std::int64_t>(s * 1e9); }

bool SameRoles(const msgs::RoleAssignment& a, const msgs::RoleAssignment& b) {
  return a.leader_robot_id == b.leader_robot_id && a.slots == b.slots;
}

std::string Describe(const msgs::RoleAssignment& a) {
  std::string s = "epoch " + std::to_string(a.epoch) + ": leader " + std::to_string(a.leader_robot_id);
  for (const msgs::SlotAssignment& slot : a.slots) {
    if (slot.role != msgs::RobotRole::kFollower) continue;
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, ", robot %u at (%.2f, %.2f)", slot.robot_id,
                  slot.slot_offset_x_m, slot.slot_offset_y_m);
    s += buffer;
  }
  return s;
}

bool FinitePose(const msgs::RobotPose& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.heading_rad);
}

}  // namespace

SupervisorCore::SupervisorCore(transport::Bus& bus, const SupervisorSettings& settings,
                               EventCallback on_event)
    : bus_(bus), settings_(settings), on_event_(std::move(on_event)), leader_policy_(settings.leader_policy) {
  const transport::Partition team = transport::Partition::Team(settings.team_id);
  const transport::ReaderOptions reader = services::ReaderOptionsFor(settings.lockstep);
  const transport::WriterOptions writer = services::WriterOptionsFor(settings.lockstep);
  pose_reader_ = bus.CreateReader<msgs::RobotPose>(team, reader);
  status_reader_ = bus.CreateReader<msgs::RobotStatus>(team, reader);
  person_reader_ = bus.CreateReader<msgs::PersonPose>(team, reader);
  assignment_reader_ = bus.CreateReader<msgs::RoleAssignment>(team, reader);
  heartbeat_reader_ = bus.CreateReader<msgs::SupervisorHeartbeat>(team, reader);
  health_writer_ = bus.CreateWriter<msgs::FormationHealth>(team, writer);
  heartbeat_writer_ = bus.CreateWriter<msgs::SupervisorHeartbeat>(team, writer);
  for (std::uint32_t id : settings.robot_ids) robots_[id];
}

SupervisorCore::~SupervisorCore() = default;

void SupervisorCore::Event(const std::string& what) {
  if (on_event_) on_event_(what);
}

double SupervisorCore::Age(std::int64_t arrival_ns, std::int64_t now_ns) const {
  return arrival_ns < 0 ? -1.0 : Seconds(now_ns - arrival_ns);
}

void SupervisorCore::TakeInputs(std::int64_t now_ns) {
  const bool lockstep = settings_.lockstep;
  // Lockstep: simulated time is the newest stamp; a sample "arrives" at its stamp.
  auto arrival = [&](std::int64_t stamp_ns) { return lockstep ? stamp_ns : now_ns; };
  for (auto& s : pose_reader_->Take()) {
    auto it = robots_.find(s.data.robot_id);
    if (s.data.team_id != settings_.team_id || it == robots_.end() || !FinitePose(s.data)) continue;
    const std::int64_t arrived_ns = arrival(s.data.stamp_ns);
    if (it->second.pose_arrival_ns >= 0 && Age(it->second.pose_arrival_ns, arrived_ns) > settings_.robot_lease_s)
      it->second.returned_ns = arrived_ns;
    it->second.pose = s.data;
    it->second.pose_arrival_ns = arrived_ns;
    it->second.trail.Add({s.data.x_m, s.data.y_m});
    if (lockstep) sim_now_ns_ = std::max(sim_now_ns_, s.data.stamp_ns);
  }
  for (auto& s : status_reader_->Take()) {
    auto it = robots_.find(s.data.robot_id);
    if (s.data.team_id != settings_.team_id || it == robots_.end()) continue;
    it->second.status = s.data;
    it->second.status_arrival_ns = arrival(s.data.stamp_ns);
    // Unfit to lead: faulty, or its own pose or obstacle data stale — once it has started (a
    // robot still starting up waits for the simulation or its drivers; nothing is known against
    // it yet).
    const bool unfit = s.data.mode != msgs::RobotMode::kStarting &&
                       (s.data.health == msgs::RobotHealth::kFault ||
                        s.data.stop_reason == msgs::StopReason::kPoseStale ||
                        s.data.stop_reason == msgs::StopReason::kObstacleDataStale);
    if (!unfit) it->second.unhealthy_since_ns = -1;
    else if (it->second.unhealthy_since_ns < 0) it->second.unhealthy_since_ns = arrival(s.data.stamp_ns);
    if (s.data.role_supervisor_id != 0) highest_epoch_ = std::max(highest_epoch_, s.data.role_epoch);
  }
  for (auto& s : person_reader_->Take()) {
    if (s.data.team_id != settings_.team_id || !std::isfinite(s.data.x_m) || !std::isfinite(s.data.y_m))
      continue;
    person_ = s.data;
    person_arrival_ns_ = arrival(s.data.stamp_ns);
    person_trail_.Add({s.data.x_m, s.data.y_m});
  }
  for (auto& s : assignment_reader_->Take()) {
    if (s.data.team_id != settings_.team_id) continue;
    if (s.data.epoch >= in_effect_.epoch) in_effect_ = s.data;
    highest_epoch_ = std::max(highest_epoch_, s.data.epoch);
  }
  for (auto& s : heartbeat_reader_->Take()) {
    if (s.data.team_id != settings_.team_id || s.data.supervisor_id == settings_.supervisor_id) continue;
    peers_[s.data.supervisor_id] = {s.data, now_ns};
    highest_epoch_ = std::max(highest_epoch_, s.data.epoch);
  }
}

void SupervisorCore::BecomeActive(const std::string& why) {
  transport::WriterOptions options = services::WriterOptionsFor(settings_.lockstep);
  options.ownership_strength = settings_.ownership_strength;
  assignment_writer_ =
      bus_.CreateWriter<msgs::RoleAssignment>(transport::Partition::Team(settings_.team_id), options);
  active_ = true;
  assignment_ = {};  // the next cycle issues a new epoch
  Event("active (" + why + ")");
}

void SupervisorCore::StepDown(const std::string& why) {
  // Deleting the writer hands DDS ownership of the instance to the other supervisor's writer.
  assignment_writer_.reset();
  active_ = false;
  assignment_ = {};
  Event("standby (" + why + ")");
}

void SupervisorCore::UpdateActivity(std::int64_t now_ns) {
  if (settings_.lockstep) {
    if (!active_) BecomeActive("lockstep run: the assignment is fixed before tick 1");
    return;
  }
  const std::int64_t takeover_ns = Nanos(settings_.takeover_s);
  std::vector<const msgs::SupervisorHeartbeat*> active_peers;
  for (const auto& [id, peer] : peers_)
    if (peer.heartbeat.active && now_ns - peer.arrival_ns <= takeover_ns) active_peers.push_back(&peer.heartbeat);

  if (!active_) {
    if (now_ns - started_ns_ < Nanos(settings_.startup_listen_s)) return;  // still listening
    if (active_peers.empty())
      BecomeActive(peers_.empty() ? "no other supervisor" : "no active supervisor heard for " +
                                                              std::to_string(settings_.takeover_s) + " s");
    return;
  }
  // Two active supervisors: the newer epoch keeps the team; then the stronger; then the lower id.
  for (const msgs::SupervisorHeartbeat* peer : active_peers) {
    const std::uint64_t mine = assignment_.epoch;
    const bool peer_wins =
        peer->epoch > mine ||
        (peer->epoch == mine && (peer->ownership_strength > settings_.ownership_strength ||
                                 (peer->ownership_strength == settings_.ownership_strength &&
                                  peer->supervisor_id < settings_.supervisor_id)));
    if (peer_wins) {
      StepDown("supervisor " + std::to_string(peer->supervisor_id) + " is active with epoch " +
               std::to_string(peer->epoch));
      return;
    }
    // We keep the team, but robots may have taken the other's equal epoch: issue a newer one.
    if (peer->epoch >= mine && mine != 0) force_new_epoch_ = true;
  }
  // Robots act on a newer epoch of another supervisor: it took over while we were stalled.
  for (const auto& [id, track] : robots_) {
    if (!track.status || track.status->role_supervisor_id == settings_.supervisor_id ||
        track.status->role_supervisor_id == 0 || Age(track.status_arrival_ns, now_ns) > settings_.takeover_s)
      continue;
    if (track.status->role_epoch > assignment_.epoch && assignment_.epoch != 0) {
      StepDown("robot " + std::to_string(id) + " acts on epoch " + std::to_string(track.status->role_epoch) +
               " of supervisor " + std::to_string(track.status->role_supervisor_id));
      return;
    }
  }
}

bool SupervisorCore::Alive(std::uint32_t robot_id, std::int64_t now_ns) const {
  const RobotTrack& t = robots_.at(robot_id);
  return t.pose_arrival_ns >= 0 && Age(t.pose_arrival_ns, now_ns) <= settings_.robot_lease_s;
}

bool SupervisorCore::HealthyToLead(std::uint32_t robot_id, std::int64_t now_ns) const {
  if (!Alive(robot_id, now_ns)) return false;
  const RobotTrack& t = robots_.at(robot_id);
  if (t.unhealthy_since_ns < 0) return true;
  // The current leader keeps the lead through a short spell of stale inputs.
  const bool leads = assignment_.leader_robot_id == robot_id;
  return leads && Age(t.unhealthy_since_ns, now_ns) < settings_.leader_unhealthy_grace_s;
}

bool SupervisorCore::OnProbation(std::uint32_t robot_id, std::int64_t now_ns) const {
  const RobotTrack& t = robots_.at(robot_id);
  return t.returned_ns >= 0 && Age(t.returned_ns, now_ns) < settings_.rejoin_probation_s;
}

std::optional<double> SupervisorCore::DistanceToPerson(std::uint32_t robot_id, std::int64_t now_ns) const {
  const RobotTrack& t = robots_.at(robot_id);
  if (!t.pose || !person_ || Age(person_arrival_ns_, now_ns) > 2.0) return std::nullopt;
  return std::hypot(t.pose->x_m - person_->x_m, t.pose->y_m - person_->y_m);
}

msgs::RoleAssignment SupervisorCore::Desired(std::int64_t now_ns) {
  const msgs::RoleAssignment& base = assignment_.epoch != 0 ? assignment_ : in_effect_;
  msgs::RoleAssignment a;
  a.team_id = settings_.team_id;
  a.supervisor_id = settings_.supervisor_id;
  std::vector<std::uint32_t> followers;
  if (settings_.lockstep) {
    a.leader_robot_id = settings_.robot_ids.front();
    followers.assign(settings_.robot_ids.begin() + 1, settings_.robot_ids.end());
  } else {
    // Robots on rejoin probation lead only when nobody else can.
    std::vector<formation::LeaderCandidate> candidates;
    bool anyone_off_probation = false;
    for (std::uint32_t id : settings_.robot_ids) {
      candidates.push_back({id, HealthyToLead(id, now_ns), DistanceToPerson(id, now_ns)});
      anyone_off_probation |= candidates.back().healthy && !OnProbation(id, now_ns);
    }
    if (anyone_off_probation)
      for (formation::LeaderCandidate& c : candidates) c.healthy = c.healthy && !OnProbation(c.robot_id, now_ns);
    const bool base_has_leader =
        std::any_of(base.slots.begin(), base.slots.end(),
                    [&](const msgs::SlotAssignment& s) { return s.robot_id == base.leader_robot_id; });
    a.leader_robot_id = leader_policy_.Choose(Seconds(now_ns), base_has_leader ? base.leader_robot_id : 0,
                                              candidates);
    if (a.leader_robot_id == 0) return a;  // nobody can lead: keep what is in effect
    // Followers keep their order (and so their slots); robots that (re)joined go last.
    auto add = [&](std::uint32_t id) {
      if (id != a.leader_robot_id && robots_.count(id) && Alive(id, now_ns) &&
          std::find(followers.begin(), followers.end(), id) == followers.end())
        followers.push_back(id);
    };
    for (const msgs::SlotAssignment& s : base.slots)
      if (s.role == msgs::RobotRole::kFollower) add(s.robot_id);
    if (base_has_leader) add(base.leader_robot_id);  // a leader that lost the lead follows
    for (std::uint32_t id : settings_.robot_ids) add(id);
  }
  a.slots.push_back({a.leader_robot_id, msgs::RobotRole::kLeader, 0.0, 0.0});
  const std::vector<Vec2> offsets =
      formation::FollowerSlotOffsets(settings_.shape, static_cast<int>(followers.size()), settings_.spacing_m);
  for (std::size_t i = 0; i < followers.size(); ++i)
    a.slots.push_back({followers[i], msgs::RobotRole::kFollower, offsets[i].x, offsets[i].y});
  return a;
}

void SupervisorCore::PublishAssignment(std::int64_t now_ns) {
  assignment_.stamp_ns = now_ns;
  assignment_writer_->Write(assignment_);
  last_assignment_write_ns_ = now_ns;
}

void SupervisorCore::PublishHealth(std::int64_t now_ns) {
  msgs::FormationHealth h;
  h.team_id = settings_.team_id;
  h.stamp_ns = now_ns;
  h.epoch = assignment_.epoch;
  h.leader_robot_id = assignment_.leader_robot_id;
  h.supervisor_id = settings_.supervisor_id;
  const RobotTrack* leader = nullptr;
  if (auto it = robots_.find(assignment_.leader_robot_id); it != robots_.end() && it->second.pose)
    leader = &it->second;
  if (leader && person_)
    h.leader_to_person_m = std::hypot(leader->pose->x_m - person_->x_m, leader->pose->y_m - person_->y_m);
  for (const msgs::SlotAssignment& slot : assignment_.slots) {
    const RobotTrack& t = robots_.at(slot.robot_id);
    msgs::RobotHealthEntry e;
    e.robot_id = slot.robot_id;
    e.role = slot.role;
    e.alive = Alive(slot.robot_id, now_ns);
    e.pose_age_s = Age(t.pose_arrival_ns, now_ns);
    e.status_age_s = Age(t.status_arrival_ns, now_ns);
    if (t.status) {
      const msgs::RobotStatus& s = *t.status;
      e.mode = s.mode;
      e.health = s.health;
      e.stop_reason = s.stop_reason;
      e.stop_cause = s.stop_cause;
      e.role_epoch = s.role_epoch;
      e.clearance_m = s.clearance_m;
      e.dropped = s.dropped;
      e.input_age_s = std::max({s.encoder_age_s, s.obstacle_age_s, s.target_age_s});
    }
    if (t.pose) {
      const Vec2 me{t.pose->x_m, t.pose->y_m};
      std::optional<Vec2> target;
      if (slot.role == msgs::RobotRole::kLeader && person_) {
        // The leader's slot: following distance behind the person along the person's path.
        if (const auto p = person_trail_.PointBehind(settings_.leader_following_distance_m))
          target = p->position;
        else
          target = control::SlotOnLineOfSight({person_->x_m, person_->y_m}, me,
                                              settings_.leader_following_distance_m);
      } else if (slot.role == msgs::RobotRole::kFollower && leader) {
        // The slot the robot reports driving to (its place in the column while the team files
        // through a passage), else the assigned one.
        const bool reported = t.status && t.status->role == msgs::RobotRole::kFollower &&
                              t.status->role_epoch == assignment_.epoch;
        const Vec2 offset = reported ? Vec2{t.status->slot_offset_x_m, t.status->slot_offset_y_m}
                                     : Vec2{slot.slot_offset_x_m, slot.slot_offset_y_m};
        // Slots lie on the leader's trail, shifted sideways across it (as the robot node steers,
        // robot_node_core.cc Target(); without its squeeze in narrow passages).
        if (offset.x <= 0.0)
          if (const auto p = leader->trail.PointBehind(-offset.x))
            target = p->position + offset.y * Vec2{-std::sin(p->heading_rad), std::cos(p->heading_rad)};
        if (!target)
          target = control::SlotAtOffset({leader->pose->x_m, leader->pose->y_m, leader->pose->heading_rad},
                                         offset);
      }
      if (target) e.slot_error_m = Norm(me - *target);
    }
    h.robots.push_back(e);
  }
  const TeamVerdict verdict = AssessTeam(h.robots, h.leader_robot_id, h.leader_to_person_m, settings_.thresholds);
  h.team_status = verdict.status;
  h.reason = verdict.reason;
  if (h.team_status != health_.team_status || h.reason.empty() != health_.reason.empty())
    Event(std::string("formation ") +
          (h.team_status == msgs::TeamStatus::kOk         ? "OK"
           : h.team_status == msgs::TeamStatus::kDegraded ? "DEGRADED"
           : h.team_status == msgs::TeamStatus::kLost     ? "LOST"
                                                          : "STOPPED") +
          (h.reason.empty() ? "" : ": " + h.reason));
  health_ = h;
  health_writer_->Write(h);
  last_health_ns_ = now_ns;
}

void SupervisorCore::Step(std::int64_t wall_now_ns) {
  TakeInputs(wall_now_ns);
  const std::int64_t now_ns = settings_.lockstep ? sim_now_ns_ : wall_now_ns;
  if (started_ns_ < 0) started_ns_ = now_ns;
  UpdateActivity(now_ns);

  if (active_) {
    msgs::RoleAssignment desired = Desired(now_ns);
    if (desired.leader_robot_id != 0 &&
        (assignment_.epoch == 0 || force_new_epoch_ || !SameRoles(desired, assignment_))) {
      force_new_epoch_ = false;
      desired.epoch = highest_epoch_ + 1;
      highest_epoch_ = desired.epoch;
      assignment_ = desired;
      PublishAssignment(now_ns);
      Event(Describe(assignment_));
    } else if (assignment_.epoch != 0 && !settings_.lockstep &&
               now_ns - last_assignment_write_ns_ >= Nanos(settings_.assignment_refresh_s)) {
      PublishAssignment(now_ns);  // same epoch: keeps the robots' assignment young
    }
    if (assignment_.epoch != 0 &&
        (last_health_ns_ < 0 || now_ns - last_health_ns_ >= Nanos(settings_.health_period_s)))
      PublishHealth(now_ns);
  }
  if (!settings_.lockstep &&
      (last_heartbeat_ns_ < 0 || now_ns - last_heartbeat_ns_ >= Nanos(settings_.heartbeat_period_s))) {
    msgs::SupervisorHeartbeat hb;
    hb.team_id = settings_.team_id;
    hb.supervisor_id = settings_.supervisor_id;
    hb.stamp_ns = now_ns;
    hb.ownership_strength = settings_.ownership_strength;
    hb.active = active_;
    hb.epoch = active_ ? assignment_.epoch : highest_epoch_;
    heartbeat_writer_->Write(hb);
    last_heartbeat_ns_ = now_ns;
  }
}

}  // namespace swarmcare::supervisor
