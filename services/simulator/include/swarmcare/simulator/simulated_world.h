// The simulated world without any transport: the scene, every robot's plant (eq 1-4 with the
// kinematics of ERRATA.md, integrated by dynamics::StepPlant, RK4 with the voltages held), the
// people (the teams' persons on paths or random walks, passers-by on the social-force model),
// and every robot's sensors (proximity rangers, RFID reader, wheel encoders, Kinect), each with
// its own seeded noise stream. The Simulator (simulator.h) decides when each sensor is read and
// publishes what it returns; tests and the batch runner may drive this class directly.
//
// Deterministic: the same setup gives the same numbers, call for call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "swarmcare/common/types.h"
#include "swarmcare/dynamics/plant.h"
#include "swarmcare/msgs/messages.h"
#include "swarmcare/simulator/ground_truth.h"
#include "swarmcare/simulator/setup.h"
#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/pedestrians.h"
#include "swarmcare/world/scene.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::simulator {

// One simulated robot: its identity, the plant state and parameters, and its sensors.
struct SimulatedRobot {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 0;
  int body_id = -1;
  dynamics::BodyParams body;
  double body_radius_m = 0.2;
  double body_height_m = 0.45;
  double max_voltage_v = 24.0;  // commands beyond ±this are rejected (limits.max_voltage_v)
  dynamics::PlantState state;
  dynamics::WheelVoltages held_voltages;  // zero-order hold between commands
  // Encoder angles integrated from the measured rates (so slip shows in both).
  double measured_left_angle_rad = 0.0;
  double measured_right_angle_rad = 0.0;
  std::unique_ptr<world::ProximitySensors> proximity;
  std::unique_ptr<world::RfidSensor> rfid;
  std::unique_ptr<world::WheelEncoders> encoders;
  std::unique_ptr<world::DepthRenderer> kinect;
  DepthFrame depth_scratch;  // the renderer's reusable output buffer
};

class SimulatedWorld {
 public:
  // Builds the scene, loads every robot's configuration, places bodies. Throws SetupError on an
  // invalid setup, config::ConfigError on a bad robot configuration, std::invalid_argument from
  // the world models on malformed geometry or sensor models.
  explicit SimulatedWorld(const SimulationSetup& setup);

  const SimulationSetup& setup() const { return setup_; }
  const world::Scene& scene() const { return scene_; }
  std::size_t robot_count() const { return robots_.size(); }
  const SimulatedRobot& robot(std::size_t index) const { return robots_.at(index); }
  // Index of (team, robot) in robot order (teams in setup order, robots in team order); -1 if
  // no such robot.
  int RobotIndex(std::uint32_t team_id, std::uint32_t robot_id) const;
  std::size_t team_count() const { return setup_.teams.size(); }

  // Every robot's Kinect renders only these pixels from now on (world::DepthRenderer::
  // set_pixel_subset; std::nullopt: every pixel). Throws std::invalid_argument if the subset does
  // not fit the Kinect model.
  void SetDepthPixelSubset(const std::optional<world::DepthRenderer::PixelSubset>& subset);

  // Sets the voltages held from now on (callers check them first).
  void SetVoltages(std::size_t index, const dynamics::WheelVoltages& voltages);
  // One RK4 step of every plant (dynamics::StepPlant) with the held voltages; moves the robots'
  // bodies in the scene.
  void StepPlants(double dt_s);
  // Moves every person and passer-by by dt_s (robots are seen at their current positions).
  void StepPeople(double dt_s);

  // Sensor reads. They fill content and keys; the caller sets stamp_ns and sim_tick.
  // Encoders: one reading, angles advanced by the measured rates over period_s.
  msgs::WheelEncoders ReadEncoders(std::size_t index, double stamp_s, double period_s);
  msgs::ProximityRanges ReadProximity(std::size_t index);
  // The robot's own floor-tag fix (kRobotSelf) and its read of its team's person tag
  // (kPersonTag); valid = false on a miss. Call only at the 10 Hz RFID instants.
  msgs::RfidFix ReadRfidSelf(std::size_t index, double stamp_s);
  msgs::RfidFix ReadRfidPerson(std::size_t index, double stamp_s);
  // Renders the robot's Kinect frame into *out (data buffer reused).
  void RenderDepth(std::size_t index, double stamp_s, msgs::DepthFrame* out);
  // Ground-truth pose of team `team_index`'s person.
  msgs::PersonPose PersonPoseOf(std::size_t team_index) const;

  // Everything the metrics need at this instant.
  GroundTruthFrame Snapshot(std::uint64_t sim_tick, double time_s) const;

 private:
  struct Person {
    std::uint32_t team_id = 0;
    int body_id = -1;
    std::unique_ptr<world::PathWalker> path;
    std::unique_ptr<world::RandomWalker> random_walk;
    const world::PathWalker& walker() const;
  };

  SimulationSetup setup_;
  world::Scene scene_;
  std::vector<SimulatedRobot> robots_;
  std::vector<Person> persons_;  // one per team, in team order
  std::vector<std::size_t> team_of_robot_;  // team index of each robot
  world::SocialForceModel passers_by_;
};

}  // namespace swarmcare::simulator
