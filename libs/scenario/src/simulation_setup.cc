#include "swarmcare/scenario/simulation_setup.h"

#include <cmath>
#include <stdexcept>

#include "internal.h"
#include "swarmcare/control/trail.h"
#include "swarmcare/config/robot_config.h"

namespace swarmcare::scenario {

std::uint64_t DeriveSeed(std::uint64_t scenario_seed, SeedStream stream, int index) {
  // SplitMix64 (Steele, Lea, Flood 2014) over a mix of the three inputs: distinct streams get
  // statistically independent seeds, and seed 0 is as good as any other.
  std::uint64_t z = scenario_seed ^ (static_cast<std::uint64_t>(stream) * 0x9E3779B97F4A7C15ULL) ^
                    (static_cast<std::uint64_t>(static_cast<std::uint32_t>(index)) << 32);
  for (int round = 0; round < 2; ++round) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
  }
  return z;
}

std::vector<Vec2> FormationSlotOffsets(Team::Formation formation, int size, double spacing_m) {
  if (size < 1) throw std::invalid_argument("FormationSlotOffsets: team size must be ≥ 1");
  std::vector<Vec2> offsets;
  const double s = spacing_m;
  const double cos30 = std::sqrt(3.0) / 2.0;
  for (int k = 0; k < size; ++k) {
    if (k == 0 || formation == Team::COLUMN) {
      offsets.push_back({-(k + 1) * s, 0.0});
      continue;
    }
    const int rank = (k + 1) / 2;
    const double side = (k % 2 == 1) ? 1.0 : -1.0;  // odd: left, even: right
    if (formation == Team::WEDGE) offsets.push_back({-s - rank * s * cos30, side * rank * s * 0.5});
    else offsets.push_back({-s, side * rank * s});  // LINE_ABREAST
  }
  return offsets;
}

SimulationSetup ToSimulationSetup(const LoadedScenario& loaded) {
  const Scenario& s = loaded.scenario;
  SimulationSetup out;
  out.name = s.name();
  out.seed = s.run().seed();
  out.scene = detail::SceneDescriptionOf(s);

  const Person& person = s.person();
  PersonSetup& p = out.person;
  p.radius_m = person.radius_m();
  p.height_m = person.height_m();
  p.walk.speed_mps = person.speed_mps();
  p.walk.max_turn_rate_radps = person.max_turn_rate_radps();
  p.walk.corner_radius_m = person.corner_radius_m();
  p.walk.body_radius_m = person.radius_m();
  p.walk.robots.enabled = !person.inattentive();
  p.walk.robots.clearance_m = person.robot_clearance_m();
  p.walk.robots.step_over_height_m = person.step_over_height_m();
  const Pose2D start = detail::PersonStartPose(s);
  p.start_m = {start.x_m, start.y_m};
  p.start_heading_rad = start.heading_rad;
  if (person.has_random_walk()) {
    p.random_walk = true;
    p.plan = detail::RandomWalkParamsOf(person);
    p.walk_seed = DeriveSeed(out.seed, SeedStream::kPersonWalk);
  } else {
    for (const Point& w : person.path().waypoints()) p.path_m.push_back(detail::ToVec(w));
    p.walk.loop = person.path().loop();
  }

  out.social_force_seed = DeriveSeed(out.seed, SeedStream::kSocialForce);
  for (const PasserBy& pb : s.passers_by()) {
    world::PedestrianSpec spec;
    spec.kind = world::BodyKind::kPasserBy;
    spec.start_m = detail::ToVec(pb.start());
    for (const Point& w : pb.waypoints()) spec.waypoints_m.push_back(detail::ToVec(w));
    spec.desired_speed_mps = pb.speed_mps();
    spec.radius_m = pb.radius_m();
    spec.height_m = pb.height_m();
    spec.inattentive = pb.inattentive();
    spec.loop = pb.loop();
    out.passers_by.push_back(spec);
  }

  out.team_size = s.team().size();
  out.formation = s.team().formation();
  out.spacing_m = s.team().spacing_m();
  out.robot_start_poses = detail::RobotStartPoses(s);
  const config::RobotConfig& rc = loaded.robot_config;
  out.robot_radius_m = rc.body().body_radius_m();
  out.robot_height_m = rc.body().body_height_m();

  out.proximity.layout = config::ProximityLayoutOf(rc);
  out.proximity.mount_height_m = rc.proximity().mount_height_m();
  out.proximity.min_range_m = rc.proximity().range_min_m();
  out.proximity.max_range_m = rc.proximity().range_max_m();
  if (s.sensors().proximity().has_relative_sigma())
    out.proximity.relative_sigma = s.sensors().proximity().relative_sigma();

  const RfidNoise& rfid = s.sensors().rfid();
  if (rfid.has_rate_hz()) out.rfid.rate_hz = rfid.rate_hz();
  if (rfid.has_tag_pitch_m()) out.rfid.tag_pitch_m = rfid.tag_pitch_m();
  if (rfid.has_read_jitter_m()) out.rfid.read_jitter_m = rfid.read_jitter_m();
  if (rfid.has_miss_probability()) out.rfid.miss_probability = rfid.miss_probability();
  if (rfid.has_person_sigma_m()) out.rfid.person_sigma_m = rfid.person_sigma_m();
  if (rfid.has_person_dropout_probability())
    out.rfid.person_dropout_probability = rfid.person_dropout_probability();

  const EncoderNoise& enc = s.sensors().encoders();
  if (enc.has_sigma_radps()) out.encoders.sigma_radps = enc.sigma_radps();
  if (enc.has_slip_start_probability()) out.encoders.slip_start_probability = enc.slip_start_probability();
  if (enc.has_slip_duration_s()) out.encoders.slip_duration_s = enc.slip_duration_s();
  if (enc.has_max_slip_ratio()) out.encoders.max_slip_ratio = enc.max_slip_ratio();

  out.kinect_enabled = s.sensors().kinect().enabled();
  out.kinect = detail::KinectModelOf(s);

  out.duration_s = s.run().duration_s();
  out.tick_s = s.run().tick_s();
  out.record_period_s = s.run().record_period_s();
  out.lockstep = s.run().mode() == Run::LOCKSTEP;
  out.criteria = CriteriaOf(s);
  out.metrics_options = MetricsOptionsOf(s);
  return out;
}

