#include "swarmcare/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "internal.h"
#include "swarmcare/config/robot_config.h"
#include "swarmcare/scenario/simulation_setup.h"
#include "swarmcare/world/contacts.h"
#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/geometry.h"
#include "swarmcare/world/pedestrians.h"

namespace swarmcare::scenario {

namespace detail {

world::TableSpec TableSpecOf(const Table& table) {
  world::TableSpec t;
  t.centre_m = ToVec(table.centre());
  t.length_m = table.length_m();
  t.width_m = table.width_m();
  t.yaw_rad = table.yaw_deg() * kDegToRad;
  t.solid = table.kind() == Table::LOW;
  t.height_m = table.has_height_m() ? table.height_m() : (t.solid ? 0.3 : 0.75);
  t.top_thickness_m = table.top_thickness_m();
  t.leg_size_m = table.leg_size_m();
  return t;
}

world::BoxSpec BoxSpecOf(const Box& box) {
  world::BoxSpec b;
  b.centre_m = ToVec(box.centre());
  b.length_m = box.length_m();
  b.width_m = box.width_m();
  b.yaw_rad = box.yaw_deg() * kDegToRad;
  b.z_min_m = box.z_min_m();
  b.z_max_m = box.z_max_m();
  return b;
}

world::SceneDescription SceneDescriptionOf(const Scenario& scenario) {
  world::SceneDescription d;
  d.wall_height_m = scenario.room().wall_height_m();
  for (const Wall& w : scenario.room().walls()) d.walls.push_back({ToVec(w.a()), ToVec(w.b())});
  for (const Table& t : scenario.tables()) d.tables.push_back(TableSpecOf(t));
  for (const Box& b : scenario.boxes()) d.boxes.push_back(BoxSpecOf(b));
  return d;
}

std::string BodyName(const Scenario& scenario, int body_id) {
  const int walls = scenario.room().walls_size();
  const int tables = scenario.tables_size();
  if (body_id < walls) return "room.walls[" + std::to_string(body_id) + "]";
  if (body_id < walls + tables) {
    const int t = body_id - walls;
    return "tables[" + std::to_string(t) + "] (" +
           (scenario.tables(t).kind() == Table::LOW ? "low" : "dining") + ")";
  }
  return "boxes[" + std::to_string(body_id - walls - tables) + "]";
}

Pose2D PersonStartPose(const Scenario& scenario) {
  const Person& person = scenario.person();
  if (person.has_path() && person.path().waypoints_size() >= 1) {
    const Vec2 a = ToVec(person.path().waypoints(0));
    double heading = 0.0;
    if (person.path().waypoints_size() >= 2) {
      const Vec2 d = ToVec(person.path().waypoints(1)) - a;
      if (Norm(d) > 0.0) heading = std::atan2(d.y, d.x);
    }
    return {a.x, a.y, heading};
  }
  if (person.has_random_walk()) {
    const Vec2 a = ToVec(person.random_walk().start());
    return {a.x, a.y, 0.0};
  }
  return {};
}

std::vector<Pose2D> RobotStartPoses(const Scenario& scenario) {
  const Team& team = scenario.team();
  std::vector<Pose2D> poses;
  if (team.robots_size() > 0) {
    for (const RobotStart& r : team.robots())
      poses.push_back({r.position().x_m(), r.position().y_m(), r.heading_deg() * kDegToRad});
    return poses;
  }
  const Pose2D person = PersonStartPose(scenario);
  for (const Vec2& offset : FormationSlotOffsets(team.formation(), std::max(team.size(), 1),
                                                 team.spacing_m())) {
    const Vec2 p = RobotToWorld(person, offset);
    poses.push_back({p.x, p.y, person.heading_rad});
  }
  return poses;
}

Bounds RoomBounds(const Scenario& scenario) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Bounds b{{kInf, kInf}, {-kInf, -kInf}};
  for (const Wall& w : scenario.room().walls()) {
    for (const Point& p : {w.a(), w.b()}) {
      b.min_m = {std::min(b.min_m.x, p.x_m()), std::min(b.min_m.y, p.y_m())};
      b.max_m = {std::max(b.max_m.x, p.x_m()), std::max(b.max_m.y, p.y_m())};
    }
  }
  return b;
}

}  // namespace detail

