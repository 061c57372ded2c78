#include "swarmcare/simulator/from_scenario.h"

#include <cmath>

#include "swarmcare/scenario/simulation_setup.h"
#include "swarmcare/services/lockstep.h"
#include "swarmcare/world/example_scenes.h"

namespace swarmcare::simulator {

SimulationSetup FromScenario(const scenario::LoadedScenario& loaded, std::uint32_t team_id) {
  const scenario::SimulationSetup in = scenario::ToSimulationSetup(loaded);
  std::vector<std::string> problems;
  const double tick_s = static_cast<double>(services::kTickPeriodNs) * 1e-9;
  if (std::abs(in.tick_s - tick_s) > 1e-12) {
    problems.push_back(loaded.origin + ": run.tick_s: must be 0.01 (the lockstep tick)");
  }
  const double ticks_per_record = in.record_period_s / tick_s;
  if (!(in.record_period_s > 0.0) || std::abs(ticks_per_record - std::round(ticks_per_record)) > 1e-9) {
    problems.push_back(loaded.origin + ": run.record_period_s: must be a whole number of 0.01 s ticks");
  }
  if (!problems.empty()) throw SetupError(problems);

  SimulationSetup out;
  out.name = in.name;
  out.scene = in.scene;
  out.passers_by = in.passers_by;
  out.social_force = in.social_force;
  out.social_force_seed = in.social_force_seed;
  out.kinect_enabled = in.kinect_enabled;
  out.kinect = in.kinect;
  out.noise.proximity_relative_sigma = in.proximity.relative_sigma;
  out.noise.rfid = in.rfid;
  out.noise.encoders = in.encoders;
  out.seed = in.seed;
  out.duration_s = in.duration_s;
  out.mode = in.lockstep ? SimulationMode::kLockstep : SimulationMode::kRealTime;
  out.ground_truth_rate_hz = 1.0 / in.record_period_s;
  // The Kinect sits where the world library's paper robots carry it.
  out.camera_mount = world::PaperKinectMount();

  TeamSetup team;
  team.team_id = team_id;
  team.person_radius_m = in.person.radius_m;
  team.person_height_m = in.person.height_m;
  team.formation = in.formation;
  team.spacing_m = in.spacing_m;
  if (in.person.random_walk) {
    team.person = RandomWalkMotion{in.person.start_m, in.person.walk, in.person.plan,
                                   in.person.walk_seed};
  } else {
    team.person = PathMotion{in.person.path_m, in.person.walk};
  }
  for (std::size_t i = 0; i < in.robot_start_poses.size(); ++i) {
    team.robots.push_back(
        RobotSetup{static_cast<std::uint32_t>(i + 1), in.robot_start_poses[i], loaded.robot_config_path});
  }
  out.teams.push_back(std::move(team));
  return out;
}

SimulationSetup LoadSetupFromScenario(const std::string& path_or_built_in, std::uint32_t team_id) {
  const std::string prefix = "built-in:";
  if (path_or_built_in.rfind(prefix, 0) == 0) {
    return FromScenario(scenario::BuiltIn(path_or_built_in.substr(prefix.size())), team_id);
  }
  return FromScenario(scenario::LoadScenario(path_or_built_in), team_id);
}

}  // namespace swarmcare::simulator
