#include "swarmcare/launcher/plan.h"

#include <filesystem>
#include <numbers>

namespace swarmcare::launcher {

std::vector<RobotPlan> PlanNodes(const simulator::SimulationSetup& setup) {
  std::vector<RobotPlan> plans;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (const simulator::TeamSetup& team : setup.teams) {
    for (std::size_t i = 0; i < team.robots.size(); ++i) {
      const simulator::RobotSetup& robot = team.robots[i];
      RobotPlan p;
      p.team_id = team.team_id;
      p.robot_id = robot.robot_id;
      const std::string robot_config = std::filesystem::absolute(robot.config_path).string();
      p.node.set_team_id(team.team_id);
      p.node.set_robot_id(robot.robot_id);
      p.node.set_robot_config(robot_config);
      if (i == 0) {
        p.node.set_role(config::LEADER);
      } else {
        p.node.set_role(config::FOLLOWER);
        p.node.set_leader_robot_id(team.robots[i - 1].robot_id);
      }
      // A deployment knows where its robots are docked; the pose filter starts there.
      p.node.set_initial_x_m(robot.initial_pose.x_m);
      p.node.set_initial_y_m(robot.initial_pose.y_m);
      p.node.set_initial_heading_rad(robot.initial_pose.heading_rad);
      p.node.set_rfid_tag_pitch_m(setup.noise.rfid.tag_pitch_m);
      p.node.set_require_kinect(setup.kinect_enabled);
      p.with_perception = setup.kinect_enabled;
      p.node.set_followers(i + 1 < team.robots.size() ? 1 : 0);  // a column: the next robot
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
