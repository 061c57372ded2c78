#include "swarmcare/robot_node/settings.h"

#include <cmath>

#include "swarmcare/services/lockstep.h"

namespace swarmcare::robot_node {

NodeSettings MakeNodeSettings(const config::RobotNodeConfig& n, const config::RobotConfig& r,
                              const std::string& origin) {
  NodeSettings s;
  s.team_id = n.team_id();
  s.robot_id = n.robot_id();
  s.supervised = n.role_source() == config::RobotNodeConfig::SUPERVISOR;
  s.role = s.supervised ? Role::kUnassigned
                        : n.role() == config::FOLLOWER ? Role::kFollower : Role::kLeader;
  if (!s.supervised && n.role() == config::ROLE_UNSPECIFIED)
    throw config::ConfigError({config::Problem(origin, "role", "must be LEADER or FOLLOWER")});
  if (s.role == Role::kFollower) {
    if (!n.has_leader_robot_id())
      throw config::ConfigError({config::Problem(
          origin, "leader_robot_id", "missing required value for a FOLLOWER (allowed: [1, 1000000])")});
    if (n.leader_robot_id() == n.robot_id())
      throw config::ConfigError({config::Problem(origin, "leader_robot_id",
                                                 "a robot cannot follow itself")});
    s.leader_robot_id = n.leader_robot_id();
  }
  s.controller = config::ToControllerParams(r);
  if (std::abs(s.controller.control_period_s - services::kTickPeriodNs * 1e-9) > 1e-9)
    throw config::ConfigError({config::Problem(
        "robot configuration", "pi.control_period_s",
        "the robot node runs its control step every 10 ms (allowed: 0.01)")});
  s.max_assignment_age_s = n.max_assignment_age_s();
  s.role_confirm_gap_s = n.role_confirm_gap_s();
  s.followers = n.followers();
  s.slot_offset_m = {n.has_slot_offset_x_m() ? n.slot_offset_x_m()
                                             : -s.controller.following.following_distance_m,
                     n.slot_offset_y_m()};
  s.max_obstacle_age_s = n.max_obstacle_age_s();
  s.max_encoder_age_s = n.max_encoder_age_s();
  s.max_leader_pose_age_s = n.max_leader_pose_age_s();
  s.max_person_fix_age_s = n.max_person_fix_age_s();
  s.require_kinect = n.require_kinect();
  s.allowed_person_distance_m = n.allowed_person_distance_m();
  s.person_lookahead_s = n.person_lookahead_s();
  s.person_approach_deceleration_mps2 = n.person_approach_deceleration_mps2();
  s.person_approach_margin_m = n.person_approach_margin_m();
  s.moving_obstacle_distance_m = n.moving_obstacle_distance_m();
  s.moving_obstacle_speed_mps = n.moving_obstacle_speed_mps();
  s.moving_obstacle_ego_motion_share = n.moving_obstacle_ego_motion_share();
  s.stop_hold_s = n.stop_hold_s();
  s.make_room_after_s = n.make_room_after_s();
  s.make_room_distance_m = n.make_room_distance_m();
  s.make_room_timeout_s = n.make_room_timeout_s();
  s.obstacle_memory_lifetime_s = r.obstacle_memory().lifetime_s();
  s.turn_on_the_spot_when_front_blind = r.blind_front().turn_on_the_spot();
  s.person_trail_half_window_s = r.following().person_trail_half_window_s();
  s.kinect_origin_x_m = n.kinect_origin_x_m();
  s.body_radius_m = r.body().body_radius_m();
  s.proximity_max_range_m = r.proximity().range_max_m();
  s.pose_filter.wheel_radius_m = r.body().wheel_radius_m();
  s.pose_filter.half_track_m = r.body().half_track_m();
  s.pose_filter.fix_std_dev_m = n.rfid_fix_std_dev_m();
  s.pose_filter.tag_pitch_m = n.rfid_tag_pitch_m();
  s.pose_filter.fix_model = r.localisation().fix_model() == config::Localisation::INFLATED_GAUSSIAN
                                ? estimation::FixModel::kInflatedGaussian
                                : estimation::FixModel::kCell;
  s.pose_filter.slip_fraction = r.localisation().slip_fraction();
  if (n.has_initial_x_m() != n.has_initial_y_m())
    throw config::ConfigError({config::Problem(origin, n.has_initial_x_m() ? "initial_y_m" : "initial_x_m",
                                               "give both initial_x_m and initial_y_m, or neither")});
  if (n.has_initial_x_m())
    s.initial_pose = Pose2D{n.initial_x_m(), n.initial_y_m(), n.initial_heading_rad()};
  return s;
}

}  // namespace swarmcare::robot_node
