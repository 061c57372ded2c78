// The robot node's core: one robot's estimation, safety logic and control, wired to topics through
// the transport::Bus interface, so it runs over DDS (services/robot_node/src/main.cc) and in one
// process over the in-process bus (tests, the batch runner) alike.
//
// Topics (team partition; QoS from libs/transport/topics.h):
//   reads  WheelEncoders, RfidFix (own fix; the person's tag for a leader), ProximityRanges,
//          ObstacleScan (from its perception service) — own robot_id only —, and RobotPose of its
//          leader (followers);
//   writes RobotPose (the RFID-derived pose: EKF of fixes and odometry, with covariance),
//          WheelCommand (eq 11 voltages; the lockstep reply), RobotStatus (10 Hz).
// Every input is checked before use: non-finite values, out-of-range values, wrong sizes,
// samples older than the newest one accepted from the same source (out of order), too old for
// their limit, or stamped in the future are dropped, counted in RobotStatus.dropped and reported
// through the drop callback (the service logs them, rate-limited). Nothing dropped is acted on.
// Safety (DESIGN.md): encoders, obstacle data (proximity and, when required, Kinect scans) or the
// target older than their limits put the robot in protective stop (brake to standstill) with the
// reason in its status; a person inside the allowed distance (Figure 6) stops it until the person
// has been clear for stop_hold_s. It never reads ground truth.
// Roles (settings.supervised): the node reads its team's RoleAssignment and acts on the highest
// epoch only (a fencing token: an older epoch, or an epoch reused by another supervisor, is
// dropped and counted as out of order). It does not move before an assignment names it
// (STARTING / NO_ROLE), stops when the assignment is older than max_assignment_age_s
// (ASSIGNMENT_EXPIRED), and after a stall of its own loop longer than role_confirm_gap_s (it may
// have been replaced meanwhile) holds still until an assignment stamped after it resumed arrives
// (ROLE_UNCONFIRMED). Without supervision the role is the configured one.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmcare/control/controller.h"
#include "swarmcare/control/trail.h"
#include "swarmcare/estimation/centred_average.h"
#include "swarmcare/estimation/pose_filter.h"
#include "swarmcare/formation/filing.h"
#include "swarmcare/estimation/target_tracker.h"
#include "swarmcare/msgs/messages.h"
#include "swarmcare/robot_node/obstacle_inputs.h"
#include "swarmcare/robot_node/settings.h"
#include "swarmcare/transport/bus.h"

namespace swarmcare::robot_node {

enum class DropReason { kNonFinite, kOutOfRange, kWrongSize, kStale, kOutOfOrder };
const char* ToString(DropReason reason);

class RobotNodeCore {
 public:
  using DropCallback = std::function<void(transport::TopicId, DropReason, const std::string&)>;

  RobotNodeCore(transport::Bus& bus, const NodeSettings& settings, DropCallback on_drop = {});

  // Lockstep (lockstep.h): takes what arrived and says whether every input due at `tick` is held.
  bool InputsReady(std::uint64_t tick);
  // When not ready: the reader whose sample is still missing (to block on), else nullptr.
  transport::ReaderBase* MissingInput(std::uint64_t tick);
  // Real time: the input whose arrival triggers a control step (the 100 Hz encoders).
  transport::ReaderBase* trigger() { return encoder_reader_.get(); }
  // Real time, after trigger() woke up: takes what arrived (checked as Step does, at now_ns) and
  // says whether a new encoder sample of THIS robot is among it, i.e. whether a control step is
  // due. The encoder reader also holds the teammates' samples (one team partition), so its wake-up
  // alone would run a step per teammate's encoder too (200 Hz instead of 100 Hz in a team of two).
  bool NewOwnEncoders(std::int64_t now_ns);

  // One control cycle at time now_ns (lockstep: services::TickTimeNs(tick); real time: the
  // publisher clock, CLOCK_REALTIME ns). Takes new samples, updates the estimate, decides the mode,
  // runs the controller and publishes.
  void Step(std::int64_t now_ns, std::uint64_t tick);

  // Lockstep start-up: waits until every peer that must receive this node's tick-1 outputs is
  // matched (settings.followers RobotPose readers) and, when supervised, until it holds an
  // assignment (so every run starts from the same roles). False after timeout.
  bool WaitForPeers(transport::Duration timeout);

  Role role() const { return role_; }
  std::uint32_t leader_robot_id() const { return leader_id_; }
  // The assignment acted on (epoch 0: none yet, or not supervised).
  const msgs::RoleAssignment& assignment() const { return assignment_; }

  const msgs::RobotStatus& status() const { return status_; }
  const estimation::PoseEstimate& pose_estimate() const { return pose_filter_.estimate(); }
  const control::ControlOutputs& last_control() const { return last_control_; }

