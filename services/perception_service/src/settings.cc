#include "swarmcare/perception_service/settings.h"

#include <numbers>

namespace swarmcare::perception_service {

ServiceSettings MakeServiceSettings(const config::PerceptionServiceConfig& c,
                                    const config::RobotConfig& robot, const std::string& origin) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  ServiceSettings s;
  s.team_id = c.team_id();
  s.robot_id = c.robot_id();
  const auto& cam = c.camera();
  s.mount = {cam.x_m(), cam.y_m(), cam.z_m(), cam.yaw_deg() * kDeg, cam.pitch_down_deg() * kDeg};
  const control::ControllerParams params = config::ToControllerParams(robot);
  s.body = params.body;
  s.perception.proximity_layout = params.proximity;
  s.perception.robot_height_m = c.robot_height_m();
  s.perception.max_range_m = c.max_range_m();
  s.perception.fine_sector_count = c.fine_sector_count();
  s.perception.proximity_sector_half_angle_rad = c.proximity_sector_half_angle_deg() * kDeg;
  s.perception.processing_width_px = c.processing_width_px();
  s.perception.fine_rate_against_previous_frame = c.fine_rate_against_previous_frame();
  s.perception.near_blank_sector_share = c.near_blank_sector_share();
  s.perception.near_blank_column_share = c.near_blank_column_share();
  s.perception.near_min_seeing_share = c.near_min_seeing_share();
  if (auto problem = s.perception.Validate())
    throw config::ConfigError({config::Problem(origin, "perception", *problem)});
  if (cam.z_m() > c.robot_height_m())
    throw config::ConfigError({config::Problem(origin, "camera.z_m",
                                               "the camera sits above robot_height_m")});
  return s;
}

}  // namespace swarmcare::perception_service
