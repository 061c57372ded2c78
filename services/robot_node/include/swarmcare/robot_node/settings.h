// Everything a robot node needs to know, assembled once at start-up from its node configuration
// (robot_node.proto) and its robot configuration (robot.proto), both validated before.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "swarmcare/common/types.h"
#include "swarmcare/config/robot_config.h"
#include "swarmcare/config/robot_node.pb.h"
#include "swarmcare/control/params.h"
#include "swarmcare/estimation/pose_filter.h"

namespace swarmcare::robot_node {

enum class Role { kLeader, kFollower, kUnassigned };

struct NodeSettings {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 1;
  Role role = Role::kLeader;
  std::uint32_t leader_robot_id = 0;  // followers
  Vec2 slot_offset_m{-1.0, 0.0};      // followers: in the leader's frame
  // Role from the supervisor's RoleAssignment instead of the fields above (robot_node.proto).
  bool supervised = false;
  double max_assignment_age_s = 2.0;
  double role_confirm_gap_s = 0.3;

  double max_obstacle_age_s = 0.1;
  double max_encoder_age_s = 0.05;
  double max_leader_pose_age_s = 0.1;
  double max_person_fix_age_s = 0.35;
  bool require_kinect = true;

  double allowed_person_distance_m = 0.35;  // the rehabilitee's, from the body edge
  double person_lookahead_s = 0.3;          // the gap predicted this far ahead counts too; 0: now only
  double person_approach_deceleration_mps2 = 0.0;  // forward speed towards her; 0: not limited (3.0 measured)
  double person_approach_margin_m = 0.08;          // ... to stop this far outside the allowed distance
  double person_radius_m = 0.25;
  double moving_obstacle_distance_m = 0.35;  // a passer-by's allowed distance (Figure 6), from the body edge
  double moving_obstacle_speed_mps = 0.25;
  double moving_obstacle_ego_motion_share = 0.0;
  double stop_hold_s = 0.5;
  // Making room for the rehabilitee (RobotNodeCore::MakeRoom); 0 s: never.
  double make_room_after_s = 1.5;
  double make_room_distance_m = 0.5;
  double make_room_timeout_s = 6.0;
  double obstacle_memory_lifetime_s = 0.0;  // 0: no obstacle memory (2.5: the measured setting)
  // A blind front sector's protective stop lets the standing robot turn on the spot (robot.proto
  // BlindFront; RobotNodeCore::Step).
  bool turn_on_the_spot_when_front_blind = false;
  double person_trail_half_window_s = 0.5;  // centred smoothing of the person's trail; 0: the tracker's
  double kinect_origin_x_m = 0.1;           // the Kinect fine sectors' origin ahead of the axle

  double body_radius_m = 0.2;
  double proximity_max_range_m = 0.8;
  estimation::PoseFilterParams pose_filter;
  std::optional<Pose2D> initial_pose;
  control::ControllerParams controller;

  bool lockstep = false;  // simulated time: no wall clock, no DDS deadlines
  std::uint32_t followers = 0;  // lockstep start-up: RobotPose readers to wait for
};

// Throws config::ConfigError naming the field when the two files do not fit together (e.g. a
// follower without a leader id).
NodeSettings MakeNodeSettings(const config::RobotNodeConfig& node, const config::RobotConfig& robot,
                              const std::string& node_origin);

}  // namespace swarmcare::robot_node
