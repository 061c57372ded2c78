#include "swarmcare/launcher/plan.h"

#include <filesystem>
#include <numbers>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/formation/slots.h"

namespace swarmcare::launcher {

namespace {

formation::Shape ShapeOf(scenario::Team::Formation f) {
  switch (f) {
    case scenario::Team::WEDGE: return formation::Shape::kWedge;
    case scenario::Team::LINE_ABREAST: return formation::Shape::kLineAbreast;
    default: return formation::Shape::kColumn;
  }
}

config::FormationShape ConfigShapeOf(scenario::Team::Formation f) {
  switch (f) {
    case scenario::Team::WEDGE: return config::WEDGE;
    case scenario::Team::LINE_ABREAST: return config::LINE_ABREAST;
    default: return config::COLUMN;
  }
}

}  // namespace

std::vector<SupervisorPlan> PlanSupervisors(const simulator::SimulationSetup& setup, bool standby) {
  std::vector<SupervisorPlan> plans;
  for (const simulator::TeamSetup& team : setup.teams) {
    if (team.robots.empty()) continue;
    SupervisorPlan p;
    p.team_id = team.team_id;
    p.name = "supervisor-" + std::to_string(team.team_id);
    p.config.set_team_id(team.team_id);
    p.config.set_supervisor_id(1);
    p.config.set_ownership_strength(100);
    for (const simulator::RobotSetup& robot : team.robots) p.config.add_robot_ids(robot.robot_id);
    p.config.set_formation(ConfigShapeOf(team.formation));
    p.config.set_spacing_m(team.spacing_m);
    const config::RobotConfig robot = config::LoadRobotConfig(team.robots.front().config_path);
    p.config.set_leader_following_distance_m(
        config::ToControllerParams(robot).following.following_distance_m);
    plans.push_back(p);
    if (standby) {
      p.name += "-standby";
      p.config.set_supervisor_id(2);
      p.config.set_ownership_strength(50);
      p.config.set_startup_listen_s(1.0);
      plans.push_back(p);
    }
  }
  return plans;
}

std::vector<RobotPlan> PlanNodes(const simulator::SimulationSetup& setup, bool supervised) {
  std::vector<RobotPlan> plans;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (const simulator::TeamSetup& team : setup.teams) {
    const std::vector<Vec2> slots = formation::FollowerSlotOffsets(
        ShapeOf(team.formation), static_cast<int>(team.robots.size()) - 1, team.spacing_m);
    for (std::size_t i = 0; i < team.robots.size(); ++i) {
      const simulator::RobotSetup& robot = team.robots[i];
      RobotPlan p;
      p.team_id = team.team_id;
      p.robot_id = robot.robot_id;
      const std::string robot_config = std::filesystem::absolute(robot.config_path).string();
      p.node.set_team_id(team.team_id);
      p.node.set_robot_id(robot.robot_id);
      p.node.set_robot_config(robot_config);
      if (supervised) p.node.set_role_source(config::RobotNodeConfig::SUPERVISOR);
      if (i == 0) {
        p.node.set_role(config::LEADER);
      } else {
        p.node.set_role(config::FOLLOWER);
        p.node.set_leader_robot_id(team.robots.front().robot_id);
        p.node.set_slot_offset_x_m(slots[i - 1].x);
        p.node.set_slot_offset_y_m(slots[i - 1].y);
      }
      // A deployment knows where its robots are docked; the pose filter starts there.
      p.node.set_initial_x_m(robot.initial_pose.x_m);
      p.node.set_initial_y_m(robot.initial_pose.y_m);
      p.node.set_initial_heading_rad(robot.initial_pose.heading_rad);
      p.node.set_rfid_tag_pitch_m(setup.noise.rfid.tag_pitch_m);
      p.node.set_require_kinect(setup.kinect_enabled);
      p.node.set_kinect_origin_x_m(setup.camera_mount.x_m);
      p.with_perception = setup.kinect_enabled;
      // Lockstep start-up: the pose of tick 1 must reach the robots that follow this one — with
      // roles from the supervisor any teammate may, so each waits for all of them.
      const auto teammates = static_cast<std::uint32_t>(team.robots.size() - 1);
      p.node.set_followers(supervised ? teammates : (i == 0 ? teammates : 0));
      p.perception.set_team_id(team.team_id);
      p.perception.set_robot_id(robot.robot_id);
      p.perception.set_robot_config(robot_config);
      auto* cam = p.perception.mutable_camera();
      cam->set_x_m(setup.camera_mount.x_m);
      cam->set_y_m(setup.camera_mount.y_m);
      cam->set_z_m(setup.camera_mount.z_m);
      cam->set_yaw_deg(setup.camera_mount.yaw_rad * kDeg);
      cam->set_pitch_down_deg(setup.camera_mount.pitch_down_rad * kDeg);
      plans.push_back(std::move(p));
    }
  }
  return plans;
}

}  // namespace swarmcare::launcher
