#include "swarmcare/config/robot_config.h"

#include <cmath>
#include <numbers>
#include <utility>

namespace swarmcare::config {

std::string DefaultRobotConfigPath() { return SWARMCARE_DEFAULT_ROBOT_CONFIG; }

swarmcare::ProximityLayout ProximityLayoutOf(const RobotConfig& c) {
  if (c.proximity().sensors_size() != kProximitySensorCount)
    return PaperProximityLayout(c.body().half_track_m());
  swarmcare::ProximityLayout layout;
  for (int i = 0; i < kProximitySensorCount; ++i) {
    const auto& s = c.proximity().sensors(i);
    layout[i] = {s.x_m(), s.y_m(), s.heading_deg() * std::numbers::pi / 180.0};
  }
  return layout;
}

std::vector<std::string> ValidateRobotConfig(const RobotConfig& c, const std::string& origin) {
  std::vector<std::string> problems = CheckFieldRules(c, origin);
  if (!problems.empty()) return problems;  // cross-field checks need sane single values
  const auto& shape = c.shape();
  if (!(shape.d_bar_m() < shape.d_max_m()))
    problems.push_back(Problem(origin, "shape.d_bar_m",
                               "must be smaller than shape.d_max_m = " +
                                   std::to_string(shape.d_max_m()) + " (allowed: [0, d_max_m))"));
  const int n = c.proximity().sensors_size();
  if (n != 0 && n != kProximitySensorCount)
    problems.push_back(Problem(origin, "proximity.sensors",
                               "has " + std::to_string(n) +
                                   " entries (allowed: 0 for the paper's layout, or exactly 4)"));
  if (c.proximity().range_min_m() >= c.proximity().range_max_m())
    problems.push_back(Problem(origin, "proximity.range_min_m",
                               "must be smaller than proximity.range_max_m"));
  if (n == kProximitySensorCount) {
    // The heading stiffness in a corridor comes from the side sensors' lever arm (ERRATA.md).
    for (int i : {0, 3}) {
      if (!(c.proximity().sensors(i).x_m() > 0.0))
        problems.push_back(Problem(origin,
                                   "proximity.sensors[" + std::to_string(i) + "].x_m",
                                   "side sensors must be mounted ahead of the axle (allowed: > 0)"));
    }
  }
  if (c.proximity().range_max_m() < shape.d_max_m())
    problems.push_back(Problem(origin, "proximity.range_max_m",
                               "is shorter than shape.d_max_m: the shape function would never "
                               "reach 0 from a measurement (allowed: >= d_max_m)"));
  const auto& escape = c.local_minimum_escape();
  if (escape.method() != LocalMinimumEscape::NONE) {
    for (const auto& [field, value] : {std::pair{"front_clear_m", escape.front_clear_m()},
                                       std::pair{"wall_distance_m", escape.wall_distance_m()}}) {
      if (!(value > shape.d_bar_m() && value <= c.proximity().range_max_m()))
        problems.push_back(Problem(origin, std::string("local_minimum_escape.") + field,
                                   "must lie above shape.d_bar_m and within proximity.range_max_m "
                                   "(a sensor range the proximity sensors measure; allowed: (" +
                                       std::to_string(shape.d_bar_m()) + ", " +
                                       std::to_string(c.proximity().range_max_m()) + "])"));
    }
    if (escape.detour_speed_mps() > c.limits().max_speed_mps())
      problems.push_back(Problem(origin, "local_minimum_escape.detour_speed_mps",
                                 "exceeds limits.max_speed_mps (allowed: (0, " +
                                     std::to_string(c.limits().max_speed_mps()) + "])"));
  }
  if (c.swept_path_limit().max_memory_s() < c.swept_path_limit().memory_s())
    problems.push_back(Problem(origin, "swept_path_limit.max_memory_s",
                               "is shorter than swept_path_limit.memory_s (allowed: >= " +
                                   std::to_string(c.swept_path_limit().memory_s()) + ")"));
  return problems;
}

RobotConfig ParseRobotConfig(const std::string& text, const std::string& origin) {
  RobotConfig c;
  ParseText(text, origin, &c);
  auto problems = ValidateRobotConfig(c, origin);
  if (!problems.empty()) throw ConfigError(std::move(problems));
  return c;
}

RobotConfig LoadRobotConfig(const std::string& path) {
  RobotConfig c;
  ParseTextFile(path, &c);
  auto problems = ValidateRobotConfig(c, path);
  if (!problems.empty()) throw ConfigError(std::move(problems));
  return c;
}

control::ControllerParams ToControllerParams(const RobotConfig& c) {
  control::ControllerParams p;
  const auto& b = c.body();
  p.body = {b.mass_kg(), b.inertia_kgm2(), b.half_track_m(), b.wheel_radius_m(),
            b.motor_inertia_kgm2(), b.motor_damping_nms_per_rad(), b.motor_gain_nm_per_v()};
  p.shape = {c.shape().d_bar_m(), c.shape().sigma_m(), c.shape().d_max_m()};
  const auto& r = c.reference_model();
  p.reference = {r.c_phi_nms_per_rad(), r.c_v_ns_per_m(), r.alpha1_nm(),
                 r.alpha2_nm(),         r.beta1_n(),      r.beta2_ns_per_m()};
  const auto& f = c.following();
  p.following = {f.k_rho_per_s(), f.k_theta_nm_per_rad(), f.following_distance_m(),
                 f.heading_blend_radius_m(), f.side_yield()};
  p.pi = {c.pi().kp_nms_per_rad(), c.pi().ki_nm_per_rad()};
  p.pi_integration_band_radps = c.pi().integration_band_radps();
  p.limits = {c.limits().max_speed_mps(), c.limits().max_turn_rate_radps(),
              c.limits().max_voltage_v()};
  p.proximity = ProximityLayoutOf(c);
  p.control_period_s = c.pi().control_period_s();
  const auto& e = c.local_minimum_escape();
  p.escape.method = e.method() == LocalMinimumEscape::NONE ? control::EscapeMethod::kNone
                                                           : control::EscapeMethod::kBoundaryFollowing;
  p.escape.blocked_speed_mps = e.blocked_speed_mps();
  p.escape.blocked_time_s = e.blocked_time_s();
  p.escape.min_slot_distance_m = e.min_slot_distance_m();
  p.escape.front_clear_m = e.front_clear_m();
  p.escape.wall_distance_m = e.wall_distance_m();
  p.escape.wall_gain_rad_per_m = e.wall_gain_rad_per_m();
  p.escape.max_correction_rad = e.max_correction_rad();
  p.escape.turn_away_rad = e.turn_away_rad();
  p.escape.detour_speed_mps = e.detour_speed_mps();
  p.escape.leave_bearing_rad = e.leave_bearing_rad();
  p.escape.side_bearing_deadband_rad = e.side_bearing_deadband_rad();
  p.escape.side_range_deadband_m = e.side_range_deadband_m();
  p.escape.side_memory_s = e.side_memory_s();
  p.escape.default_side = e.default_side() == LocalMinimumEscape::LEFT ? +1 : -1;
  p.escape.max_detour_s = e.max_detour_s();
  p.escape.retry_slot_motion_m = e.retry_slot_motion_m();
  p.escape.switch_side_after_turns = static_cast<int>(e.switch_side_after_turns());
  p.escape.progress_distance_m = e.progress_distance_m();
  const auto& swept = c.swept_path_limit();
  p.swept_path = {swept.deceleration_mps2(), b.body_radius_m(), swept.lateral_margin_m(), swept.stop_margin_m(),
                  swept.memory_s(), swept.remember_within_m(), swept.max_memory_s()};
  return p;
}

stability::StabilityParams ToStabilityParams(const RobotConfig& c) {
  const control::ControllerParams cp = ToControllerParams(c);
  stability::StabilityParams s;
  s.inertia_kgm2 = cp.body.inertia_kgm2;
  s.mass_kg = cp.body.mass_kg;
  s.half_track_m = cp.body.half_track_m;
  s.reference = cp.reference;
  s.shape = cp.shape;
  s.layout = cp.proximity;
  return s;
}

}  // namespace swarmcare::config