 private:
  // One input stream (a topic, filtered to one robot and, for RFID, one kind of fix).
  template <class T>
  struct Input {
    transport::TopicId topic;
    std::vector<T> pending;          // accepted, not yet applied (lockstep: sim_tick > limit)
    std::int64_t last_stamp_ns = -1; // newest accepted
    std::uint64_t last_tick = 0;     // newest sim_tick seen (lockstep readiness)
  };

  void Drain(std::int64_t now_ns);
  // Checks one sample for `input` and queues it, or drops and counts it.
  template <class T>
  void Accept(Input<T>& input, const T& sample, std::int64_t now_ns, double max_age_s);
  void Drop(transport::TopicId topic, DropReason reason, const std::string& what);
  void ApplyUpTo(std::uint64_t own_tick_limit, std::uint64_t other_tick_limit);
  void OnAssignment(const msgs::RoleAssignment& assignment, std::int64_t now_ns);
  void ActOn(const msgs::RoleAssignment& assignment);
  // Supervised: why the node must not move for lack of a valid role (kNone: it may).
  msgs::StopReason RoleProblem(std::int64_t now_ns) const;
  void FillStatusDetails(std::int64_t now_ns, const FusedObstacles& obstacles);

  // `obstacle_distance_m`: the fused d_i (eq 8), for squeezing a side slot in narrow passages.
  std::optional<control::FollowTarget> Target(std::int64_t now_ns, const std::array<double, 4>& obstacle_distance_m,
                                              msgs::StopReason* stale_reason);
  // Figure 6: the rehabilitee (from her tag, which every robot reads) or a moving obstacle
  // (perception) inside the allowed distance, now or person_lookahead_s ahead. While the robot
  // makes room (below) she counts only when the gap closes: the robot driving towards her, or
  // she walking towards it.
  // What stops the robot for a person this step (Figure 6), kNone for nothing.
  msgs::StopCause PersonTooClose(std::int64_t now_ns, const dynamics::BodyVelocity& own) const;
  // The body this robot follows (the person for a leader, the leader for a follower), world frame,
  // with a margin round it: it stands still at times and walks off, not an obstacle for the
  // obstacle memory to remember. None without a role or a fresh fix of it.
  struct FollowedBody {
    Vec2 centre_m;
    double radius_m;
  };
  std::optional<FollowedBody> FollowedBodyAt(std::int64_t at_ns) const;
  // The gap to the rehabilitee (body edge to body edge), if her fix is fresh and it has a role.
  std::optional<double> RehabiliteeGap(std::int64_t now_ns) const;
  // Her position for the approach speed limit: the nearer to it of where her track puts her
  // now and where she is should she have stopped (TargetTracker::RecentFixMean).
  Vec2 NearestHer(std::int64_t now_ns) const;
  // The forward speed from which the robot, driving straight on, stops before the allowed distance
  // of her and person_approach_margin_m more, where she is should she stop now (NearestHer), at
  // person_approach_deceleration_mps2: +∞ without a fresh fix or a role, or when off.
  double ForwardSpeedLimitForHer(std::int64_t now_ns) const;
  // That gap person_lookahead_s ahead (`gap_now_m` when the look-ahead is off), the robot moving on
  // as now and she standing, and both moving on as now: the stop starts before the gap closes
  // (the robot needs ~0.15 s to stop; she may walk towards it).
  struct GapAhead {
    double robot_moves_m;
    double both_move_m;
  };
  GapAhead RehabiliteeGapAhead(std::int64_t now_ns, double gap_now_m, const dynamics::BodyVelocity& own) const;
  // Making room: a robot stopped by the rehabilitee standing inside the allowed distance is in
  // her way (she waits for it, it waits for her). After make_room_after_s it turns away from her on
  // the spot and drives make_room_distance_m away (forward, where its sensors look), then follows
  // again. `gap`: RehabiliteeGap(now_ns). Returns the target of that manoeuvre while it lasts; the
  // controller runs it without local-minimum detour (ControlInputs::detour_allowed).
  std::optional<control::FollowTarget> MakeRoom(std::int64_t now_ns, std::optional<double> gap,
                                                bool stopped_for_her);
  // The follower's slot now: its formation slot, or on its way into / out of the column while
  // the team files through a narrow passage (advances the filing progress).
  Vec2 FilingOffset(std::int64_t now_ns);
  // Filing: how far ahead the Kinect scouts a passage, the margin beside each body, how fast the
  // filing progress runs, and how far past a scouted passage the column holds.
  static constexpr double kScoutAheadM = 3.0, kFilingMarginM = 0.1, kFilingRateMps = 0.4,
                          kFilingClearAfterM = 1.0;
  // A follower behind its slot aims this far ahead of itself along the leader's trail.
  static constexpr double kCarrotAheadM = 0.8;
  void Publish(std::int64_t now_ns, std::uint64_t tick, const control::ControlOutputs& out,
               bool braking);

