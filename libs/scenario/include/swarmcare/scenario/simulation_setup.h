// A scenario converted into what the world library needs, so a simulator is built in one call:
//   SimulationSetup setup = ToSimulationSetup(scenario::LoadScenario(path));
//   world::Scene scene(setup.scene);                     // static geometry
//   PersonMotion person(setup, scene);                    // the rehabilitee's motion model
//   world::SocialForceModel passers(setup.social_force, setup.social_force_seed);
//   for (auto& spec : setup.passers_by) passers.AddPedestrian(&scene, spec);
//   robots: setup.robot_start_poses, sensors: setup.proximity / rfid / encoders / kinect with
//   DeriveSeed(setup.seed, SeedStream::k..., robot index) as their seeds.
// Every random stream is derived from the scenario seed (SplitMix64), so one seed fixes the run.
#pragma once

#include <cstdint>
#include <variant>
#include <vector>

#include "swarmcare/common/types.h"
#include "swarmcare/metrics/recording.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/pedestrians.h"
#include "swarmcare/world/scene.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::scenario {

enum class SeedStream : std::uint64_t {
  kPersonWalk = 1,
  kSocialForce = 2,
  kProximity = 3,
  kRfid = 4,
  kEncoders = 5,
  kKinect = 6,
  kFamilyTables = 7,
  kFamilyWalk = 8,
  kFamilyPassersBy = 9,
};

// A seed for one random stream (and one robot, `index`) from the scenario seed.
std::uint64_t DeriveSeed(std::uint64_t scenario_seed, SeedStream stream, int index = 0);

// Slot offsets of the team in the person's frame (x ahead, y left), robot 0 the leader; see
// Team.Formation in scenario.proto. Throws std::invalid_argument if size < 1.
std::vector<Vec2> FormationSlotOffsets(Team::Formation formation, int size, double spacing_m);

struct PersonSetup {
  double radius_m = 0.25;
  double height_m = 1.7;
  world::PathWalkerParams walk;
  bool random_walk = false;
  std::vector<Vec2> path_m;           // the path's waypoints (random_walk = false)
  Vec2 start_m;                       // start position (both kinds)
  double start_heading_rad = 0.0;    // path: towards waypoint 1; random walk: 0 (+x)
  world::RandomWalkParams plan;       // (random_walk = true)
  std::uint64_t walk_seed = 0;        // (random_walk = true)
};

struct SimulationSetup {
  std::string name;
  world::SceneDescription scene;  // walls, tables, boxes
  PersonSetup person;
  world::SocialForceParams social_force;
  std::uint64_t social_force_seed = 0;
  std::vector<world::PedestrianSpec> passers_by;  // kind kPasserBy
  int team_size = 0;
  Team::Formation formation = Team::COLUMN;
  double spacing_m = 1.0;
  std::vector<Pose2D> robot_start_poses;
  double robot_radius_m = 0.2;  // from the robot configuration
  double robot_height_m = 0.45;
  world::ProximityModel proximity;  // layout and ranges from the robot configuration
  world::RfidModel rfid;
  world::EncoderModel encoders;
  bool kinect_enabled = true;
  world::KinectModel kinect;
  double duration_s = 0.0;
  double tick_s = 0.01;
  double record_period_s = 0.05;
  bool lockstep = true;
  std::uint64_t seed = 1;
  metrics::PassCriteria criteria;
  metrics::MetricsOptions metrics_options;
};

SimulationSetup ToSimulationSetup(const LoadedScenario& loaded);

// The info block of a recording of this setup (body sizes, passer-by flags).
metrics::RecordingInfo RecordingInfoOf(const SimulationSetup& setup);

// The rehabilitee's motion: a PathWalker on the scenario's path or a seeded RandomWalker.
class PersonMotion {
 public:
  // `scene` must hold the setup's static geometry (the random walk plans against it).
  PersonMotion(const SimulationSetup& setup, const world::Scene& scene);
  void Step(const world::Scene& scene, double dt_s);
  const Pose2D& pose() const;
  Vec2 velocity_mps() const;
  bool arrived() const;  // a non-looping path ended (never for a random walk)

 private:
  const world::PathWalker& walker() const;
  std::variant<world::PathWalker, world::RandomWalker> motion_;
};

}  // namespace swarmcare::scenario
