// A scenario converted into what the world library needs, so a simulator is built in one call:
//   SimulationSetup setup = ToSimulationSetup(scenario::LoadScenario(path));
//   ScenarioWorld world(setup);   // scene with every body, the person's and passers-by's models
// or piece by piece:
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

// Fills the slots of a recording that has none (has_slot = false) from the scenario's formation,
// with the rule the robot nodes steer by (services/robot_node Target()), applied to ground truth,
// so the following error is measured against the slot the robots actually aim for:
// - per sample the leader (role kLeader) takes formation slot 0, the followers (kFollower) slots
//   1, 2, … in robot order; a robot's offset relative to its recorded target is its slot's offset
//   (FormationSlotOffsets) minus the target's (the person's is zero);
// - an offset straight behind (y = 0, x < 0: the leader behind the person, column followers) is a
//   trail slot: the point −x behind the target *along the path the target walked* (control::Trail
//   over the target's recorded positions up to this sample), so at a corner the slot lies on the
//   target's path round the corner, not on the rigid offset in the target's frame;
// - any other offset (wedge, line abreast) is rigid in the target's frame (its recorded pose).
// Every trail starts with a point 100 m behind the target's first position along its first
// heading (the robots start behind their targets, on that line), so a slot exists from the first
// sample. Robots without a role or a target keep has_slot = false; samples that already have a
// slot are kept. The robot nodes do the same on their estimates (the person's filtered RFID
// track, the leader's pose estimate) and, for the leader, with following_distance_m of the robot
// configuration: the shipped scenarios' spacing_m equals it (1 m).
void FillFormationSlots(const SimulationSetup& setup, metrics::Recording* recording);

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

// The moving world of a scenario: the scene with its static geometry, the person's cylinder, one
// cylinder per robot (at its start pose) and the passers-by (social force), in that order of body
// creation. The simulator moves the robots (SetRobotState, from its plant integration) and calls
// StepPeople once per tick: the person walks, then the passers-by react to everyone's current
// positions. Deterministic: all randomness comes from the setup's derived seeds.
class ScenarioWorld {
 public:
  explicit ScenarioWorld(const SimulationSetup& setup);

  // Advances the person and the passers-by by dt_s.
  void StepPeople(double dt_s);
  // Moves robot `index`'s cylinder (velocity along its heading). Throws std::out_of_range.
  void SetRobotState(int index, const Pose2D& pose, double speed_mps);

  world::Scene& scene() { return scene_; }
  const world::Scene& scene() const { return scene_; }
  const PersonMotion& person() const { return person_; }
  const world::SocialForceModel& passers_by() const { return passers_; }
  int person_body_id() const { return person_body_id_; }
  const std::vector<int>& robot_body_ids() const { return robot_body_ids_; }
  const std::vector<Pose2D>& robot_poses() const { return robot_poses_; }
  const std::vector<double>& robot_speeds_mps() const { return robot_speeds_mps_; }

  // Ground truth for the metrics: the person and passers-by now, with the caller's robot samples
  // (pose and speed are overwritten with this world's state). Throws std::invalid_argument if
  // robots.size() differs from the team size.
  metrics::Sample Snapshot(double time_s, std::vector<metrics::RobotSample> robots) const;

 private:
  world::Scene scene_;
  PersonMotion person_;
  world::SocialForceModel passers_;
  int person_body_id_ = -1;
  std::vector<int> robot_body_ids_;
  std::vector<Pose2D> robot_poses_;
  std::vector<double> robot_speeds_mps_;
};

}  // namespace swarmcare::scenario