metrics::RecordingInfo RecordingInfoOf(const SimulationSetup& setup) {
  metrics::RecordingInfo info;
  info.name = setup.name;
  info.robot_radius_m = setup.robot_radius_m;
  info.robot_height_m = setup.robot_height_m;
  info.person_radius_m = setup.person.radius_m;
  for (const world::PedestrianSpec& spec : setup.passers_by) {
    info.passer_by_radius_m.push_back(spec.radius_m);
    info.passer_by_inattentive.push_back(spec.inattentive);
  }
  info.robot_count = setup.team_size;
  info.passer_by_count = static_cast<int>(setup.passers_by.size());
  return info;
}

void FillFormationSlots(const SimulationSetup& setup, metrics::Recording* recording) {
  const int robots = recording->info.robot_count;
  if (robots < 1 || recording->samples.empty()) return;
  const std::vector<Vec2> offsets = FormationSlotOffsets(setup.formation, robots, setup.spacing_m);
  // The trails reach back this far before the first sample; no slot is ever further behind.
  constexpr double kBackExtensionM = 100.0;
  // Trails keep their whole length (a 120 s walk is ~60 m, ~3000 points at the 2 cm spacing the
  // robot nodes use); PointBehind walks back only as far as the slot distance.
  constexpr double kTrailLengthM = 1e6;
  constexpr double kTrailSpacingM = 0.02;
  auto behind = [&](const Pose2D& first) {
    return Vec2{first.x_m, first.y_m} -
           kBackExtensionM * Vec2{std::cos(first.heading_rad), std::sin(first.heading_rad)};
  };
  const metrics::Sample& first = recording->samples.front();
  control::Trail person_trail(kTrailLengthM, kTrailSpacingM);
  person_trail.Add(behind(first.person));
  std::vector<control::Trail> robot_trail(static_cast<std::size_t>(robots),
                                          control::Trail(kTrailLengthM, kTrailSpacingM));
  for (int r = 0; r < robots; ++r)
    robot_trail[static_cast<std::size_t>(r)].Add(behind(first.robots[static_cast<std::size_t>(r)].pose));

  for (metrics::Sample& s : recording->samples) {
    person_trail.Add({s.person.x_m, s.person.y_m});
    for (int r = 0; r < robots; ++r) {
      const Pose2D& pose = s.robots[static_cast<std::size_t>(r)].pose;
      robot_trail[static_cast<std::size_t>(r)].Add({pose.x_m, pose.y_m});
    }
    // Slot index per robot: the leader 0, followers 1, 2, … in robot order; −1 without a role.
    std::vector<int> slot(static_cast<std::size_t>(robots), -1);
    int next = 1;
    for (int r = 0; r < robots; ++r) {
      const metrics::RobotRole role = s.robots[static_cast<std::size_t>(r)].role;
      if (role == metrics::RobotRole::kLeader) slot[static_cast<std::size_t>(r)] = 0;
      else if (role == metrics::RobotRole::kFollower && next < robots) slot[static_cast<std::size_t>(r)] = next++;
    }
    for (int r = 0; r < robots; ++r) {
      metrics::RobotSample& robot = s.robots[static_cast<std::size_t>(r)];
      const int k = slot[static_cast<std::size_t>(r)];
      if (robot.has_slot || k < 0) continue;
      const Vec2 offset = offsets[static_cast<std::size_t>(k)];
      const Pose2D* target_pose = nullptr;
      const control::Trail* target_trail = nullptr;
      Vec2 relative;
      if (robot.target == metrics::kTargetPerson) {
        target_pose = &s.person;
        target_trail = &person_trail;
        relative = offset;
      } else if (robot.target >= 0 && robot.target < robots && robot.target != r &&
                 slot[static_cast<std::size_t>(robot.target)] >= 0) {
        const std::size_t t = static_cast<std::size_t>(robot.target);
        target_pose = &s.robots[t].pose;
        target_trail = &robot_trail[t];
        relative = offset - offsets[static_cast<std::size_t>(slot[t])];
      } else {
        continue;
      }
      if (relative.y == 0.0 && relative.x < 0.0) {
        if (const auto on_trail = target_trail->PointBehind(-relative.x)) {
          robot.slot_m = on_trail->position;
          robot.has_slot = true;
        }
      } else {
        robot.slot_m = RobotToWorld(*target_pose, relative);
        robot.has_slot = true;
      }
    }
  }
}

