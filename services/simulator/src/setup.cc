#include "swarmcare/simulator/setup.h"

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <utility>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/services/lockstep.h"
#include "swarmcare/world/example_scenes.h"

namespace swarmcare::simulator {

namespace {

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text = "invalid simulation setup:";
  for (const auto& line : lines) text += "\n  " + line;
  return text;
}

bool Finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace

const char* ModeName(SimulationMode mode) {
  switch (mode) {
    case SimulationMode::kLockstep: return "lockstep";
    case SimulationMode::kRealTime: return "realtime";
  }
  return "?";
}

SetupError::SetupError(std::vector<std::string> problems)
    : std::runtime_error(JoinLines(problems)), problems_(std::move(problems)) {}

std::vector<std::string> ValidateSetup(const SimulationSetup& s) {
  std::vector<std::string> problems;
  auto add = [&](const std::string& field, const std::string& what) {
    problems.push_back(field + ": " + what);
  };
  // At least one 10 ms tick: a shorter run simulates nothing and would pass every criterion.
  if (!std::isfinite(s.duration_s) || s.duration_s < static_cast<double>(services::kTickPeriodNs) * 1e-9 ||
      s.duration_s > 1e6) {
    add("duration_s", "must be in [0.01, 1e6] s (one tick at least)");
  }
  const double tick_rate_hz = 1e9 / static_cast<double>(services::kTickPeriodNs);
  if (!std::isfinite(s.ground_truth_rate_hz) || s.ground_truth_rate_hz <= 0.0 ||
      s.ground_truth_rate_hz > tick_rate_hz) {
    add("ground_truth_rate_hz", "must be in (0, 100] Hz");
  } else {
    const double every = tick_rate_hz / s.ground_truth_rate_hz;
    if (std::abs(every - std::round(every)) > 1e-9) {
      add("ground_truth_rate_hz", "100 Hz / rate must be a whole number (100, 50, 25, 20, 10, ...)");
    }
  }
  if (std::abs(s.noise.rfid.rate_hz - 10.0) > 1e-12) {
    add("noise.rfid.rate_hz", "must be 10 Hz (the lockstep protocol's RFID rate)");
  }
  if (!std::isfinite(s.noise.proximity_relative_sigma) || s.noise.proximity_relative_sigma < 0.0 ||
      s.noise.proximity_relative_sigma > 1.0) {
    add("noise.proximity_relative_sigma", "must be in [0, 1]");
  }
  try {
    world::ValidateKinectModel(s.kinect);
  } catch (const std::invalid_argument& e) {
    add("kinect", e.what());
  }
  if (s.teams.empty()) add("teams", "at least one team is required");
  std::set<std::uint32_t> team_ids;
  for (std::size_t t = 0; t < s.teams.size(); ++t) {
    const TeamSetup& team = s.teams[t];
    const std::string prefix = "teams[" + std::to_string(t) + "]";
    if (!team_ids.insert(team.team_id).second) {
      add(prefix + ".team_id", "duplicate id " + std::to_string(team.team_id));
    }
    if (!(team.person_radius_m > 0.0 && team.person_radius_m < 2.0)) {
      add(prefix + ".person_radius_m", "must be in (0, 2) m");
    }
    if (!(team.person_height_m > 0.0 && team.person_height_m < 3.0)) {
      add(prefix + ".person_height_m", "must be in (0, 3) m");
    }
    if (const auto* path = std::get_if<PathMotion>(&team.person)) {
      if (path->waypoints_m.empty()) add(prefix + ".person.waypoints_m", "at least one waypoint");
      for (std::size_t w = 0; w < path->waypoints_m.size(); ++w) {
        if (!Finite(path->waypoints_m[w])) {
          add(prefix + ".person.waypoints_m[" + std::to_string(w) + "]", "must be finite");
        }
      }
    } else if (const auto* walk = std::get_if<RandomWalkMotion>(&team.person)) {
      if (!Finite(walk->start_m)) add(prefix + ".person.start_m", "must be finite");
    }
    if (team.robots.empty()) add(prefix + ".robots", "at least one robot is required");
    std::set<std::uint32_t> robot_ids;
    for (std::size_t r = 0; r < team.robots.size(); ++r) {
      const RobotSetup& robot = team.robots[r];
      const std::string rprefix = prefix + ".robots[" + std::to_string(r) + "]";
      if (!robot_ids.insert(robot.robot_id).second) {
        add(rprefix + ".robot_id", "duplicate id " + std::to_string(robot.robot_id) + " in team " +
                                       std::to_string(team.team_id));
      }
      const Pose2D& p = robot.initial_pose;
      if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.heading_rad)) {
        add(rprefix + ".initial_pose", "must be finite");
      }
      if (robot.config_path.empty()) add(rprefix + ".config_path", "must name a robot configuration");
    }
  }
  for (std::size_t i = 0; i < s.passers_by.size(); ++i) {
    const world::PedestrianSpec& spec = s.passers_by[i];
    const std::string prefix = "passers_by[" + std::to_string(i) + "]";
    if (spec.kind != world::BodyKind::kPasserBy) add(prefix + ".kind", "must be kPasserBy");
    if (!Finite(spec.start_m)) add(prefix + ".start_m", "must be finite");
    if (!(spec.desired_speed_mps > 0.0 && spec.desired_speed_mps < 3.0)) {
      add(prefix + ".desired_speed_mps", "must be in (0, 3) m/s");
    }
  }
  return problems;
}

