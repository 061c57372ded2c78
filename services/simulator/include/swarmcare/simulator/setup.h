// What a simulation run is made of: the scene, the teams (one escorted person and its robots
// each), passers-by, sensor models with their noise, the Kinect model and mount, seed, duration
// and mode. Plain values that a scenario loader (libs/scenario, when it lands) or BuildSetupA
// fills in; ValidateSetup checks them once before a run.
//
// Identifiers: team ids and robot ids are the DDS key values the samples carry (msgs::*::team_id,
// robot_id); robot ids are unique within a team. BuildSetupA uses team 1.., robot 1 = leader,
// robot 2 = follower.
//
// Seeds: every random stream (each robot's proximity, RFID, encoder and Kinect noise, each
// person's random walk, the passers-by) gets its own seed derived from `seed` and the stream's
// identity (DeriveSeed), so adding a robot never changes another robot's noise.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "swarmcare/common/types.h"
#include "swarmcare/scenario/scenario.pb.h"
#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/pedestrians.h"
#include "swarmcare/world/scene.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::simulator {

enum class SimulationMode : std::uint8_t {
  kLockstep,  // services/common lockstep.h: ticks advance when every robot replied
  kRealTime,  // the steady clock drives the plant and the sensors
};

const char* ModeName(SimulationMode mode);

// The person walks a fixed polyline (world::PathWalker; starts at waypoints_m[0]).
struct PathMotion {
  std::vector<Vec2> waypoints_m;
  world::PathWalkerParams walk;
};

// The person walks a seeded random sequence of reachable waypoints (world::RandomWalker).
struct RandomWalkMotion {
  Vec2 start_m;
  world::PathWalkerParams walk;
  world::RandomWalkParams plan;
  std::optional<std::uint64_t> seed;  // default: DeriveSeed(setup seed, team, 0, person stream)
};

using PersonMotion = std::variant<PathMotion, RandomWalkMotion>;

struct RobotSetup {
  std::uint32_t robot_id = 1;
  Pose2D initial_pose;
  // A robot configuration (libs/config, robot.proto): body parameters (eq 1-4), footprint,
  // proximity layout and ranges, voltage limit.
  std::string config_path;
};

struct TeamSetup {
  std::uint32_t team_id = 1;
  PersonMotion person;
  double person_radius_m = 0.25;
  double person_height_m = 1.7;
  std::vector<RobotSetup> robots;
  // The formation the followers drive (scenario Team.formation/spacing_m; launcher plan.h).
  scenario::Team::Formation formation = scenario::Team::COLUMN;
  double spacing_m = 1.0;
};

// Noise models of the simulated sensors (world/sensors.h has each model's rationale). The
// proximity rangers' layout, mount height and range come from each robot's configuration; the
// RFID rate is fixed by the lockstep protocol (10 Hz) and must stay 10.
struct SensorNoise {
  double proximity_relative_sigma = 0.03;
  world::RfidModel rfid;
  world::EncoderModel encoders;
};

struct SimulationSetup {
  std::string name = "unnamed";
  world::SceneDescription scene;
  std::vector<TeamSetup> teams;
  std::vector<world::PedestrianSpec> passers_by;  // kind must be kPasserBy
  world::SocialForceParams social_force;
  std::optional<std::uint64_t> social_force_seed;  // default: derived from seed
  // false: no Kinect, no DepthFrame samples at all (nodes then expect none).
  bool kinect_enabled = true;
  world::KinectModel kinect;  // 640x480 by default; world::KinectQvgaModel() for 320x240
  CameraMount camera_mount;   // same on every robot
  SensorNoise noise;
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  SimulationMode mode = SimulationMode::kLockstep;
  std::uint32_t simulation_id = 0;  // SimTick key
  // Ground-truth recording rate; 100 Hz / rate must be a whole number (one record every N ticks).
  double ground_truth_rate_hz = 100.0;
};

// A setup that cannot run. what() lists every problem, one per line, each naming the field
// (e.g. "teams[0].robots[1].robot_id: duplicate id 2 in team 1").
class SetupError : public std::runtime_error {
 public:
  explicit SetupError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// Problems with the setup's values (robot configuration files are checked when loaded). Empty
// when the setup is usable.
std::vector<std::string> ValidateSetup(const SimulationSetup& setup);

// Setup "a" of paper-setups.md: the home, no obstacles; the person walks a rounded-rectangle loop
// in room 1, 1 m from the walls (corners (1,1)-(4,5), corner radius 0.5), at 0.5 m/s, starting at
// (2.5, 1) heading +x; the leader (robot 1) starts 1 m behind, the follower (robot 2) 2 m behind,
// both facing +x. With team_count > 1 each further team gets its own copy of the home, shifted by
// 12 m along x per team (teams 1..N), so teams share a simulation without meeting.
// robot_config_path: the configuration every robot uses (the shipped default when empty).
SimulationSetup BuildSetupA(std::uint32_t team_count = 1, const std::string& robot_config_path = "");

// The seed of one random stream: SplitMix64 of the run seed mixed with the stream's identity.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint32_t team_id, std::uint32_t robot_id,
                         std::uint32_t stream);

}  // namespace swarmcare::simulator