namespace {
std::variant<world::PathWalker, world::RandomWalker> MakeMotion(const SimulationSetup& setup,
                                                                 const world::Scene& scene) {
  const PersonSetup& p = setup.person;
  if (p.random_walk)
    return std::variant<world::PathWalker, world::RandomWalker>(
        std::in_place_type<world::RandomWalker>, scene, p.start_m, p.walk, p.plan, p.walk_seed);
  return std::variant<world::PathWalker, world::RandomWalker>(std::in_place_type<world::PathWalker>,
                                                              p.path_m, p.walk);
}
}  // namespace

PersonMotion::PersonMotion(const SimulationSetup& setup, const world::Scene& scene)
    : motion_(MakeMotion(setup, scene)) {}

void PersonMotion::Step(const world::Scene& scene, double dt_s) {
  if (auto* path = std::get_if<world::PathWalker>(&motion_)) path->Step(dt_s, &scene);
  else std::get<world::RandomWalker>(motion_).Step(scene, dt_s);
}

const world::PathWalker& PersonMotion::walker() const {
  if (const auto* path = std::get_if<world::PathWalker>(&motion_)) return *path;
  return std::get<world::RandomWalker>(motion_).walker();
}

const Pose2D& PersonMotion::pose() const { return walker().pose(); }
Vec2 PersonMotion::velocity_mps() const { return walker().velocity_mps(); }
bool PersonMotion::arrived() const {
  return std::holds_alternative<world::PathWalker>(motion_) && walker().arrived();
}

ScenarioWorld::ScenarioWorld(const SimulationSetup& setup)
    : scene_(setup.scene), person_(setup, scene_), passers_(setup.social_force, setup.social_force_seed) {
  const Pose2D& p = person_.pose();
  person_body_id_ = scene_.AddCylinder(world::BodyKind::kPerson, {p.x_m, p.y_m}, setup.person.radius_m,
                                       setup.person.height_m);
  for (const Pose2D& pose : setup.robot_start_poses) {
    robot_body_ids_.push_back(scene_.AddCylinder(world::BodyKind::kRobot, {pose.x_m, pose.y_m},
                                                 setup.robot_radius_m, setup.robot_height_m));
    robot_poses_.push_back(pose);
    robot_speeds_mps_.push_back(0.0);
  }
  for (const world::PedestrianSpec& spec : setup.passers_by) passers_.AddPedestrian(&scene_, spec);
}

void ScenarioWorld::StepPeople(double dt_s) {
  person_.Step(scene_, dt_s);
  const Pose2D& p = person_.pose();
  scene_.SetCylinderState(person_body_id_, {p.x_m, p.y_m}, person_.velocity_mps());
  passers_.Step(&scene_, dt_s);
}

void ScenarioWorld::SetRobotState(int index, const Pose2D& pose, double speed_mps) {
  const std::size_t i = static_cast<std::size_t>(index);
  if (index < 0 || i >= robot_body_ids_.size())
    throw std::out_of_range("ScenarioWorld::SetRobotState: no robot " + std::to_string(index));
  robot_poses_[i] = pose;
  robot_speeds_mps_[i] = speed_mps;
  scene_.SetCylinderState(robot_body_ids_[i], {pose.x_m, pose.y_m},
                          speed_mps * Vec2{std::cos(pose.heading_rad), std::sin(pose.heading_rad)});
}

metrics::Sample ScenarioWorld::Snapshot(double time_s, std::vector<metrics::RobotSample> robots) const {
  if (robots.size() != robot_body_ids_.size())
    throw std::invalid_argument("ScenarioWorld::Snapshot: " + std::to_string(robots.size()) +
                                " robot samples for a team of " + std::to_string(robot_body_ids_.size()));
  metrics::Sample s;
  s.time_s = time_s;
  s.person = person_.pose();
  s.person_velocity_mps = person_.velocity_mps();
  for (int i = 0; i < passers_.size(); ++i)
    s.passers_by.push_back({passers_.agent(i).position_m, passers_.agent(i).velocity_mps});
  for (std::size_t i = 0; i < robots.size(); ++i) {
    robots[i].pose = robot_poses_[i];
    robots[i].speed_mps = robot_speeds_mps_[i];
  }
  s.robots = std::move(robots);
  return s;
}

}  // namespace swarmcare::scenario