namespace {

using detail::ToVec;

std::string Format(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

std::string Index(const std::string& field, int i) { return field + "[" + std::to_string(i) + "]"; }

// Semantic validation state: the scene and the helpers that name what was hit.
class Validator {
 public:
  Validator(const Scenario& s, std::string origin, double robot_radius_m, double robot_height_m)
      : s_(s), origin_(std::move(origin)), robot_radius_m_(robot_radius_m),
        robot_height_m_(robot_height_m) {}

  std::vector<std::string> Run() {
    CheckRoomAndObstacles();
    if (!scene_ok_) return problems_;  // later checks need a scene
    CheckPerson();
    CheckPassersBy();
    CheckTeam();
    CheckSensorsAndRun();
    return problems_;
  }

 private:
  void Add(const std::string& path, const std::string& what) {
    problems_.push_back(config::Problem(origin_, path, what));
  }

  bool InsideRoom(Vec2 p, double radius_m) const {
    return p.x - radius_m >= bounds_.min_m.x - 1e-9 && p.x + radius_m <= bounds_.max_m.x + 1e-9 &&
           p.y - radius_m >= bounds_.min_m.y - 1e-9 && p.y + radius_m <= bounds_.max_m.y + 1e-9;
  }
  std::string RoomText() const {
    return "the walls span x ∈ [" + Format(bounds_.min_m.x) + ", " + Format(bounds_.max_m.x) +
           "], y ∈ [" + Format(bounds_.min_m.y) + ", " + Format(bounds_.max_m.y) + "]";
  }

  void CheckRoomAndObstacles() {
    for (int i = 0; i < s_.room().walls_size(); ++i) {
      const Wall& w = s_.room().walls(i);
      if (Norm(ToVec(w.a()) - ToVec(w.b())) < 1e-6) Add(Index("room.walls", i), "has zero length");
    }
    bounds_ = detail::RoomBounds(s_);
    if (!(bounds_.max_m.x - bounds_.min_m.x > 0.1 && bounds_.max_m.y - bounds_.min_m.y > 0.1)) {
      Add("room.walls", "enclose no area (the room needs walls spanning both x and y)");
      scene_ok_ = false;
      return;
    }
    for (int i = 0; i < s_.tables_size(); ++i) {
      const Table& t = s_.tables(i);
      if (!InsideRoom(ToVec(t.centre()), 0.0))
        Add(Index("tables", i) + ".centre", "is outside the room (" + RoomText() + ")");
      try {
        world::Scene probe;
        probe.AddTable(detail::TableSpecOf(t));
      } catch (const std::invalid_argument& e) {
        Add(Index("tables", i), std::string("is malformed: ") + e.what());
        scene_ok_ = false;
      }
    }
    for (int i = 0; i < s_.boxes_size(); ++i) {
      const Box& b = s_.boxes(i);
      if (!InsideRoom(ToVec(b.centre()), 0.0))
        Add(Index("boxes", i) + ".centre", "is outside the room (" + RoomText() + ")");
      if (!(b.z_max_m() > b.z_min_m()))
        Add(Index("boxes", i) + ".z_max_m", "must be above z_min_m");
    }
    if (!scene_ok_) return;
    try {
      scene_ = world::Scene(detail::SceneDescriptionOf(s_));
    } catch (const std::invalid_argument& e) {
      Add("room", std::string("cannot build the scene: ") + e.what());
      scene_ok_ = false;
    }
  }

  // The first static body a disc at p overlaps, counting only bodies taller than `above_m` (walls
  // always), or −1.
  int DiscHit(Vec2 p, double radius_m, double above_m, double height_m) const {
    for (const world::Primitive& q : scene_.primitives()) {
      if (q.shape == world::ShapeType::kCircle) continue;
      if (q.kind != world::BodyKind::kWall && (q.z_max_m <= above_m || q.z_min_m >= height_m)) continue;
      if (world::SignedDistance(p, q) < radius_m) return q.body_id;
    }
    return -1;
  }
  // The first body a leg swept by the disc meets (walls, and bodies taller than above_m).
  int LegHit(Vec2 a, Vec2 b, double radius_m, double above_m, double height_m) const {
    for (const world::Primitive& q : scene_.primitives()) {
      if (q.shape == world::ShapeType::kCircle) continue;
      if (q.kind != world::BodyKind::kWall && (q.z_max_m <= above_m || q.z_min_m >= height_m)) continue;
      if (world::SegmentPrimitiveDistance(a, b, q) < radius_m) return q.body_id;
    }
    return -1;
  }
  std::string HitText(int body_id, double step_over_m) const {
    std::string text = detail::BodyName(s_, body_id);
    const world::BodyKind kind = scene_.body_kind(body_id);
    if (kind != world::BodyKind::kWall) {
      double top = 0.0;
      for (const world::Primitive& q : scene_.BodyPrimitives(body_id)) top = std::max(top, q.z_max_m);
      text += ", " + Format(top) + " m tall; the person steps over at most " + Format(step_over_m) + " m";
    }
    return text;
  }

  void CheckPerson() {
    const Person& person = s_.person();
    const double r = person.radius_m();
    const double step = person.step_over_height_m();
    const double h = person.height_m();
    if (person.has_path()) {
      const Path& path = person.path();
      const int n = path.waypoints_size();
      for (int i = 0; i < n; ++i) {
        const Vec2 p = ToVec(path.waypoints(i));
        const std::string name = Index("person.path.waypoints", i);
        if (!InsideRoom(p, r)) {
          Add(name, "is outside the room (" + RoomText() + ")");
          continue;
        }
        const int hit = DiscHit(p, r, step, h);
        if (hit >= 0) Add(name, "the person (radius " + Format(r) + " m) stands in " + HitText(hit, step));
      }
      const int legs = path.loop() ? n : n - 1;
      for (int i = 0; i < legs; ++i) {
        const int j = (i + 1) % n;
        const int hit = LegHit(ToVec(path.waypoints(i)), ToVec(path.waypoints(j)), r, step, h);
        if (hit >= 0)
          Add("person.path.waypoints[" + std::to_string(i) + "→" + std::to_string(j) + "]",
              "the person's path passes through " + HitText(hit, step));
      }
    } else if (person.has_random_walk()) {
      const RandomWalk& walk = person.random_walk();
      const Vec2 start = ToVec(walk.start());
      bool start_ok = true;
      if (!InsideRoom(start, r)) {
        Add("person.random_walk.start", "is outside the room (" + RoomText() + ")");
        start_ok = false;
      } else if (const int hit = DiscHit(start, r, -1.0, h); hit >= 0) {
        Add("person.random_walk.start", "the person (radius " + Format(r) + " m) stands in " +
                                            detail::BodyName(s_, hit));
        start_ok = false;
      }
      const Vec2 lo = ToVec(walk.region().min()), hi = ToVec(walk.region().max());
      bool region_ok = true;
      if (!(hi.x > lo.x && hi.y > lo.y)) {
        Add("person.random_walk.region", "max must exceed min on both axes");
        region_ok = false;
      } else if (!InsideRoom(lo, 0.0) || !InsideRoom(hi, 0.0)) {
        Add("person.random_walk.region", "reaches outside the room (" + RoomText() + ")");
      }
      if (!(walk.max_step_m() > walk.min_step_m())) {
        Add("person.random_walk.max_step_m", "must exceed min_step_m (" + Format(walk.min_step_m()) + ")");
        region_ok = false;
      }
      if (start_ok && region_ok) {
        world::RandomWalkParams plan = RandomWalkParamsOf(person);
        world::RandomWalkPlanner planner(plan, DeriveSeed(s_.run().seed(), SeedStream::kPersonWalk));
        try {
          (void)planner.Next(scene_, start);
        } catch (const std::runtime_error&) {
          Add("person.random_walk", "no reachable waypoint from the start in the region (every "
                                    "candidate " + Format(walk.min_step_m()) + "–" +
                                        Format(walk.max_step_m()) +
                                        " m away is blocked by a wall, a tall table or lies in a table)");
        }
      }
    } else {
      Add("person", "needs a path or a random_walk");
    }
  }

 public:
  static world::RandomWalkParams RandomWalkParamsOf(const Person& person) {
    const RandomWalk& walk = person.random_walk();
    world::RandomWalkParams plan;
    plan.region_min_m = ToVec(walk.region().min());
    plan.region_max_m = ToVec(walk.region().max());
    plan.person_radius_m = person.radius_m();
    plan.margin_m = walk.margin_m();
    plan.step_over_height_m = person.step_over_height_m();
    plan.min_step_m = walk.min_step_m();
    plan.max_step_m = walk.max_step_m();
    for (const Point& v : walk.via_points()) plan.via_points_m.push_back(ToVec(v));
    return plan;
  }

 private:
  void CheckPassersBy() {
    for (int i = 0; i < s_.passers_by_size(); ++i) {
      const PasserBy& pb = s_.passers_by(i);
      const std::string base = Index("passers_by", i);
      const double r = pb.radius_m();
      std::vector<Vec2> points{ToVec(pb.start())};
      for (const Point& w : pb.waypoints()) points.push_back(ToVec(w));
      for (std::size_t k = 0; k < points.size(); ++k) {
        const std::string name = k == 0 ? base + ".start" : Index(base + ".waypoints", static_cast<int>(k - 1));
        if (!InsideRoom(points[k], r)) {
          Add(name, "is outside the room (" + RoomText() + ")");
          continue;
        }
        const int hit = DiscHit(points[k], r, -1.0, pb.height_m());
        if (hit >= 0) Add(name, "the passer-by (radius " + Format(r) + " m) stands in " + detail::BodyName(s_, hit));
      }
      const std::size_t legs = pb.loop() ? points.size() : points.size() - 1;
      for (std::size_t k = 0; k < legs; ++k) {
        const Vec2 a = points[k], b = points[(k + 1) % points.size()];
        for (const world::Primitive& q : scene_.primitives()) {
          if (q.kind != world::BodyKind::kWall) continue;
          if (world::SegmentPrimitiveDistance(a, b, q) < r) {
            Add(base, "walks through " + detail::BodyName(s_, q.body_id) + " on leg " +
                          std::to_string(k) + " (social force steers around tables, not through walls)");
            break;
          }
        }
      }
      const Pose2D person = detail::PersonStartPose(s_);
      if (Norm(points[0] - Vec2{person.x_m, person.y_m}) < r + s_.person().radius_m())
        Add(base + ".start", "overlaps the person's start");
    }
  }

  void CheckTeam() {
    const Team& team = s_.team();
    if (team.robots_size() > 0 && team.robots_size() != team.size()) {
      Add("team.robots", "lists " + std::to_string(team.robots_size()) + " starts for a team of size " +
                             std::to_string(team.size()) + " (list none to start on the formation slots)");
      return;
    }
    const std::vector<Pose2D> poses = detail::RobotStartPoses(s_);
    const Pose2D person = detail::PersonStartPose(s_);
    const Vec2 person_p{person.x_m, person.y_m};
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Vec2 c{poses[i].x_m, poses[i].y_m};
      const std::string name = team.robots_size() > 0
                                   ? Index("team.robots", static_cast<int>(i))
                                   : "team (robot " + std::to_string(i) + " on its " +
                                         Team::Formation_Name(team.formation()) + " slot at (" +
                                         Format(c.x) + ", " + Format(c.y) + "))";
      if (!InsideRoom(c, robot_radius_m_)) {
        Add(name, "starts outside the room (" + RoomText() + ")");
        continue;
      }
      world::BodyDisc disc{c, robot_radius_m_, 0.0, robot_height_m_, -1};
      const world::ClearanceResult hit =
          world::Clearance(scene_, disc,
                           world::MaskOf(world::BodyKind::kWall) | world::MaskOf(world::BodyKind::kTable) |
                               world::MaskOf(world::BodyKind::kBox));
      if (hit.collision)
        Add(name, "starts inside " + detail::BodyName(s_, hit.body_id) + " (overlap " +
                      Format(-hit.clearance_m) + " m)");
      for (std::size_t j = 0; j < i; ++j) {
        const double d = Norm(c - Vec2{poses[j].x_m, poses[j].y_m});
        if (d < 2.0 * robot_radius_m_)
          Add(name, "overlaps robot " + std::to_string(j) + " (centres " + Format(d) + " m apart, bodies need " +
                        Format(2.0 * robot_radius_m_) + " m)");
      }
      if (Norm(c - person_p) < robot_radius_m_ + s_.person().radius_m())
        Add(name, "overlaps the person's start");
      for (int p = 0; p < s_.passers_by_size(); ++p)
        if (Norm(c - ToVec(s_.passers_by(p).start())) < robot_radius_m_ + s_.passers_by(p).radius_m())
          Add(name, "overlaps the start of passers_by[" + std::to_string(p) + "]");
    }
  }

  void CheckSensorsAndRun() {
    try {
      world::ValidateKinectModel(KinectModelOf(s_));
    } catch (const std::invalid_argument& e) {
      Add("sensors.kinect", e.what());
    }
    if (s_.run().record_period_s() < s_.run().tick_s())
      Add("run.record_period_s", "must be at least run.tick_s (" + Format(s_.run().tick_s()) + ")");
  }

 public:
  static world::KinectModel KinectModelOf(const Scenario& s) {
    const Kinect& k = s.sensors().kinect();
    world::KinectModel model = k.resolution() == Kinect::QVGA ? world::KinectQvgaModel() : world::KinectModel{};
    if (k.has_min_range_m()) model.min_range_m = k.min_range_m();
    if (k.has_max_range_m()) model.max_range_m = k.max_range_m();
    if (k.has_noise_at_1m_m()) model.noise_at_1m_m = k.noise_at_1m_m();
    if (k.has_speckle_dropout_probability()) model.speckle_dropout_probability = k.speckle_dropout_probability();
    return model;
  }

 private:
  const Scenario& s_;
  std::string origin_;
  double robot_radius_m_;
  double robot_height_m_;
  std::vector<std::string> problems_;
  detail::Bounds bounds_;
  world::Scene scene_;
  bool scene_ok_ = true;
};

std::string ResolveRobotConfig(const Scenario& scenario, const std::string& base_dir) {
  const std::string& named = scenario.team().robot_config();
  if (named.empty()) return config::DefaultRobotConfigPath();
  const std::filesystem::path p(named);
  if (p.is_absolute() || base_dir.empty()) return p.string();
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

}  // namespace

namespace detail {
world::RandomWalkParams RandomWalkParamsOf(const Person& person) {
  return Validator::RandomWalkParamsOf(person);
}
world::KinectModel KinectModelOf(const Scenario& scenario) { return Validator::KinectModelOf(scenario); }
}  // namespace detail

std::vector<std::string> ValidateScenario(const Scenario& scenario, const std::string& origin,
                                          double robot_radius_m, double robot_height_m) {
  return Validator(scenario, origin, robot_radius_m, robot_height_m).Run();
}

LoadedScenario FromMessage(const Scenario& scenario, const std::string& origin,
                           const std::string& base_dir) {
  std::vector<std::string> problems = config::CheckFieldRules(scenario, origin);
  if (!problems.empty()) throw config::ConfigError(problems);
  LoadedScenario loaded;
  loaded.scenario = scenario;
  loaded.origin = origin;
  loaded.robot_config_path = ResolveRobotConfig(scenario, base_dir);
  try {
    loaded.robot_config = config::LoadRobotConfig(loaded.robot_config_path);
  } catch (const config::ConfigError& e) {
    std::vector<std::string> lines;
    for (const std::string& p : e.problems())
      lines.push_back(config::Problem(origin, "team.robot_config", p));
    throw config::ConfigError(lines);
  }
  problems = ValidateScenario(scenario, origin, loaded.robot_config.body().body_radius_m(),
                              loaded.robot_config.body().body_height_m());
  if (!problems.empty()) throw config::ConfigError(problems);
  return loaded;
}

LoadedScenario ParseScenario(const std::string& text, const std::string& origin,
                             const std::string& base_dir) {
  Scenario scenario;
  config::ParseText(text, origin, &scenario);
  return FromMessage(scenario, origin, base_dir);
}

LoadedScenario LoadScenario(const std::string& path) {
  Scenario scenario;
  config::ParseTextFile(path, &scenario);
  return FromMessage(scenario, path, std::filesystem::path(path).parent_path().string());
}

std::vector<std::string> BuiltInIds() { return {"a", "b", "c", "d", "e", "f", "g", "h"}; }

LoadedScenario BuiltIn(std::string_view id) {
  const std::vector<std::string> ids = BuiltInIds();
  if (std::find(ids.begin(), ids.end(), std::string(id)) == ids.end())
    throw std::invalid_argument("scenario::BuiltIn: unknown setup '" + std::string(id) +
                                "' (known: a … h)");
  const std::string name = std::string(id) + ".pbtxt";
  return ParseScenario(std::string(BuiltInText(name)), "built-in:" + name, PaperScenarioDir());
}

metrics::PassCriteria CriteriaOf(const Scenario& scenario) {
  metrics::PassCriteria c;
  const PassCriteria& p = scenario.criteria();
  if (p.has_max_robot_caused_collisions()) c.max_robot_caused_collisions = p.max_robot_caused_collisions();
  if (p.has_max_passer_by_contacts()) c.max_passer_by_contacts = p.max_passer_by_contacts();
  if (p.has_min_clearance_to_person_m()) c.min_clearance_to_person_m = p.min_clearance_to_person_m();
  if (p.has_min_clearance_to_obstacles_m()) c.min_clearance_to_obstacles_m = p.min_clearance_to_obstacles_m();
  if (p.has_max_mean_following_error_m()) c.max_mean_following_error_m = p.max_mean_following_error_m();
  if (p.has_max_following_error_m()) c.max_following_error_m = p.max_following_error_m();
  if (p.has_max_ripple_rms_m()) c.max_ripple_rms_m = p.max_ripple_rms_m();
  if (p.has_max_protective_stop_reaction_s())
    c.max_protective_stop_reaction_s = p.max_protective_stop_reaction_s();
  if (p.has_min_formation_health()) c.min_formation_health = p.min_formation_health();
  return c;
}

metrics::MetricsOptions MetricsOptionsOf(const Scenario& scenario) {
  metrics::MetricsOptions o;
  o.passer_by_allowed_distance_m = scenario.criteria().passer_by_allowed_distance_m();
  o.formation_threshold_m = scenario.criteria().formation_threshold_m();
  o.person_step_over_height_m = scenario.person().step_over_height_m();
  return o;
}

}  // namespace swarmcare::scenario