  transport::Bus& bus_;
  NodeSettings settings_;
  DropCallback on_drop_;
  control::Controller controller_;
  estimation::PoseFilter pose_filter_;
  estimation::TargetTracker person_tracker_;
  control::Trail person_trail_;  // the person's path, smoothed (leader)
  estimation::CentredAverage person_trail_smoother_;  // accepted tag fixes → person_trail_
  std::uint64_t person_track_restarts_ = 0;           // the tracker's, when the smoother last started
  control::Trail leader_trail_;  // the leader's path (column followers)
  bool started_ = false;         // every input was there at least once
  ObstacleInputs obstacles_;

  Input<msgs::WheelEncoders> encoders_;
  Input<msgs::RfidFix> rfid_self_;
  Input<msgs::RfidFix> rfid_person_;
  Input<msgs::ProximityRanges> proximity_;
  Input<msgs::ObstacleScan> scan_;
  Input<msgs::RobotPose> leader_pose_;
  std::unique_ptr<transport::Reader<msgs::WheelEncoders>> encoder_reader_;
  std::unique_ptr<transport::Reader<msgs::RfidFix>> rfid_reader_;  // own fixes and person tags
  std::unique_ptr<transport::Reader<msgs::ProximityRanges>> proximity_reader_;
  std::unique_ptr<transport::Reader<msgs::ObstacleScan>> scan_reader_;
  std::unique_ptr<transport::Reader<msgs::RobotPose>> pose_reader_;  // the leader's (followers)
  std::unique_ptr<transport::Reader<msgs::RoleAssignment>> assignment_reader_;  // supervised

  std::unique_ptr<transport::Writer<msgs::RobotPose>> pose_writer_;
  std::unique_ptr<transport::Writer<msgs::WheelCommand>> command_writer_;
  std::unique_ptr<transport::Writer<msgs::RobotStatus>> status_writer_;

  msgs::WheelEncoders last_encoders_;
  bool have_encoders_ = false;
  std::int64_t encoder_stamp_ns_ = -1;
  msgs::RobotPose leader_;
  std::int64_t leader_stamp_ns_ = -1;
  std::int64_t person_fix_stamp_ns_ = -1;
  std::int64_t last_person_close_ns_ = std::numeric_limits<std::int64_t>::min();
  msgs::StopCause last_stop_cause_ = msgs::StopCause::kNone;  // of the step at last_person_close_ns_
  std::int64_t stopped_for_her_since_ns_ = -1;  // making room: stopped by her standing inside
  Vec2 waiting_person_m_;                        // where she stood when that began
  struct RoomMaking {
    Vec2 goal_m;
    double heading_rad = 0.0;
    std::int64_t until_ns = 0;
  };
  std::optional<RoomMaking> making_room_;

  // The role acted on: from the settings, or from the supervisor's assignment.
  Role role_ = Role::kLeader;
  std::uint32_t leader_id_ = 0;
  Vec2 slot_offset_m_;   // assigned (or configured)
  Vec2 driven_slot_m_;   // driven to now (filing), reported in the status
  msgs::RoleAssignment assignment_;        // epoch 0: none
  std::int64_t assignment_received_ns_ = -1;
  std::int64_t unconfirmed_since_ns_ = -1;  // >= 0: stalled; waits for a newer assignment
  double squeeze_allowed_m_ = 0.0;          // formation squeeze: the side shift allowed last step
  std::int64_t squeeze_stamp_ns_ = -1;
  // Filing through passages narrower than the formation (supervised side slots): the plan of the
  // whole team from the assignment, this follower's place in it, the leader's poses where it
  // scouted such a passage ahead (not yet passed by this robot), and the filing progress
  // (formation/filing.h).
  std::optional<formation::FilingPlan> filing_plan_;
  std::size_t filing_index_ = 0;
  std::deque<Pose2D> passage_marks_;
  std::optional<double> trail_position_m_;  // the leader trail's odometer where this robot is
  double filing_progress_m_ = 0.0;
  std::int64_t filing_stamp_ns_ = -1;

  msgs::RobotStatus status_;
  control::ControlOutputs last_control_;
  std::uint64_t steps_ = 0;
  std::int64_t last_step_ns_ = -1;  // real time: for RobotStatus.missed_control_deadlines
  // Around the body a robot follows, the obstacle memory remembers nothing (its radius plus this).
  static constexpr double kFollowedMarginM = 0.2;
  static constexpr double kOnTheSpotMps = 0.05;  // wheel speed below which a turn is on the spot
};

}  // namespace swarmcare::robot_node
