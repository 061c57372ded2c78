#include "swarmcare/simulator/simulated_world.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/world/contacts.h"

namespace swarmcare::simulator {

namespace {

// Stream identities for DeriveSeed.
enum SeedStream : std::uint32_t {
  kProximityStream = 1,
  kRfidStream = 2,
  kEncoderStream = 3,
  kKinectStream = 4,
  kPersonStream = 5,
  kPassersByStream = 6,
};

// 1-sigma a floor-tag fix reports: the reader's field jitter. The grid quantisation (pitch/√12
// per axis) is the robot's to add: its pose filter knows the tag pitch (robot_node.proto
// rfid_tag_pitch_m) and adds it itself, so reporting it here too counted it twice.
double FloorFixStdDev(const world::RfidModel& model) { return model.read_jitter_m; }

}  // namespace

const world::PathWalker& SimulatedWorld::Person::walker() const {
  return path ? *path : random_walk->walker();
}

SimulatedWorld::SimulatedWorld(const SimulationSetup& setup)
    : setup_(setup),
      scene_(setup.scene),
      passers_by_(setup.social_force,
                  setup.social_force_seed.value_or(DeriveSeed(setup.seed, 0, 0, kPassersByStream))) {
  if (auto problems = ValidateSetup(setup_); !problems.empty()) throw SetupError(problems);

  // People first: robots are placed after, so the body ids of static geometry and people do not
  // depend on the team sizes.
  for (const TeamSetup& team : setup_.teams) {
    Person person;
    person.team_id = team.team_id;
    if (const auto* path = std::get_if<PathMotion>(&team.person)) {
      person.path = std::make_unique<world::PathWalker>(path->waypoints_m, path->walk);
    } else {
      const auto& walk = std::get<RandomWalkMotion>(team.person);
      person.random_walk = std::make_unique<world::RandomWalker>(
          scene_, walk.start_m, walk.walk, walk.plan,
          walk.seed.value_or(DeriveSeed(setup_.seed, team.team_id, 0, kPersonStream)));
    }
    const world::PathWalker& w = person.walker();
    person.body_id = scene_.AddCylinder(world::BodyKind::kPerson, w.position_m(),
                                        team.person_radius_m, team.person_height_m);
    scene_.SetCylinderState(person.body_id, w.position_m(), w.velocity_mps());
    persons_.push_back(std::move(person));
  }
  for (const world::PedestrianSpec& spec : setup_.passers_by) passers_by_.AddPedestrian(&scene_, spec);

  for (std::size_t t = 0; t < setup_.teams.size(); ++t) {
    const TeamSetup& team = setup_.teams[t];
    for (const RobotSetup& robot_setup : team.robots) {
      const config::RobotConfig config = config::LoadRobotConfig(robot_setup.config_path);
      const control::ControllerParams params = config::ToControllerParams(config);
      SimulatedRobot robot;
      robot.team_id = team.team_id;
      robot.robot_id = robot_setup.robot_id;
      robot.body = params.body;
      robot.body_radius_m = config.body().body_radius_m();
      robot.body_height_m = config.body().body_height_m();
      robot.max_voltage_v = params.limits.max_voltage_v;
      robot.state.x_m = robot_setup.initial_pose.x_m;
      robot.state.y_m = robot_setup.initial_pose.y_m;
      robot.state.heading_rad = robot_setup.initial_pose.heading_rad;
      robot.body_id = scene_.AddCylinder(world::BodyKind::kRobot,
                                         {robot.state.x_m, robot.state.y_m}, robot.body_radius_m,
                                         robot.body_height_m);

      world::ProximityModel proximity;
      proximity.layout = params.proximity;
      proximity.mount_height_m = config.proximity().mount_height_m();
      proximity.min_range_m = config.proximity().range_min_m();
      proximity.max_range_m = config.proximity().range_max_m();
      proximity.relative_sigma = setup_.noise.proximity_relative_sigma;
      const std::uint32_t team_id = team.team_id, robot_id = robot.robot_id;
      robot.proximity = std::make_unique<world::ProximitySensors>(
          proximity, DeriveSeed(setup_.seed, team_id, robot_id, kProximityStream));
      robot.rfid = std::make_unique<world::RfidSensor>(
          setup_.noise.rfid, DeriveSeed(setup_.seed, team_id, robot_id, kRfidStream));
      robot.encoders = std::make_unique<world::WheelEncoders>(
          setup_.noise.encoders, DeriveSeed(setup_.seed, team_id, robot_id, kEncoderStream));
      robot.kinect = std::make_unique<world::DepthRenderer>(
          setup_.kinect, DeriveSeed(setup_.seed, team_id, robot_id, kKinectStream));
      robots_.push_back(std::move(robot));
      team_of_robot_.push_back(t);
    }
  }
}

int SimulatedWorld::RobotIndex(std::uint32_t team_id, std::uint32_t robot_id) const {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (robots_[i].team_id == team_id && robots_[i].robot_id == robot_id) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

void SimulatedWorld::SetDepthPixelSubset(const std::optional<world::DepthRenderer::PixelSubset>& subset) {
  for (SimulatedRobot& robot : robots_)
    if (robot.kinect) robot.kinect->set_pixel_subset(subset);
}

void SimulatedWorld::SetVoltages(std::size_t index, const dynamics::WheelVoltages& voltages) {
  robots_.at(index).held_voltages = voltages;
}

void SimulatedWorld::StepPlants(double dt_s) {
  for (SimulatedRobot& robot : robots_) {
    robot.state = dynamics::StepPlant(robot.state, robot.held_voltages, robot.body, dt_s);
    const dynamics::BodyVelocity v = dynamics::BodyVelocityFromWheels(
        robot.state.wheel_rate_right_radps, robot.state.wheel_rate_left_radps, robot.body);
    const Vec2 velocity{v.speed_mps * std::cos(robot.state.heading_rad),
                        v.speed_mps * std::sin(robot.state.heading_rad)};
    scene_.SetCylinderState(robot.body_id, {robot.state.x_m, robot.state.y_m}, velocity);
  }
}

void SimulatedWorld::StepPeople(double dt_s) {
  for (Person& person : persons_) {
    if (person.path) {
      person.path->Step(dt_s, &scene_);
    } else {
      person.random_walk->Step(scene_, dt_s);
    }
    const world::PathWalker& w = person.walker();
    scene_.SetCylinderState(person.body_id, w.position_m(), w.velocity_mps());
  }
  if (passers_by_.size() > 0) passers_by_.Step(&scene_, dt_s);
}

msgs::WheelEncoders SimulatedWorld::ReadEncoders(std::size_t index, double stamp_s,
                                                 double period_s) {
  SimulatedRobot& robot = robots_.at(index);
  const world::EncoderReading reading = robot.encoders->Read(
      robot.state.wheel_rate_left_radps, robot.state.wheel_rate_right_radps, stamp_s);
  robot.measured_left_angle_rad += reading.left_radps * period_s;
  robot.measured_right_angle_rad += reading.right_radps * period_s;
  msgs::WheelEncoders m;
  m.team_id = robot.team_id;
  m.robot_id = robot.robot_id;
  m.left_wheel_angle_rad = robot.measured_left_angle_rad;
  m.right_wheel_angle_rad = robot.measured_right_angle_rad;
  m.left_wheel_speed_radps = reading.left_radps;
  m.right_wheel_speed_radps = reading.right_radps;
  return m;
}

msgs::ProximityRanges SimulatedWorld::ReadProximity(std::size_t index) {
  SimulatedRobot& robot = robots_.at(index);
  const Pose2D pose{robot.state.x_m, robot.state.y_m, robot.state.heading_rad};
  const world::ProximityReadings readings = robot.proximity->Read(scene_, pose, robot.body_id);
  msgs::ProximityRanges m;
  m.team_id = robot.team_id;
  m.robot_id = robot.robot_id;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    m.range_m[i] = readings[i].range_m;
    m.valid[i] = readings[i].valid;
  }
  m.max_range_m = robot.proximity->model().max_range_m;
  return m;
}

msgs::RfidFix SimulatedWorld::ReadRfidSelf(std::size_t index, double stamp_s) {
  SimulatedRobot& robot = robots_.at(index);
  const world::RfidReading reading =
      robot.rfid->ReadFloorTag({robot.state.x_m, robot.state.y_m}, stamp_s);
  msgs::RfidFix m;
  m.team_id = robot.team_id;
  m.robot_id = robot.robot_id;
  m.kind = msgs::RfidFixKind::kRobotSelf;
  const bool ok = reading.status == world::RfidReading::Status::kOk;
  if (ok) {
    m.x_m = reading.position_m.x;
    m.y_m = reading.position_m.y;
  }
  m.std_dev_m = FloorFixStdDev(robot.rfid->model());
  m.valid = ok;
  return m;
}

msgs::RfidFix SimulatedWorld::ReadRfidPerson(std::size_t index, double stamp_s) {
  SimulatedRobot& robot = robots_.at(index);
  const world::PathWalker& person = persons_.at(team_of_robot_.at(index)).walker();
  const world::RfidReading reading = robot.rfid->ReadPersonTag(person.position_m(), stamp_s);
  msgs::RfidFix m;
  m.team_id = robot.team_id;
  m.robot_id = robot.robot_id;
  m.kind = msgs::RfidFixKind::kPersonTag;
  const bool ok = reading.status == world::RfidReading::Status::kOk;
  if (ok) {
    m.x_m = reading.position_m.x;
    m.y_m = reading.position_m.y;
  }
  m.std_dev_m = robot.rfid->model().person_sigma_m;
  m.valid = ok;
  return m;
}

void SimulatedWorld::RenderDepth(std::size_t index, double stamp_s, msgs::DepthFrame* out) {
  SimulatedRobot& robot = robots_.at(index);
  const Pose2D pose{robot.state.x_m, robot.state.y_m, robot.state.heading_rad};
  // Render into the robot's scratch frame, then hand its buffer to the message and take the
  // message's old buffer back: no copy of the image, no allocation once warmed up.
  robot.depth_scratch.data.swap(out->data);
  robot.kinect->Render(scene_, pose, setup_.camera_mount, stamp_s, &robot.depth_scratch);
  out->team_id = robot.team_id;
  out->robot_id = robot.robot_id;
  out->width = static_cast<std::uint32_t>(robot.depth_scratch.width);
  out->height = static_cast<std::uint32_t>(robot.depth_scratch.height);
  out->fx_px = robot.depth_scratch.intrinsics.fx_px;
  out->fy_px = robot.depth_scratch.intrinsics.fy_px;
  out->cx_px = robot.depth_scratch.intrinsics.cx_px;
  out->cy_px = robot.depth_scratch.intrinsics.cy_px;
  out->metres_per_unit = robot.depth_scratch.metres_per_unit;
  out->data.swap(robot.depth_scratch.data);
}

msgs::PersonPose SimulatedWorld::PersonPoseOf(std::size_t team_index) const {
  const Person& person = persons_.at(team_index);
  const world::PathWalker& w = person.walker();
  msgs::PersonPose m;
  m.team_id = person.team_id;
  m.x_m = w.pose().x_m;
  m.y_m = w.pose().y_m;
  m.heading_rad = w.pose().heading_rad;
  const Vec2 v = w.velocity_mps();
  m.vx_mps = v.x;
  m.vy_mps = v.y;
  return m;
}

GroundTruthFrame SimulatedWorld::Snapshot(std::uint64_t sim_tick, double time_s) const {
  GroundTruthFrame frame;
  frame.sim_tick = sim_tick;
  frame.time_s = time_s;
  frame.robots.reserve(robots_.size());
  for (const SimulatedRobot& robot : robots_) {
    RobotTruth truth;
    truth.team_id = robot.team_id;
    truth.robot_id = robot.robot_id;
    truth.x_m = robot.state.x_m;
    truth.y_m = robot.state.y_m;
    truth.heading_rad = robot.state.heading_rad;
    const dynamics::BodyVelocity v = dynamics::BodyVelocityFromWheels(
        robot.state.wheel_rate_right_radps, robot.state.wheel_rate_left_radps, robot.body);
    truth.speed_mps = v.speed_mps;
    truth.turn_rate_radps = v.turn_rate_radps;
    truth.right_voltage_v = robot.held_voltages.right_v;
    truth.left_voltage_v = robot.held_voltages.left_v;
    const world::BodyDisc disc{{robot.state.x_m, robot.state.y_m}, robot.body_radius_m, 0.0,
                               robot.body_height_m, robot.body_id};
    const world::ClearanceResult any = world::Clearance(scene_, disc);
    const world::ClearanceResult people = world::Clearance(scene_, disc, world::kPeopleKinds);
    truth.clearance_m = any.clearance_m;
    truth.closest_kind = any.body_id >= 0 ? world::BodyKindName(any.kind) : "";
    truth.people_clearance_m = people.clearance_m;
    truth.collision = any.collision;
    if (any.body_id >= 0) {
      const Vec2 towards = any.closest_point_m - disc.centre_m;
      const double distance = Norm(towards);
      if (distance > 1e-12) {
        const Vec2 velocity{v.speed_mps * std::cos(robot.state.heading_rad),
                            v.speed_mps * std::sin(robot.state.heading_rad)};
        truth.approach_speed_mps = Dot(velocity, towards) / distance;
      }
    }
    frame.robots.push_back(std::move(truth));
  }
  for (const Person& person : persons_) {
    const world::PathWalker& w = person.walker();
    const Vec2 v = w.velocity_mps();
    frame.people.push_back(
        {person.team_id, -1, w.pose().x_m, w.pose().y_m, w.pose().heading_rad, v.x, v.y});
  }
  for (int i = 0; i < passers_by_.size(); ++i) {
    const world::SocialForceModel::Agent& agent = passers_by_.agent(i);
    frame.people.push_back({0, i, agent.position_m.x, agent.position_m.y,
                            std::atan2(agent.velocity_mps.y, agent.velocity_mps.x),
                            agent.velocity_mps.x, agent.velocity_mps.y});
  }
  return frame;
}

}  // namespace swarmcare::simulator