SimulationSetup BuildSetupA(std::uint32_t team_count, const std::string& robot_config_path) {
  SimulationSetup s;
  s.name = "a";
  s.camera_mount = world::PaperKinectMount();
  s.duration_s = 60.0;
  const std::string config =
      robot_config_path.empty() ? config::DefaultRobotConfigPath() : robot_config_path;

  // The loop, 1 m from room 1's walls, corners rounded with radius 0.5 (arc points every 30°),
  // counter-clockwise from (2.5, 1) heading +x.
  constexpr double kCornerRadiusM = 0.5;
  const double quarter = std::numbers::pi / 2.0;
  struct Corner {
    Vec2 centre;
    double start_rad;
  };
  const Corner corners[] = {{{4.0 - kCornerRadiusM, 1.0 + kCornerRadiusM}, -quarter},
                            {{4.0 - kCornerRadiusM, 5.0 - kCornerRadiusM}, 0.0},
                            {{1.0 + kCornerRadiusM, 5.0 - kCornerRadiusM}, quarter},
                            {{1.0 + kCornerRadiusM, 1.0 + kCornerRadiusM}, 2.0 * quarter}};
  std::vector<Vec2> loop = {{2.5, 1.0}};
  for (const Corner& c : corners) {
    for (int step = 0; step <= 3; ++step) {
      const double a = c.start_rad + quarter * step / 3.0;
      loop.push_back(c.centre + kCornerRadiusM * Vec2{std::cos(a), std::sin(a)});
    }
  }

  for (std::uint32_t t = 0; t < team_count; ++t) {
    const Vec2 offset{12.0 * t, 0.0};
    const world::SceneDescription home = world::PaperHomeDescription();
    for (const world::WallSpec& wall : home.walls) {
      s.scene.walls.push_back({wall.a_m + offset, wall.b_m + offset});
    }
    TeamSetup team;
    team.team_id = t + 1;
    team.person_radius_m = world::kPaperPersonRadiusM;
    team.person_height_m = world::kPaperPersonHeightM;
    PathMotion path;
    for (Vec2 p : loop) path.waypoints_m.push_back(p + offset);
    path.walk.speed_mps = 0.5;
    path.walk.body_radius_m = world::kPaperPersonRadiusM;
    path.walk.loop = true;
    team.person = path;
    team.robots = {RobotSetup{1, {1.5 + offset.x, 1.0, 0.0}, config},
                   RobotSetup{2, {0.5 + offset.x, 1.0, 0.0}, config}};
    s.teams.push_back(std::move(team));
  }
  return s;
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint32_t team_id, std::uint32_t robot_id,
                         std::uint32_t stream) {
  // SplitMix64 (Steele, Lea, Flood 2014) over the seed and the packed stream identity.
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  std::uint64_t h = mix(seed);
  h = mix(h ^ team_id);
  h = mix(h ^ robot_id);
  return mix(h ^ stream);
}

}  // namespace swarmcare::simulator
