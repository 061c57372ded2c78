#include "swarmcare/robot_node/robot_node_core.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>

#include "swarmcare/control/following_law.h"
#include "swarmcare/control/swept_path.h"
#include "swarmcare/services/endpoint_options.h"
#include "swarmcare/services/lockstep.h"

namespace swarmcare::robot_node {

namespace {

using transport::TopicId;

constexpr std::uint64_t kNoLimit = std::numeric_limits<std::uint64_t>::max();
// A sample stamped further ahead of the node's clock than this is from a broken clock or a
// forger; accepting it would make every later genuine sample "out of order" until the node's
// clock caught up with it. 20 ms covers clock jitter between processes of one host.
constexpr double kMaxFutureS = 0.02;
// The leader's slot stays this far outside the allowed distance of her (RobotNodeCore::Target).
constexpr double kSlotMarginFromHerM = 0.1;
// In a detour the moving-obstacle test counts only this far inside the distance the detour keeps
// from its boundary (PersonTooClose).
constexpr double kDetourBoundaryBandM = 0.05;
// Per encoder sample the wheels may turn at most this much more than kMaxWheelRateRadps allows
// over the elapsed time (a jump in the cumulative angle would teleport the pose estimate).
constexpr double kWheelAngleSlackRad = 0.1;
// Approach rates beyond this are not physical (NaN stays allowed: "not yet estimated").
constexpr double kMaxApproachRateMps = 20.0;
// Anything beyond this is not a position in a home or a ward.
constexpr double kMaxCoordinateM = 1e4;
constexpr double kMaxWheelRateRadps = 500.0;

struct Problem {
  DropReason reason;
  std::string what;
};
using Check = std::optional<Problem>;

bool Finite(double v) { return std::isfinite(v); }
template <class... D>
bool AllFinite(D... v) {
  return (Finite(v) && ...);
}

Check CheckSample(const msgs::WheelEncoders& m) {
  if (!AllFinite(m.left_wheel_angle_rad, m.right_wheel_angle_rad, m.left_wheel_speed_radps,
                 m.right_wheel_speed_radps))
    return Problem{DropReason::kNonFinite, "non-finite wheel angle or speed"};
  if (std::abs(m.left_wheel_speed_radps) > kMaxWheelRateRadps ||
      std::abs(m.right_wheel_speed_radps) > kMaxWheelRateRadps)
    return Problem{DropReason::kOutOfRange, "wheel speed beyond 500 rad/s"};
  return std::nullopt;
}

Check CheckSample(const msgs::RfidFix& m) {
  if (!AllFinite(m.x_m, m.y_m, m.std_dev_m))
    return Problem{DropReason::kNonFinite, "non-finite RFID fix"};
  if (std::abs(m.x_m) > kMaxCoordinateM || std::abs(m.y_m) > kMaxCoordinateM || m.std_dev_m < 0.0 ||
      m.std_dev_m > 100.0)
    return Problem{DropReason::kOutOfRange, "RFID fix position or deviation out of range"};
  return std::nullopt;
}

Check CheckSample(const msgs::ProximityRanges& m) {
  if (!Finite(m.max_range_m)) return Problem{DropReason::kNonFinite, "non-finite max range"};
  if (!(m.max_range_m > 0.0) || m.max_range_m > 100.0)
    return Problem{DropReason::kOutOfRange, "max range out of (0, 100] m"};
  for (int i = 0; i < msgs::kProximityRangeCount; ++i) {
    if (!m.valid[i]) continue;
    if (!Finite(m.range_m[i])) return Problem{DropReason::kNonFinite, "non-finite range"};
    if (m.range_m[i] < 0.0 || m.range_m[i] > m.max_range_m * 1.01)
      return Problem{DropReason::kOutOfRange,
                     "range " + std::to_string(m.range_m[i]) + " m outside [0, max range]"};
  }
  return std::nullopt;
}

Check CheckSample(const msgs::ObstacleScan& m) {
  const std::size_t n = m.range_m.size();
  if (m.approach_rate_raw_mps.size() != n || m.approach_rate_compensated_mps.size() != n ||
      m.status.size() != n || n > 4096)
    return Problem{DropReason::kWrongSize, "sector sequences of different lengths"};
  if (!AllFinite(m.first_sector_start_rad, m.sector_width_rad, m.max_range_m))
    return Problem{DropReason::kNonFinite, "non-finite scan geometry"};
  if (!(m.max_range_m > 0.0) || m.max_range_m > 100.0 || m.sector_width_rad < 0.0)
    return Problem{DropReason::kOutOfRange, "scan geometry out of range"};
  auto check_sector = [&](msgs::SectorStatus status, double range) -> Check {
    if (static_cast<std::uint32_t>(status) > static_cast<std::uint32_t>(msgs::SectorStatus::kTooClose))
      return Problem{DropReason::kOutOfRange, "unknown sector status"};
    if (status != msgs::SectorStatus::kObstacle) return std::nullopt;
    if (!Finite(range)) return Problem{DropReason::kNonFinite, "non-finite sector range"};
    if (range < 0.0 || range > m.max_range_m * 1.01)
      return Problem{DropReason::kOutOfRange, "sector range outside [0, max range]"};
    return std::nullopt;
  };
  auto check_rate = [](double rate) -> Check {
    if (std::isinf(rate) || (Finite(rate) && std::abs(rate) > kMaxApproachRateMps))
      return Problem{DropReason::kOutOfRange, "approach rate beyond 20 m/s"};
    return std::nullopt;
  };
  for (std::size_t i = 0; i < 4; ++i) {
    if (auto p = check_sector(m.eq8_status[i], m.eq8_range_m[i])) return p;
    if (auto p = check_rate(m.eq8_approach_rate_raw_mps[i])) return p;
    if (auto p = check_rate(m.eq8_approach_rate_compensated_mps[i])) return p;
  }
  for (std::size_t s = 0; s < n; ++s) {
    if (auto p = check_sector(m.status[s], m.range_m[s])) return p;
    if (auto p = check_rate(m.approach_rate_raw_mps[s])) return p;
    if (auto p = check_rate(m.approach_rate_compensated_mps[s])) return p;
  }
  return std::nullopt;
}

Check CheckSample(const msgs::RobotPose& m) {
  if (!AllFinite(m.x_m, m.y_m, m.heading_rad, m.linear_speed_mps, m.angular_speed_radps))
    return Problem{DropReason::kNonFinite, "non-finite pose"};
  for (double c : m.covariance)
    if (!Finite(c)) return Problem{DropReason::kNonFinite, "non-finite pose covariance"};
  if (std::abs(m.x_m) > kMaxCoordinateM || std::abs(m.y_m) > kMaxCoordinateM ||
      std::abs(m.linear_speed_mps) > 20.0)
    return Problem{DropReason::kOutOfRange, "pose or speed out of range"};
  if (!Finite(m.passage_width_m) || m.passage_width_m < 0.0 || m.passage_width_m > msgs::kOpenPassageWidthM)
    return Problem{DropReason::kOutOfRange, "passage width not in [0, 10] m"};
  return std::nullopt;
}

bool Fresh(std::int64_t stamp_ns, std::int64_t now_ns, double max_age_s) {
  const double age_s = static_cast<double>(now_ns - stamp_ns) * 1e-9;
  return stamp_ns >= 0 && age_s <= max_age_s && age_s >= -kMaxFutureS;
}

double Seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

const char* ToString(DropReason reason) {
  switch (reason) {
    case DropReason::kNonFinite: return "non-finite";
    case DropReason::kOutOfRange: return "out of range";
    case DropReason::kWrongSize: return "wrong size";
    case DropReason::kStale: return "stale";
    case DropReason::kOutOfOrder: return "out of order";
  }
  return "?";
}

RobotNodeCore::RobotNodeCore(transport::Bus& bus, const NodeSettings& settings, DropCallback on_drop)
    : bus_(bus),
      settings_(settings),
      on_drop_(std::move(on_drop)),
      controller_(settings.controller),
      pose_filter_(settings.pose_filter),
      person_tracker_([&] {
        estimation::TargetTrackerParams p;
        p.fix_std_dev_m = settings.pose_filter.fix_std_dev_m;
        return p;
      }()),
      person_trail_smoother_(settings.person_trail_half_window_s),
      obstacles_([&] {
        fusion::SectorFusionSettings f;
        f.proximity_max_age_s = settings.max_obstacle_age_s;
        f.kinect_max_age_s = settings.max_obstacle_age_s;
        f.proximity_layout = settings.controller.proximity;
        return f;
      }(),
                 [&]() -> std::optional<ObstacleMemoryUse> {
                   if (settings.obstacle_memory_lifetime_s <= 0.0) return std::nullopt;
                   ObstacleMemoryUse use;
                   use.memory.lifetime_s = settings.obstacle_memory_lifetime_s;
                   use.kinect_origin_x_m = settings.kinect_origin_x_m;
                   use.path_half_width_m = settings.body_radius_m + 0.05;
                   return use;
                 }(),
                 [&] {
                   NearObjectRule rule;
                   rule.camera_x_m = settings.kinect_origin_x_m;
                   rule.path_half_width_m = settings.body_radius_m + settings.controller.swept_path.lateral_margin_m;
                   return rule;
                 }()) {
  encoders_.topic = TopicId::kWheelEncoders;
  rfid_self_.topic = TopicId::kRfidFix;
  rfid_person_.topic = TopicId::kRfidFix;
  proximity_.topic = TopicId::kProximityRanges;
  scan_.topic = TopicId::kObstacleScan;
  leader_pose_.topic = TopicId::kRobotPose;

  const transport::Partition team = transport::Partition::Team(settings.team_id);
  const transport::ReaderOptions reader = services::ReaderOptionsFor(settings.lockstep);
  const transport::WriterOptions writer = services::WriterOptionsFor(settings.lockstep);
  transport::ReaderOptions deep = reader;
  deep.history_depth = 4;  // own fix and person tag share an instance per kind; a leader may be
                           // one tick ahead of its follower (lockstep.h)
  // Its own sensors and scans from its own partition (transport/topics.h): a teammate's never
  // reach this process.
  const transport::Partition own = transport::Partition::Robot(settings.team_id, settings.robot_id);
  encoder_reader_ = bus.CreateReader<msgs::WheelEncoders>(own, reader);
  rfid_reader_ = bus.CreateReader<msgs::RfidFix>(team, deep);
  proximity_reader_ = bus.CreateReader<msgs::ProximityRanges>(own, reader);
  scan_reader_ = bus.CreateReader<msgs::ObstacleScan>(own, reader);
  // A supervised node may become a follower at any time: it always reads the team's poses.
  if (settings.role == Role::kFollower || settings.supervised)
    pose_reader_ = bus.CreateReader<msgs::RobotPose>(team, deep);
  if (settings.supervised) assignment_reader_ = bus.CreateReader<msgs::RoleAssignment>(team, reader);
  pose_writer_ = bus.CreateWriter<msgs::RobotPose>(team, writer);
  command_writer_ = bus.CreateWriter<msgs::WheelCommand>(team, writer);
  status_writer_ = bus.CreateWriter<msgs::RobotStatus>(team, writer);

  if (settings.initial_pose) pose_filter_.Initialise(*settings.initial_pose, 0.05, 0.05);
  status_.team_id = settings.team_id;
  status_.robot_id = settings.robot_id;
  role_ = settings.role;
  leader_id_ = settings.leader_robot_id;
  slot_offset_m_ = driven_slot_m_ = settings.slot_offset_m;
}

void RobotNodeCore::Drop(TopicId topic, DropReason reason, const std::string& what) {
  auto& d = status_.dropped;
  switch (reason) {
    case DropReason::kNonFinite: ++d.non_finite; break;
    case DropReason::kOutOfRange: ++d.out_of_range; break;
    case DropReason::kWrongSize: ++d.wrong_size; break;
    case DropReason::kStale: ++d.stale; break;
    case DropReason::kOutOfOrder: ++d.out_of_order; break;
  }
  if (on_drop_) on_drop_(topic, reason, what);
}

template <class T>
void RobotNodeCore::Accept(Input<T>& input, const T& sample, std::int64_t now_ns, double max_age_s) {
  if (auto problem = CheckSample(sample)) {
    Drop(input.topic, problem->reason, problem->what);
    return;
  }
  if (sample.stamp_ns <= input.last_stamp_ns) {
    Drop(input.topic, DropReason::kOutOfOrder,
         "stamp " + std::to_string(sample.stamp_ns) + " not after " + std::to_string(input.last_stamp_ns));
    return;
  }
  if (settings_.lockstep) {
    // Simulated time: the sample must belong to a tick not far ahead of ours.
    // Nothing legitimate is ahead of the tick being waited for (lockstep.h).
    if (sample.stamp_ns != services::TickTimeNs(sample.sim_tick) || sample.stamp_ns > now_ns) {
      Drop(input.topic, DropReason::kOutOfRange, "stamp does not match its simulation tick");
      return;
    }
  } else {
    if (Seconds(sample.stamp_ns - now_ns) > kMaxFutureS) {
      Drop(input.topic, DropReason::kOutOfRange, "stamped in the future");
      return;
    }
  }
  if (Seconds(now_ns - sample.stamp_ns) > max_age_s) {
    Drop(input.topic, DropReason::kStale,
         "older than " + std::to_string(max_age_s) + " s");
    return;
  }
  if constexpr (std::is_same_v<T, msgs::WheelEncoders>) {
    // The cumulative angles may advance only as far as the wheel speed limit allows.
    if (!input.pending.empty() || have_encoders_) {
      const msgs::WheelEncoders& prev = input.pending.empty() ? last_encoders_ : input.pending.back();
      const double dt_s = Seconds(sample.stamp_ns - prev.stamp_ns);
      const double limit = kMaxWheelRateRadps * dt_s + kWheelAngleSlackRad;
      if (std::abs(sample.left_wheel_angle_rad - prev.left_wheel_angle_rad) > limit ||
          std::abs(sample.right_wheel_angle_rad - prev.right_wheel_angle_rad) > limit) {
        Drop(input.topic, DropReason::kOutOfRange, "wheel angle jumped");
        return;
      }
    }
  }
  input.last_stamp_ns = sample.stamp_ns;
  input.last_tick = std::max(input.last_tick, sample.sim_tick);
  input.pending.push_back(sample);
}

void RobotNodeCore::Drain(std::int64_t now_ns) {
  const std::uint32_t me = settings_.robot_id;
  // A sample can arrive a little before the node's clock reaches its stamp's tick (lockstep) or
  // be slightly older than the limit that applies at use: the acceptance limit is generous, the
  // freshness limits are applied when deciding the mode.
  const double accept_age_s = settings_.lockstep ? 1e9 : 1.0;
  for (auto& s : encoder_reader_->Take())
    if (s.data.robot_id == me) Accept(encoders_, s.data, now_ns, accept_age_s);
  for (auto& s : rfid_reader_->Take()) {
    if (s.data.robot_id != me) continue;
    if (!s.data.valid) {  // a miss or dropout: no data, nothing wrong
      auto& input = s.data.kind == msgs::RfidFixKind::kRobotSelf ? rfid_self_ : rfid_person_;
      if (s.data.stamp_ns > input.last_stamp_ns) input.last_tick = std::max(input.last_tick, s.data.sim_tick);
      continue;
    }
    Accept(s.data.kind == msgs::RfidFixKind::kRobotSelf ? rfid_self_ : rfid_person_, s.data, now_ns,
           accept_age_s);
  }
  for (auto& s : proximity_reader_->Take())
    if (s.data.robot_id == me) Accept(proximity_, s.data, now_ns, accept_age_s);
  for (auto& s : scan_reader_->Take())
    if (s.data.robot_id == me) Accept(scan_, s.data, now_ns, accept_age_s);
  if (assignment_reader_)
    for (auto& s : assignment_reader_->Take()) OnAssignment(s.data, now_ns);
  if (pose_reader_)
    for (auto& s : pose_reader_->Take())
      if (role_ == Role::kFollower && s.data.robot_id == leader_id_)
        Accept(leader_pose_, s.data, now_ns, accept_age_s);
}

void RobotNodeCore::OnAssignment(const msgs::RoleAssignment& a, std::int64_t now_ns) {
  const TopicId topic = TopicId::kRoleAssignment;
  // Checked like every input: an assignment that cannot be acted on is dropped whole.
  if (a.team_id != settings_.team_id || a.epoch == 0 || a.slots.size() > 64)
    return Drop(topic, DropReason::kOutOfRange, "assignment for another team, epoch 0 or > 64 slots");
  std::uint32_t leaders = 0;
  for (std::size_t i = 0; i < a.slots.size(); ++i) {
    const msgs::SlotAssignment& slot = a.slots[i];
    if (!AllFinite(slot.slot_offset_x_m, slot.slot_offset_y_m))
      return Drop(topic, DropReason::kNonFinite, "non-finite slot offset");
    if (std::abs(slot.slot_offset_x_m) > 10.0 || std::abs(slot.slot_offset_y_m) > 10.0 ||
        slot.robot_id == 0 ||
        (slot.role != msgs::RobotRole::kLeader && slot.role != msgs::RobotRole::kFollower))
      return Drop(topic, DropReason::kOutOfRange, "slot offset beyond 10 m, robot id 0 or no role");
    for (std::size_t j = 0; j < i; ++j)
      if (a.slots[j].robot_id == slot.robot_id)
        return Drop(topic, DropReason::kOutOfRange, "robot listed twice");
    if (slot.role == msgs::RobotRole::kLeader) {
      ++leaders;
      if (slot.robot_id != a.leader_robot_id)
        return Drop(topic, DropReason::kOutOfRange, "leader slot does not match leader_robot_id");
    }
  }
  if (leaders != 1) return Drop(topic, DropReason::kOutOfRange, "not exactly one leader");

  const bool have = assignment_.epoch != 0;
  if (have && a.epoch < assignment_.epoch)  // the fencing token: never go back
    return Drop(topic, DropReason::kOutOfOrder,
                "epoch " + std::to_string(a.epoch) + " older than " + std::to_string(assignment_.epoch));
  if (have && a.epoch == assignment_.epoch) {
    // The active supervisor's refresh: same epoch, same writer, same content.
    if (a.supervisor_id != assignment_.supervisor_id || a.slots != assignment_.slots ||
        a.leader_robot_id != assignment_.leader_robot_id)
      return Drop(topic, DropReason::kOutOfOrder,
                  "epoch " + std::to_string(a.epoch) + " reused by supervisor " +
                      std::to_string(a.supervisor_id));
  } else {
    ActOn(a);
  }
  assignment_.stamp_ns = std::max(assignment_.stamp_ns, a.stamp_ns);
  assignment_received_ns_ = now_ns;
  if (unconfirmed_since_ns_ >= 0 && a.stamp_ns >= unconfirmed_since_ns_) unconfirmed_since_ns_ = -1;
}

void RobotNodeCore::ActOn(const msgs::RoleAssignment& a) {
  const std::uint32_t old_leader = leader_id_;
  assignment_ = a;
  role_ = Role::kUnassigned;
  leader_id_ = 0;
  std::vector<Vec2> follower_slots;
  for (const msgs::SlotAssignment& slot : a.slots) {
    if (slot.role == msgs::RobotRole::kFollower) follower_slots.push_back({slot.slot_offset_x_m, slot.slot_offset_y_m});
    if (slot.robot_id != settings_.robot_id) continue;
    if (slot.role == msgs::RobotRole::kLeader) {
      role_ = Role::kLeader;
    } else {
      role_ = Role::kFollower;
      leader_id_ = a.leader_robot_id;
      slot_offset_m_ = driven_slot_m_ = {slot.slot_offset_x_m, slot.slot_offset_y_m};
      filing_index_ = follower_slots.size() - 1;
    }
  }
  filing_plan_.reset();
  if (role_ == Role::kFollower) filing_plan_.emplace(follower_slots);
  if (leader_id_ != old_leader) {  // another robot's trail and stamps: start afresh
    passage_marks_.clear();
    trail_position_m_.reset();
    leader_trail_.Clear();
    leader_pose_.pending.clear();
    leader_pose_.last_stamp_ns = -1;
    leader_stamp_ns_ = -1;
  }
}

msgs::StopReason RobotNodeCore::RoleProblem(std::int64_t now_ns) const {
  if (!settings_.supervised) return msgs::StopReason::kNone;
  if (assignment_.epoch == 0) return msgs::StopReason::kNoRole;
  // Lockstep: assignment refreshes come at wall-clock pace, not simulated time; the run's roles
  // are fixed before tick 1.
  if (!settings_.lockstep) {
    if (Seconds(now_ns - assignment_received_ns_) > settings_.max_assignment_age_s)
      return msgs::StopReason::kAssignmentExpired;
    if (unconfirmed_since_ns_ >= 0) return msgs::StopReason::kRoleUnconfirmed;
  }
  if (role_ == Role::kUnassigned) return msgs::StopReason::kNoRole;
  return msgs::StopReason::kNone;
}

void RobotNodeCore::ApplyUpTo(std::uint64_t own_limit, std::uint64_t other_limit) {
  auto apply = [](auto& input, std::uint64_t limit, auto&& fn) {
    auto& q = input.pending;
    std::size_t used = 0;
    for (; used < q.size() && q[used].sim_tick <= limit; ++used) fn(q[used]);
    q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(used));
  };
  apply(encoders_, own_limit, [&](const msgs::WheelEncoders& m) {
    pose_filter_.PredictWheelAngles(m.right_wheel_angle_rad, m.left_wheel_angle_rad);
    if (have_encoders_) {
      // The obstacle memory's dead reckoning: the arc the wheels turned since the last sample (eq 3
      // integrated), before any scan of this step is placed; nothing while the encoders are silent.
      const dynamics::BodyParams& body = settings_.controller.body;
      const double right_m = body.wheel_radius_m * (m.right_wheel_angle_rad - last_encoders_.right_wheel_angle_rad);
      const double left_m = body.wheel_radius_m * (m.left_wheel_angle_rad - last_encoders_.left_wheel_angle_rad);
      obstacles_.AdvanceBy(0.5 * (right_m + left_m), (right_m - left_m) / (2.0 * body.half_track_m));
    }
    last_encoders_ = m;
    have_encoders_ = true;
    encoder_stamp_ns_ = m.stamp_ns;
  });
  apply(rfid_self_, own_limit, [&](const msgs::RfidFix& m) {
    if (pose_filter_.UpdateFix(m.x_m, m.y_m, m.std_dev_m) == estimation::FixResult::kRejectedOutlier)
      ++status_.dropped.out_of_range;
  });
  apply(rfid_person_, own_limit, [&](const msgs::RfidFix& m) {
    if (person_tracker_.Update(Seconds(m.stamp_ns), {m.x_m, m.y_m}, m.std_dev_m)) {
      person_fix_stamp_ns_ = m.stamp_ns;
      if (settings_.person_trail_half_window_s > 0.0) {
        if (person_tracker_.restarts() != person_track_restarts_) {  // a new track: a new average
          person_track_restarts_ = person_tracker_.restarts();
          person_trail_smoother_.Clear();
        }
        for (const Vec2 point : person_trail_smoother_.Add(Seconds(m.stamp_ns), {m.x_m, m.y_m}))
          person_trail_.Add(point);
      } else {
        person_trail_.Add(person_tracker_.state().position_m);
      }
    }
  });
  apply(proximity_, own_limit, [&](const msgs::ProximityRanges& m) { obstacles_.OnProximity(m); });
  apply(scan_, own_limit, [&](const msgs::ObstacleScan& m) {
    // The body this robot follows stands still at times and then walks off: not an obstacle to
    // remember (the person for a leader, the leader for a follower).
    // (Without the obstacle memory there is nothing to leave out.)
    std::optional<FollowedBody> followed;
    if (obstacles_.has_memory()) followed = FollowedBodyAt(m.stamp_ns);
    const Pose2D me = pose_filter_.estimate().pose;
    obstacles_.OnScan(m, followed ? std::optional<Vec2>(WorldToRobot(me, followed->centre_m)) : std::nullopt,
                      followed ? followed->radius_m : 0.0);
  });
  apply(leader_pose_, other_limit, [&](const msgs::RobotPose& m) {
    leader_ = m;
    leader_stamp_ns_ = m.stamp_ns;
    leader_trail_.Add({m.x_m, m.y_m});
    // The leader scouts: where the passage ahead of it is narrower than the formation (but not
    // blocked: a wall straight ahead is a turn, not a passage) the followers file.
    if (filing_plan_) {
      const double blocked_m = 2.0 * (settings_.body_radius_m + kFilingMarginM);
      const Pose2D at{m.x_m, m.y_m, m.heading_rad};
      if (m.passage_width_m > blocked_m &&
          m.passage_width_m < filing_plan_->needed_width_m(settings_.body_radius_m, kFilingMarginM) &&
          (passage_marks_.empty() ||
           Norm(Vec2{at.x_m, at.y_m} - Vec2{passage_marks_.back().x_m, passage_marks_.back().y_m}) > 0.25)) {
        passage_marks_.push_back(at);
        if (passage_marks_.size() > 32) passage_marks_.pop_front();
      }
    }
  });
}

bool RobotNodeCore::NewOwnEncoders(std::int64_t now_ns) {
  Drain(now_ns);
  // Real time applies everything pending at each step, so pending encoders are new since the last.
  return !encoders_.pending.empty();
}

bool RobotNodeCore::WaitForPeers(transport::Duration timeout) {
  if (assignment_reader_ && assignment_.epoch == 0) {
    assignment_reader_->WaitForData(timeout);
    for (auto& s : assignment_reader_->Take()) OnAssignment(s.data, 0);
    if (assignment_.epoch == 0) return false;
  }
  return settings_.followers == 0 || pose_writer_->WaitForReaders(settings_.followers, timeout);
}

bool RobotNodeCore::InputsReady(std::uint64_t tick) { return MissingInput(tick) == nullptr; }

transport::ReaderBase* RobotNodeCore::MissingInput(std::uint64_t tick) {
  using services::IsDue;
  using services::LockstepInput;
  Drain(services::TickTimeNs(tick));
  if (encoders_.last_tick < tick) return encoder_reader_.get();
  if (IsDue(LockstepInput::kProximity, tick) && proximity_.last_tick < tick) return proximity_reader_.get();
  if (IsDue(LockstepInput::kRfid, tick)) {
    if (rfid_self_.last_tick < tick) return rfid_reader_.get();
    // Every robot reads her tag (the Figure-6 stop keeps each of them off her).
    if (rfid_person_.last_tick < tick) return rfid_reader_.get();
  }
  if (settings_.require_kinect && IsDue(LockstepInput::kDepthFrame, tick) && scan_.last_tick < tick)
    return scan_reader_.get();
  if (role_ == Role::kFollower && tick >= 2 && leader_pose_.last_tick < tick - 1) return pose_reader_.get();
  return nullptr;
}

Vec2 RobotNodeCore::FilingOffset(std::int64_t now_ns) {
  if (!filing_plan_ || filing_plan_->full_progress_m() == 0.0) return slot_offset_m_;
  // File until this follower is past every passage the leader scouted: a passage lies up to the
  // scouting range ahead of the leader's pose where it saw it (the mark), so a mark is passed
  // when the robot is that far plus a margin beyond it along the leader's heading there. Every
  // follower moves through the same plan at the same rate.
  const Pose2D me = pose_filter_.estimate().pose;
  while (!passage_marks_.empty()) {
    const Pose2D& mark = passage_marks_.front();
    const double beyond_m = Dot(Vec2{me.x_m - mark.x_m, me.y_m - mark.y_m},
                                Vec2{std::cos(mark.heading_rad), std::sin(mark.heading_rad)});
    if (beyond_m < kScoutAheadM + kFilingClearAfterM) break;
    passage_marks_.pop_front();
  }
  const bool filing = !passage_marks_.empty();
  const double dt_s = filing_stamp_ns_ >= 0 ? std::max(0.0, Seconds(now_ns - filing_stamp_ns_)) : 0.0;
  filing_stamp_ns_ = now_ns;
  filing_progress_m_ = std::clamp(filing_progress_m_ + (filing ? 1.0 : -1.0) * kFilingRateMps * dt_s, 0.0,
                                  filing_plan_->full_progress_m());
  return filing_plan_->OffsetAt(filing_index_, filing_progress_m_);
}

std::optional<control::FollowTarget> RobotNodeCore::Target(std::int64_t now_ns,
                                                           const std::array<double, 4>& obstacle_distance_m,
                                                           msgs::StopReason* stale_reason) {
  const Pose2D me = pose_filter_.estimate().pose;
  if (role_ == Role::kUnassigned) return std::nullopt;  // RoleProblem stopped the robot already
  if (role_ == Role::kFollower) {
    if (!Fresh(leader_stamp_ns_, now_ns, settings_.max_leader_pose_age_s)) {
      *stale_reason = msgs::StopReason::kTargetStale;
      return std::nullopt;
    }
    const Pose2D leader{leader_.x_m, leader_.y_m, leader_.heading_rad};
    // Slots are taken along the leader's trail: the point -x behind the leader on the path it
    // drove, shifted sideways by y across that path. A column follower (y = 0) walks where the
    // leader drove and does not swing round at corners; a wedge or line-abreast follower keeps
    // its lateral place beside the leader's path. Formation squeeze: in a passage narrower than
    // the formation (a doorway, a corridor) the sideways shift shrinks to what the robot's own
    // sensors leave on that side — the nearest obstacle the Kinect sees within 1.2 m ahead, or
    // its side proximity sensor (d_3 left, d_0 right; eq 8) — minus body radius and a margin, so
    // the follower moves in towards the path the leader found free and spreads out again after.
    const Vec2 offset = FilingOffset(now_ns);
    driven_slot_m_ = offset;
    double lateral_m = offset.y;
    auto squeezed = [&](const control::Trail::Point& at) {
      if (offset.y == 0.0) return 0.0;
      const bool left = offset.y > 0.0;
      constexpr double kAheadM = 1.2, kMarginM = 0.1;
      const ProximityMount& side_sensor = settings_.controller.proximity[left ? 3 : 0];
      const double side_m = std::min(
          obstacles_.LateralClearance(now_ns, settings_.max_obstacle_age_s, left, kAheadM),
          std::abs(side_sensor.y_m) + obstacle_distance_m[left ? 3 : 0]);
      const double room_m = side_m - settings_.body_radius_m - kMarginM;  // < 0: move in
      // The robot's own place across the trail (positive: on the slot's side).
      const Vec2 normal{-std::sin(at.heading_rad), std::cos(at.heading_rad)};
      const double own_side_m = std::copysign(1.0, offset.y) * Dot(Vec2{me.x_m, me.y_m} - at.position, normal);
      double allowed_m = std::clamp(own_side_m + room_m, 0.0, std::abs(offset.y));
      // The camera loses a door frame from view just before passing it (field of view +-28.5
      // deg): spread out again only slowly, so the squeeze holds while the frame goes by.
      constexpr double kSpreadRateMps = 0.15;
      if (squeeze_stamp_ns_ >= 0)
        allowed_m = std::min(allowed_m, squeeze_allowed_m_ + kSpreadRateMps * Seconds(now_ns - squeeze_stamp_ns_));
      squeeze_allowed_m_ = allowed_m;
      squeeze_stamp_ns_ = now_ns;
      return std::copysign(allowed_m, offset.y);
    };
    if (offset.x <= 0.0) {
      // A follower far behind its slot aims at the trail a little ahead of itself (a carrot)
      // rather than straight at the slot: straight would cut the corner the leader drove round,
      // through the door frame it filed through.
      // Its own place on the trail only moves on (a trail that crosses itself, out and back along
      // one line, must not pull it back onto the older leg).
      double behind_m = -offset.x;
      const double odometer_m = leader_trail_.odometer_m();
      const double lo_m = trail_position_m_ ? odometer_m - (*trail_position_m_ + 1.5) : behind_m;
      const double hi_m = trail_position_m_ ? odometer_m - (*trail_position_m_ - 0.3) : behind_m + 8.0;
      if (const auto mine = leader_trail_.NearestDistanceBehind({me.x_m, me.y_m}, std::max(0.0, lo_m), hi_m)) {
        trail_position_m_ = odometer_m - *mine;
        behind_m = std::max(behind_m, *mine - kCarrotAheadM);
      }
      std::optional<control::Trail::Point> on_trail;
      if (behind_m > 0.0) on_trail = leader_trail_.PointBehind(behind_m);
      else if (leader_trail_.length_m() > 0.05) on_trail = leader_trail_.PointBehind(0.0);
      if (on_trail) {
        const double h = on_trail->heading_rad;
        lateral_m = squeezed(*on_trail);
        const Vec2 slot = on_trail->position + lateral_m * Vec2{-std::sin(h), std::cos(h)};
        return control::FollowTarget{slot, h, leader_.linear_speed_mps};
      }
    }
    return control::FollowTarget{control::SlotAtOffset(leader, {offset.x, lateral_m}), leader_.heading_rad,
                                 leader_.linear_speed_mps};
  }
  if (!Fresh(person_fix_stamp_ns_, now_ns, settings_.max_person_fix_age_s)) {
    *stale_reason = msgs::StopReason::kTargetStale;
    return std::nullopt;
  }
  const estimation::TargetState person = person_tracker_.PredictedAt(Seconds(now_ns));
  const double speed = person.speed_mps();
  const double distance = settings_.controller.following.following_distance_m;
  // Walk where the person walked: the slot is `distance` behind the person along their trail.
  // The trail ends half a smoothing window behind her (CentredAverage): that stretch, taken as
  // straight, counts towards the distance. Until the trail is long enough (start-up) keep the
  // distance on the line of sight.
  double not_yet_on_trail_m = 0.0;
  if (settings_.person_trail_half_window_s > 0.0)
    if (const auto trail_end = person_trail_.PointBehind(0.0))
      not_yet_on_trail_m = Norm(person.position_m - trail_end->position);
  if (const auto on_trail = person_trail_.PointBehind(std::max(distance - not_yet_on_trail_m, 0.0))) {
    // Not inside her allowed distance (control::SlotOutside: a curled trail), and a margin more:
    // the robot would drive at her until the Figure-6 stop, which its pose and her tag's noise
    // (~0.1 m on the gap) fire late.
    const double min_centre_m = settings_.allowed_person_distance_m + kSlotMarginFromHerM +
                                settings_.body_radius_m + settings_.person_radius_m;
    return control::FollowTarget{
        control::SlotOutside(on_trail->position, person.position_m, {me.x_m, me.y_m}, min_centre_m),
        on_trail->heading_rad, speed};
  }
  const double heading = speed > 0.05 ? std::atan2(person.velocity_mps.y, person.velocity_mps.x)
                                      : me.heading_rad;
  return control::FollowTarget{
      control::SlotOnLineOfSight(person.position_m, {me.x_m, me.y_m}, distance), heading, speed};
}

std::optional<RobotNodeCore::FollowedBody> RobotNodeCore::FollowedBodyAt(std::int64_t at_ns) const {
  if (role_ == Role::kLeader && Fresh(person_fix_stamp_ns_, at_ns, settings_.max_person_fix_age_s))
    return FollowedBody{person_tracker_.PredictedAt(Seconds(at_ns)).position_m,
                        settings_.person_radius_m + kFollowedMarginM};
  if (role_ == Role::kFollower && Fresh(leader_stamp_ns_, at_ns, settings_.max_leader_pose_age_s))
    return FollowedBody{{leader_.x_m, leader_.y_m}, settings_.body_radius_m + kFollowedMarginM};
  return std::nullopt;
}

std::optional<double> RobotNodeCore::RehabiliteeGap(std::int64_t now_ns) const {
  if (role_ == Role::kUnassigned || !Fresh(person_fix_stamp_ns_, now_ns, settings_.max_person_fix_age_s))
    return std::nullopt;
  const Pose2D me = pose_filter_.estimate().pose;
  const Vec2 person = person_tracker_.PredictedAt(Seconds(now_ns)).position_m;
  return Norm(person - Vec2{me.x_m, me.y_m}) - settings_.body_radius_m - settings_.person_radius_m;
}

Vec2 RobotNodeCore::NearestHer(std::int64_t now_ns) const {
  const Pose2D me = pose_filter_.estimate().pose;
  const Vec2 tracked = person_tracker_.PredictedAt(Seconds(now_ns)).position_m;
  const std::optional<Vec2> stopped = person_tracker_.RecentFixMean();
  if (!stopped) return tracked;
  const Vec2 here{me.x_m, me.y_m};
  return Norm(*stopped - here) < Norm(tracked - here) ? *stopped : tracked;
}

double RobotNodeCore::ForwardSpeedLimitForHer(std::int64_t now_ns) const {
  if (settings_.person_approach_deceleration_mps2 <= 0.0 || role_ == Role::kUnassigned ||
      !Fresh(person_fix_stamp_ns_, now_ns, settings_.max_person_fix_age_s))
    return std::numeric_limits<double>::infinity();
  const Vec2 her = WorldToRobot(pose_filter_.estimate().pose, NearestHer(now_ns));
  control::SweptPathParams braking = settings_.controller.swept_path;
  braking.deceleration_mps2 = settings_.person_approach_deceleration_mps2;
  braking.stop_margin_m = settings_.person_approach_margin_m;
  const double limit =
      control::SpeedLimitBeforeDisc(her, settings_.person_radius_m + settings_.allowed_person_distance_m, braking);
  return std::isnan(limit) ? 0.0 : limit;
}

RobotNodeCore::GapAhead RobotNodeCore::RehabiliteeGapAhead(std::int64_t now_ns, double gap_now_m,
                                                           const dynamics::BodyVelocity& own) const {
  if (settings_.person_lookahead_s <= 0.0) return {gap_now_m, gap_now_m};
  // Both move on as they move now: the robot along the arc of its wheel speed and turn rate, she
  // along her track. (Straight ahead is not enough: turning at 1.5 rad/s the heading changes by
  // 0.45 rad in 0.3 s, and in setup g at 48.7 s the leader turned into her way so.)
  const double ahead_s = settings_.person_lookahead_s;
  const Pose2D me = pose_filter_.estimate().pose;
  const Vec2 me_then = RobotToWorld(me, dynamics::DisplacementAlongArc(own, ahead_s));
  const double radii = settings_.body_radius_m + settings_.person_radius_m;
  GapAhead out{Norm(person_tracker_.PredictedAt(Seconds(now_ns)).position_m - me_then) - radii,
               Norm(person_tracker_.PredictedAt(Seconds(now_ns) + ahead_s).position_m - me_then) - radii};
  if (!std::isfinite(out.robot_moves_m)) out.robot_moves_m = gap_now_m;
  if (!std::isfinite(out.both_move_m)) out.both_move_m = gap_now_m;
  return out;
}

std::optional<control::FollowTarget> RobotNodeCore::MakeRoom(std::int64_t now_ns, std::optional<double> gap,
                                                             bool stopped_for_her) {
  if (settings_.make_room_after_s <= 0.0 || !gap) {
    making_room_.reset();
    stopped_for_her_since_ns_ = -1;
    return std::nullopt;
  }
  const estimation::TargetState person = person_tracker_.PredictedAt(Seconds(now_ns));
  const Pose2D me = pose_filter_.estimate().pose;
  constexpr double kStandingM = 0.15;  // she waits (a walking person passes by herself)
  constexpr double kArrivedM = 0.1;
  if (making_room_) {
    // Done once she has room (the allowed distance and a body's width more), the robot is there,
    // or it takes too long (an obstacle ahead holds it).
    const bool room = *gap >= settings_.allowed_person_distance_m + 2.0 * settings_.person_radius_m;
    const bool there = Norm(making_room_->goal_m - Vec2{me.x_m, me.y_m}) < kArrivedM;
    if (room || there || now_ns >= making_room_->until_ns) {
      making_room_.reset();
      stopped_for_her_since_ns_ = -1;
      return std::nullopt;
    }
    return control::FollowTarget{making_room_->goal_m, making_room_->heading_rad, 0.0};
  }
  // She stands: stays within kStandingM of where the wait began (her tracked speed is too noisy
  // at a standstill, ±0.15 m/s, to tell).
  if (!stopped_for_her ||
      (stopped_for_her_since_ns_ >= 0 && Norm(person.position_m - waiting_person_m_) > kStandingM)) {
    stopped_for_her_since_ns_ = -1;
    return std::nullopt;
  }
  if (stopped_for_her_since_ns_ < 0) {
    stopped_for_her_since_ns_ = now_ns;
    waiting_person_m_ = person.position_m;
  }
  if (Seconds(now_ns - stopped_for_her_since_ns_) < settings_.make_room_after_s) return std::nullopt;
  Vec2 away = Vec2{me.x_m, me.y_m} - person.position_m;
  const double norm = Norm(away);
  away = norm > 1e-6 ? (1.0 / norm) * away : Vec2{std::cos(me.heading_rad), std::sin(me.heading_rad)};
  making_room_ = RoomMaking{Vec2{me.x_m, me.y_m} + settings_.make_room_distance_m * away,
                            std::atan2(away.y, away.x),
                            now_ns + static_cast<std::int64_t>(settings_.make_room_timeout_s * 1e9)};
  ++status_.make_room_manoeuvres;
  return control::FollowTarget{making_room_->goal_m, making_room_->heading_rad, 0.0};
}

msgs::StopCause RobotNodeCore::PersonTooClose(std::int64_t now_ns, const dynamics::BodyVelocity& own) const {
  if (const std::optional<double> gap = RehabiliteeGap(now_ns)) {
    const GapAhead ahead = RehabiliteeGapAhead(now_ns, *gap, own);
    if (!making_room_) {
      if (std::min(*gap, ahead.both_move_m) < settings_.allowed_person_distance_m) return msgs::StopCause::kRehabilitee;
    } else if (ahead.both_move_m < settings_.allowed_person_distance_m) {
      // Making room starts inside the allowed distance of her, so only closing in counts: the
      // robot's own motion towards her (an obstacle behind it turned it her way: g_family seed 65
      // crept to 0.16 m of her so), or she set off towards where it is going (0.15 m in 0.3 s at
      // 0.5 m/s). Her track's speed noise while she stands, σ ≈ 0.1 m/s per axis with 5 cm fixes
      // at 10 Hz, moves the predicted gap by 3 cm (1σ) at the default look-ahead, so kSheClosesM
      // (1.7σ) holds the manoeuvre for stop_hold_s now and then; it goes on after. Turning on the
      // spot the robot has no forward speed (the following law): kRobotClosesM (6.7 mm/s at 0.3 s)
      // is above the wheel-speed noise.
      constexpr double kRobotClosesM = 0.002, kSheClosesM = 0.05;
      if (ahead.robot_moves_m < *gap - kRobotClosesM || ahead.both_move_m < *gap - kSheClosesM)
        return msgs::StopCause::kRehabilitee;
    }
  }
  // Turning away on the spot in a local-minimum detour, the robot's disc sweeps no new ground, so
  // nothing can be run into; yet the nearest point of the obstacle it turns away from slides along
  // the sectors and reads as approaching (setup d: three stops, 2.3 s in all, while the leader
  // turned from the low table). The moving-obstacle test waits until the robot drives again; the
  // rehabilitee's gap above still counts.
  if (last_control_.escape.phase == control::EscapePhase::kTurnAway && std::abs(own.speed_mps) < kOnTheSpotMps)
    return msgs::StopCause::kNone;
  ObstacleInputs::MovingObstacleTest test;
  // A passer-by's allowed distance (robot_node.proto moving_obstacle_distance_m). By default it is
  // her 0.35 m, and then the rules for the band beyond hers (the two below, and the side beams' in
  // ObstacleInputs::MovingObstacleWithin) change nothing.
  test.distance_m = settings_.moving_obstacle_distance_m;
  // A detour holds the body wall_distance_m (0.4 m) off the boundary it drives along, and its
  // beams and sectors keep seeing that boundary there: its noise and its nearest point sliding by
  // read as approaching, and a beam cannot tell a passer-by from it. With a passer-by's distance
  // of 0.5 m the test stopped the robot again and again where the detour puts it (setup d: 7.8 s
  // at the low table, tests/local_minimum), so during a detour only what comes nearer than that
  // boundary counts.
  if (last_control_.escape.detouring())
    test.distance_m = std::min(test.distance_m, settings_.controller.escape.wall_distance_m - kDetourBoundaryBandM);
  // What lies on a body the robot tracks counts only within the rehabilitee's allowed distance:
  // she has her own rule above, and a follower keeps 0.6 m behind its leader.
  const Pose2D me = pose_filter_.estimate().pose;
  test.known_body_distance_m = std::min(test.distance_m, settings_.allowed_person_distance_m);
  test.camera_x_m = settings_.kinect_origin_x_m;
  if (role_ != Role::kUnassigned && Fresh(person_fix_stamp_ns_, now_ns, settings_.max_person_fix_age_s))
    test.known_bodies[0] = ObstacleInputs::MovingObstacleTest::KnownBody{
        WorldToRobot(me, person_tracker_.PredictedAt(Seconds(now_ns)).position_m),
        settings_.person_radius_m + kFollowedMarginM};
  if (const std::optional<FollowedBody> followed = FollowedBodyAt(now_ns); followed && role_ == Role::kFollower)
    test.known_bodies[1] =
        ObstacleInputs::MovingObstacleTest::KnownBody{WorldToRobot(me, followed->centre_m), followed->radius_m};
  test.body_radius_m = settings_.body_radius_m;
  test.speed_mps = settings_.moving_obstacle_speed_mps;
  // Turning on the spot to make room, the robot sweeps its view past the rehabilitee standing
  // next to it: her nearest point slides along the sectors and reads as approaching.
  test.ego_motion_share = making_room_ ? std::max(settings_.moving_obstacle_ego_motion_share, 1.0)
                                       : settings_.moving_obstacle_ego_motion_share;
  test.yaw_rate_radps = own.turn_rate_radps;
  return obstacles_.MovingObstacleCause(now_ns, settings_.max_obstacle_age_s, test);
}

void RobotNodeCore::Step(std::int64_t now_ns, std::uint64_t tick) {
  Drain(now_ns);
  if (settings_.lockstep)
    ApplyUpTo(tick, tick >= 1 ? tick - 1 : 0);
  else
    ApplyUpTo(kNoLimit, kNoLimit);
  ++steps_;
  // Real time: a control step more than 1.5 periods after the previous one missed its 100 Hz
  // deadline (lockstep has no wall-clock deadline).
  if (!settings_.lockstep && last_step_ns_ >= 0 &&
      now_ns - last_step_ns_ > services::kTickPeriodNs * 3 / 2)
    ++status_.missed_control_deadlines;
  // A stall long enough to have been declared dead and replaced: hold until a newer assignment
  // says what this robot is now (assignments stamped before now cannot know).
  if (settings_.supervised && !settings_.lockstep && last_step_ns_ >= 0 &&
      Seconds(now_ns - last_step_ns_) > settings_.role_confirm_gap_s)
    unconfirmed_since_ns_ = now_ns;
  last_step_ns_ = now_ns;

  // Decide the mode: protective stop for stale inputs, stop for a person too close, else follow.
  msgs::StopReason reason = msgs::StopReason::kNone;
  const dynamics::BodyVelocity own = dynamics::BodyVelocityFromWheels(
      last_encoders_.right_wheel_speed_radps, last_encoders_.left_wheel_speed_radps,
      settings_.controller.body);
  const FusedObstacles obstacles = obstacles_.Fuse(now_ns, own.speed_mps, own.turn_rate_radps);
  if (!pose_filter_.estimate().initialised || !have_encoders_ ||
      !Fresh(encoder_stamp_ns_, now_ns, settings_.max_encoder_age_s)) {
    reason = msgs::StopReason::kPoseStale;
  } else if (const msgs::StopReason role_problem = RoleProblem(now_ns);
             role_problem != msgs::StopReason::kNone) {
    reason = role_problem;
  } else if (!obstacles.all_valid || (settings_.require_kinect && !obstacles.kinect_fresh)) {
    reason = msgs::StopReason::kObstacleDataStale;
  }
  std::optional<control::FollowTarget> target;
  if (reason == msgs::StopReason::kNone) target = Target(now_ns, obstacles.distance_m, &reason);
  // Standing in a protective stop because a front sector is blind (something nearer than the
  // camera ranges that the beam misses, FusedObstacles::front_blind), a robot that has started
  // may turn on the spot by the law, its forward speed held at 0 and without a detour, if so
  // configured (robot.proto BlindFront): the disc sweeps no new ground, and turning lets the
  // camera or a beam see what is there (f_family seed 35: the leader stood 43 s against a table
  // leg at its front shoulder). It stays a protective stop in its status, but its commands do not
  // brake (WheelCommand.braking is false while it turns).
  bool turn_on_the_spot_only = false;
  if (settings_.turn_on_the_spot_when_front_blind && started_ &&
      reason == msgs::StopReason::kObstacleDataStale && obstacles.front_blind &&
      std::abs(own.speed_mps) < kOnTheSpotMps) {
    msgs::StopReason target_problem = msgs::StopReason::kNone;
    target = Target(now_ns, obstacles.distance_m, &target_problem);
    turn_on_the_spot_only = target_problem == msgs::StopReason::kNone && target.has_value();
    if (!turn_on_the_spot_only) target.reset();
  }
  bool person_close = false;
  if (reason == msgs::StopReason::kNone) {
    // Standing (nearly) inside the allowed distance of her: the case for making room. (Her tag's
    // noise moves the gap by centimetres and the stop flickers: the hysteresis keeps the count.)
    const std::optional<double> gap = RehabiliteeGap(now_ns);
    constexpr double kGapHysteresisM = 0.1;
    // Her tag's noise lets the stop release now and then, and the robot creeps at her at up to
    // ~0.1 m/s before it stops again (setup h, 62-64 s: 0.303 -> 0.274 m); that must not restart
    // the wait.
    constexpr double kCreepingMps = 0.15;
    const bool stopped_for_her = gap && *gap < settings_.allowed_person_distance_m + kGapHysteresisM &&
                                 std::abs(own.speed_mps) < kCreepingMps;
    if (const std::optional<control::FollowTarget> room = MakeRoom(now_ns, gap, stopped_for_her)) {
      target = room;
      last_person_close_ns_ = std::numeric_limits<std::int64_t>::min();
    }
    if (const msgs::StopCause cause = PersonTooClose(now_ns, own); cause != msgs::StopCause::kNone) {
      last_person_close_ns_ = now_ns;
      last_stop_cause_ = cause;
    }
    person_close = last_person_close_ns_ != std::numeric_limits<std::int64_t>::min() &&
                   Seconds(now_ns - last_person_close_ns_) < settings_.stop_hold_s;
    if (person_close) reason = msgs::StopReason::kPersonTooClose;
  }

  control::ControlInputs in;
  in.pose = pose_filter_.estimate().pose;
  in.measured_wheel_rates = {last_encoders_.right_wheel_speed_radps, last_encoders_.left_wheel_speed_radps};
  in.obstacle_distance_m = obstacles.distance_m;
  in.approach_rate_mps = obstacles.approach_rate_mps;
  if (target) in.target = *target;
  in.detour_allowed = !making_room_ && !turn_on_the_spot_only;
  // The camera's view filled by something nearer than it ranges, seen only by the two front beams
  // (FusedObstacles::front_dark): turning on the spot sweeps no new ground and lets the camera see
  // again; driving on would trust two rays with whatever fills the view, perhaps a person.
  in.max_forward_speed_mps = turn_on_the_spot_only || obstacles.front_dark ? 0.0 : ForwardSpeedLimitForHer(now_ns);
  // Starting up, the swept-path memory keeps nothing; a too-close reading says not where (controller.h).
  for (std::size_t i = 0; i < 4; ++i) in.keep_range[i] = started_ && !obstacles.too_close[i];
  const control::ControlMode mode = reason == msgs::StopReason::kNone || turn_on_the_spot_only
                                        ? control::ControlMode::kFollow
                                        : control::ControlMode::kProtectiveStop;
  if (reason == msgs::StopReason::kPoseStale) {
    // No fresh wheel feedback: the PI would push against a frozen measurement (full voltage
    // backwards for a robot stopped at speed). Cut the motors; their damping brakes the wheels.
    controller_.Reset();
    last_control_ = {};
  } else {
    last_control_ = controller_.Step(in, mode);
  }

  status_.stop_reason = reason;
  // The stop is held stop_hold_s after its last firing: the cause is that firing's.
  status_.stop_cause = reason == msgs::StopReason::kPersonTooClose ? last_stop_cause_ : msgs::StopCause::kNone;
  // Until every input has been there once the robot is starting up (and held still), not in a
  // protective stop.
  if (reason == msgs::StopReason::kNone || reason == msgs::StopReason::kPersonTooClose) started_ = true;
  const bool avoiding = std::any_of(last_control_.shape_values.begin(), last_control_.shape_values.end(),
                                    [](double s) { return s > 0.0; });
  if (reason == msgs::StopReason::kPersonTooClose)
    status_.mode = msgs::RobotMode::kStopped;
  else if (reason != msgs::StopReason::kNone)
    status_.mode = started_ ? msgs::RobotMode::kProtectiveStop : msgs::RobotMode::kStarting;
  else
    status_.mode = avoiding ? msgs::RobotMode::kAvoiding : msgs::RobotMode::kFollowing;
  status_.health = reason == msgs::StopReason::kNone || reason == msgs::StopReason::kPersonTooClose
                       ? msgs::RobotHealth::kOk
                       : msgs::RobotHealth::kDegraded;
  ++status_.control_cycles;
  FillStatusDetails(now_ns, obstacles);
  Publish(now_ns, tick, last_control_, mode == control::ControlMode::kProtectiveStop);
}

void RobotNodeCore::FillStatusDetails(std::int64_t now_ns, const FusedObstacles& obstacles) {
  auto age = [&](std::int64_t stamp_ns) { return stamp_ns < 0 ? -1.0 : Seconds(now_ns - stamp_ns); };
  status_.role = role_ == Role::kLeader     ? msgs::RobotRole::kLeader
                 : role_ == Role::kFollower ? msgs::RobotRole::kFollower
                                            : msgs::RobotRole::kUnassigned;
  status_.role_epoch = assignment_.epoch;
  status_.role_supervisor_id = assignment_.supervisor_id;
  status_.leader_robot_id = role_ == Role::kFollower ? leader_id_ : 0;
  // The slot it drives to now (while filing through a passage: its place in the column).
  status_.slot_offset_x_m = role_ == Role::kFollower ? driven_slot_m_.x : 0.0;
  status_.slot_offset_y_m = role_ == Role::kFollower ? driven_slot_m_.y : 0.0;
  status_.clearance_m = *std::min_element(obstacles.distance_m.begin(), obstacles.distance_m.end());
  status_.encoder_age_s = age(encoder_stamp_ns_);
  const std::int64_t obstacle_stamp =
      settings_.require_kinect ? std::min(proximity_.last_stamp_ns, scan_.last_stamp_ns) : proximity_.last_stamp_ns;
  status_.obstacle_age_s = age(obstacle_stamp);
  status_.target_age_s = role_ == Role::kLeader     ? age(person_fix_stamp_ns_)
                         : role_ == Role::kFollower ? age(leader_stamp_ns_)
                                                    : -1.0;
}

void RobotNodeCore::Publish(std::int64_t now_ns, std::uint64_t tick, const control::ControlOutputs& out,
                            bool braking) {
  const estimation::PoseEstimate& e = pose_filter_.estimate();
  msgs::RobotPose pose;
  pose.team_id = settings_.team_id;
  pose.robot_id = settings_.robot_id;
  pose.stamp_ns = now_ns;
  pose.sim_tick = tick;
  pose.x_m = e.pose.x_m;
  pose.y_m = e.pose.y_m;
  pose.heading_rad = e.pose.heading_rad;
  const dynamics::BodyVelocity v = dynamics::BodyVelocityFromWheels(
      last_encoders_.right_wheel_speed_radps, last_encoders_.left_wheel_speed_radps,
      settings_.controller.body);
  pose.linear_speed_mps = v.speed_mps;
  pose.angular_speed_radps = v.turn_rate_radps;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) pose.covariance[static_cast<std::size_t>(3 * r + c)] = e.covariance(r, c);
  std::optional<Vec2> person_here;  // the person walking ahead is not a passage's side
  if (Fresh(person_fix_stamp_ns_, now_ns, settings_.max_person_fix_age_s))
    person_here = WorldToRobot(e.pose, person_tracker_.PredictedAt(Seconds(now_ns)).position_m);
  pose.passage_width_m = obstacles_.PassageWidth(now_ns, settings_.max_obstacle_age_s, kScoutAheadM, person_here,
                                                 settings_.person_radius_m + 0.3);
  if (e.initialised) pose_writer_->Write(pose);

  const bool status_due = settings_.lockstep ? services::IsDue(services::LockstepInput::kRobotStatus, tick)
                                             : (steps_ % 10 == 1);
  if (status_due) {
    status_.stamp_ns = now_ns;
    status_.sim_tick = tick;
    status_writer_->Write(status_);
  }

  // Last: in lockstep this is the reply the simulator waits for.
  msgs::WheelCommand command;
  command.team_id = settings_.team_id;
  command.robot_id = settings_.robot_id;
  command.stamp_ns = now_ns;
  command.sim_tick = tick;
  command.left_voltage_v = out.voltages.left_v;
  command.right_voltage_v = out.voltages.right_v;
  command.braking = braking;
  command_writer_->Write(command);
}

}  // namespace swarmcare::robot_node
