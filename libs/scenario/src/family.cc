#include "swarmcare/scenario/family.h"

#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "internal.h"
#include "swarmcare/scenario/simulation_setup.h"
#include "swarmcare/world/geometry.h"
#include "swarmcare/world/pedestrians.h"

namespace swarmcare::scenario {

namespace {

using detail::ToVec;

constexpr int kLayoutAttempts = 200;
constexpr int kDrawsPerTable = 400;
constexpr int kDrawsPerPasserBy = 400;
constexpr double kPasserByMarginM = 0.1;

std::vector<std::string> CheckFamily(const ScenarioFamily& f, const std::string& origin) {
  std::vector<std::string> problems;
  auto add = [&](const std::string& path, const std::string& what) {
    problems.push_back(config::Problem(origin, path, what));
  };
  if (!f.base().person().has_random_walk())
    add("base.person.random_walk", "a family needs a random walk (it gives the walk's start, region and via points)");
  auto check_area = [&](const Area& a, const std::string& path) {
    if (!(a.max().x_m() > a.min().x_m() && a.max().y_m() > a.min().y_m()))
      add(path, "max must exceed min on both axes");
  };
  const TablePlacement& t = f.tables();
  for (int i = 0; i < t.regions_size(); ++i) check_area(t.regions(i), "tables.regions[" + std::to_string(i) + "]");
  for (int i = 0; i < t.keep_out_size(); ++i) check_area(t.keep_out(i), "tables.keep_out[" + std::to_string(i) + "]");
  if (f.has_tables() && t.dining_count() + t.low_count() > 0 && t.regions_size() == 0)
    add("tables.regions", "tables to place need at least one region");
  const PasserByPlacement& p = f.passers_by();
  if (p.crossing_count() > p.count()) add("passers_by.crossing_count", "exceeds passers_by.count");
  if (p.inattentive_count() > p.count()) add("passers_by.inattentive_count", "exceeds passers_by.count");
  if (p.min_speed_mps() > p.max_speed_mps()) add("passers_by.max_speed_mps", "is below min_speed_mps");
  if (p.has_region()) check_area(p.region(), "passers_by.region");
  return problems;
}

world::Primitive Rectangle(Vec2 centre, double length_m, double width_m, double yaw_rad) {
  world::Primitive p;
  p.kind = world::BodyKind::kTable;
  p.shape = world::ShapeType::kRectangle;
  p.a = centre;
  p.axis = {std::cos(yaw_rad), std::sin(yaw_rad)};
  p.half_length_m = 0.5 * length_m;
  p.half_width_m = 0.5 * width_m;
  return p;
}

// Distance between two rectangle footprints (0 if they touch or overlap).
double RectangleDistance(const world::Primitive& a, const world::Primitive& b) {
  Vec2 ca[4], cb[4];
  world::RectangleCorners(a, ca);
  world::RectangleCorners(b, cb);
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    d = std::min(d, world::SegmentPrimitiveDistance(ca[i], ca[(i + 1) % 4], b));
    d = std::min(d, world::SegmentPrimitiveDistance(cb[i], cb[(i + 1) % 4], a));
  }
  if (world::SignedDistance(a.a, b) < 0.0 || world::SignedDistance(b.a, a) < 0.0) d = 0.0;
  return d;
}

world::Primitive AreaRectangle(const Area& area) {
  const Vec2 lo = ToVec(area.min()), hi = ToVec(area.max());
  return Rectangle(0.5 * (lo + hi), hi.x - lo.x, hi.y - lo.y, 0.0);
}

Point MakePoint(Vec2 v) {
  Point p;
  p.set_x_m(v.x);
  p.set_y_m(v.y);
  return p;
}

class Drawer {
 public:
  Drawer(const LoadedFamily& family, std::uint64_t seed)
      : family_(family), seed_(seed),
        robot_radius_m_(family.base.robot_config.body().body_radius_m()),
        robot_height_m_(family.base.robot_config.body().body_height_m()) {}

  LoadedScenario Draw() {
    std::mt19937_64 table_rng(DeriveSeed(seed_, SeedStream::kFamilyTables));
    for (int attempt = 0; attempt < kLayoutAttempts; ++attempt) {
      Scenario s = family_.base.scenario;
      s.set_name(family_.family.name() + "-" + std::to_string(seed_));
      s.mutable_run()->set_seed(seed_);
      if (!PlaceTables(&s, &table_rng)) continue;
      const world::Scene scene(detail::SceneDescriptionOf(s));
      if (!PlanWalk(&s, scene, attempt)) continue;
      if (!PlacePassersBy(&s, scene, attempt)) continue;
      if (!ValidateScenario(s, "family", robot_radius_m_, robot_height_m_).empty()) continue;
      LoadedScenario out = family_.base;
      out.scenario = std::move(s);
      out.origin = family_.origin + "#seed=" + std::to_string(seed_);
      return out;
    }
    throw std::runtime_error(family_.origin + ": no valid layout found for seed " +
                             std::to_string(seed_) + " in " + std::to_string(kLayoutAttempts) +
                             " attempts");
  }

 private:
  bool PlaceTables(Scenario* s, std::mt19937_64* rng) {
    const TablePlacement& tp = family_.family.tables();
    const int total = tp.dining_count() + tp.low_count();
    if (total == 0) return true;
    std::vector<world::Primitive> placed;
    for (const Table& t : s->tables()) {
      const world::TableSpec spec = detail::TableSpecOf(t);
      placed.push_back(Rectangle(spec.centre_m, spec.length_m, spec.width_m, spec.yaw_rad));
    }
    std::vector<double> cumulative_area;
    double area_sum = 0.0;
    for (const Area& a : tp.regions()) {
      area_sum += (a.max().x_m() - a.min().x_m()) * (a.max().y_m() - a.min().y_m());
      cumulative_area.push_back(area_sum);
    }
    const Vec2 person = ToVec(s->person().random_walk().start());
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int k = 0; k < total; ++k) {
      const bool low = k >= tp.dining_count();
      bool ok = false;
      for (int draw = 0; draw < kDrawsPerTable && !ok; ++draw) {
        const double pick = unit(*rng) * area_sum;
        std::size_t region = 0;
        while (region + 1 < cumulative_area.size() && pick > cumulative_area[region]) ++region;
        const Area& a = tp.regions(static_cast<int>(region));
        const Vec2 centre{a.min().x_m() + unit(*rng) * (a.max().x_m() - a.min().x_m()),
                          a.min().y_m() + unit(*rng) * (a.max().y_m() - a.min().y_m())};
        const bool turned = tp.random_quarter_turn() && unit(*rng) < 0.5;
        const double yaw = turned ? 90.0 * detail::kDegToRad : 0.0;
        const world::Primitive rect = Rectangle(centre, 1.2, 0.6, yaw);
        ok = true;
        for (const Wall& w : s->room().walls())
          if (world::SegmentPrimitiveDistance(ToVec(w.a()), ToVec(w.b()), rect) < tp.min_gap_to_walls_m()) ok = false;
        for (const world::Primitive& other : placed)
          if (ok && RectangleDistance(rect, other) < tp.min_gap_between_m()) ok = false;
        for (const Area& keep : tp.keep_out())
          if (ok && RectangleDistance(rect, AreaRectangle(keep)) <= 0.0) ok = false;
        if (ok && world::SignedDistance(person, rect) - s->person().radius_m() < tp.min_gap_to_start_m())
          ok = false;
        if (!ok) continue;
        placed.push_back(rect);
        Table* table = s->add_tables();
        table->set_kind(low ? Table::LOW : Table::DINING);
        *table->mutable_centre() = MakePoint(centre);
        table->set_yaw_deg(turned ? 90.0 : 0.0);
      }
      if (!ok) return false;
    }
    return true;
  }

  // The random walk written out as a path long enough for the run. The first leg fixes where the
  // robots start (behind the person, along it), so it is redrawn until their starts keep the gap
  // to the tables, before the rest of the walk is planned.
  bool PlanWalk(Scenario* s, const world::Scene& scene, int attempt) {
    constexpr int kFirstLegTries = 16;
    const Person& person = s->person();
    const RandomWalk walk = person.random_walk();
    const Vec2 start = ToVec(walk.start());
    const double needed_m = 1.3 * person.speed_mps() * s->run().duration_s() + 5.0;
    for (int first_leg = 0; first_leg < kFirstLegTries; ++first_leg) {
      world::RandomWalkPlanner planner(
          detail::RandomWalkParamsOf(person),
          DeriveSeed(seed_, SeedStream::kFamilyWalk, attempt * kFirstLegTries + first_leg));
      if (!planner.IsPositionClear(scene, start)) return false;
      try {
        Path path;
        *path.add_waypoints() = MakePoint(start);
        walk_ = {start};
        Vec2 from = start;
        double length = 0.0;
        while (length < needed_m) {
          const Vec2 next = planner.Next(scene, from);
          length += Norm(next - from);
          *path.add_waypoints() = MakePoint(next);
          walk_.push_back(next);
          from = next;
          if (walk_.size() == 2) {
            Scenario probe = *s;
            *probe.mutable_person()->mutable_path() = path;
            if (!TablesClearOfRobotStarts(probe)) break;
          }
        }
        if (length < needed_m) continue;
        *s->mutable_person()->mutable_path() = path;  // replaces the random walk (oneof)
        return true;
      } catch (const std::runtime_error&) {
        return false;
      }
    }
    return false;
  }

  bool TablesClearOfRobotStarts(const Scenario& s) {
    const double gap = family_.family.tables().min_gap_to_start_m();
    robot_starts_.clear();
    for (const Pose2D& pose : detail::RobotStartPoses(s)) robot_starts_.push_back({pose.x_m, pose.y_m});
    for (const Table& t : s.tables()) {
      const world::TableSpec spec = detail::TableSpecOf(t);
      const world::Primitive rect = Rectangle(spec.centre_m, spec.length_m, spec.width_m, spec.yaw_rad);
      for (const Vec2& c : robot_starts_)
        if (world::SignedDistance(c, rect) - robot_radius_m_ < gap) return false;
    }
    return true;
  }

  bool FarFromStarts(Vec2 p, double min_distance_m) const {
    if (Norm(p - walk_.front()) < min_distance_m) return false;
    for (const Vec2& c : robot_starts_)
      if (Norm(p - c) < min_distance_m) return false;
    return true;
  }

  bool PlacePassersBy(Scenario* s, const world::Scene& scene, int attempt) {
    const PasserByPlacement& pp = family_.family.passers_by();
    if (pp.count() == 0) return true;
    std::mt19937_64 rng(DeriveSeed(seed_, SeedStream::kFamilyPassersBy, attempt));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const detail::Bounds room = detail::RoomBounds(*s);
    const Area region = pp.has_region() ? pp.region() : s->person().random_walk().region();
    world::RandomWalkParams check;
    check.person_radius_m = 0.25;
    check.margin_m = kPasserByMarginM;
    check.step_over_height_m = s->person().step_over_height_m();
    const world::RandomWalkPlanner checker(check, 0);
    auto inside = [&](Vec2 p) {
      const double r = check.person_radius_m + kPasserByMarginM;
      return p.x - r >= room.min_m.x && p.x + r <= room.max_m.x && p.y - r >= room.min_m.y &&
             p.y + r <= room.max_m.y;
    };
    auto standable = [&](Vec2 p) { return inside(p) && checker.IsPositionClear(scene, p); };
    const int legs = static_cast<int>(walk_.size()) - 1;
    for (int i = 0; i < pp.count(); ++i) {
      PasserBy pb;
      pb.set_name("passer-by " + std::to_string(i));
      pb.set_speed_mps(pp.min_speed_mps() + unit(rng) * (pp.max_speed_mps() - pp.min_speed_mps()));
      pb.set_inattentive(i < pp.inattentive_count());
      pb.set_loop(true);
      bool ok = false;
      for (int draw = 0; draw < kDrawsPerPasserBy && !ok; ++draw) {
        if (i < pp.crossing_count()) {
          // Pace across one of the walk's first legs, through a point 30–70 % along it.
          const int leg = static_cast<int>(unit(rng) * std::min(legs, 4));
          const Vec2 a = walk_[static_cast<std::size_t>(leg)], b = walk_[static_cast<std::size_t>(leg) + 1];
          const Vec2 crossing = a + (0.3 + 0.4 * unit(rng)) * (b - a);
          const Vec2 along = (1.0 / Norm(b - a)) * (b - a);
          const Vec2 normal{-along.y, along.x};
          const double half = 1.2 + 1.3 * unit(rng);
          const Vec2 p0 = crossing + half * normal, p1 = crossing - half * normal;
          ok = standable(p0) && standable(p1) && checker.IsSegmentClear(scene, p0, p1) &&
               FarFromStarts(p0, pp.min_start_distance_m());
          if (!ok) continue;
          *pb.mutable_start() = MakePoint(p0);
          *pb.add_waypoints() = MakePoint(p1);
          *pb.add_waypoints() = MakePoint(p0);
        } else {
          auto draw_point = [&] {
            return Vec2{region.min().x_m() + unit(rng) * (region.max().x_m() - region.min().x_m()),
                        region.min().y_m() + unit(rng) * (region.max().y_m() - region.min().y_m())};
          };
          std::vector<Vec2> points{draw_point()};
          if (!standable(points[0]) || !FarFromStarts(points[0], pp.min_start_distance_m())) continue;
          for (int w = 0; w < pp.waypoint_count(); ++w) points.push_back(draw_point());
          ok = true;
          for (std::size_t k = 0; k < points.size() && ok; ++k) {
            const Vec2 next = points[(k + 1) % points.size()];
            ok = standable(points[k]) && Norm(next - points[k]) > 1.0 &&
                 checker.IsSegmentClear(scene, points[k], next);
          }
          if (!ok) continue;
          *pb.mutable_start() = MakePoint(points[0]);
          for (std::size_t k = 1; k < points.size(); ++k) *pb.add_waypoints() = MakePoint(points[k]);
        }
      }
      if (!ok) return false;
      *s->add_passers_by() = pb;
    }
    return true;
  }

  const LoadedFamily& family_;
  std::uint64_t seed_;
  double robot_radius_m_;
  double robot_height_m_;
  std::vector<Vec2> walk_;
  std::vector<Vec2> robot_starts_;
};

}  // namespace

LoadedFamily ParseFamily(const std::string& text, const std::string& origin, const std::string& base_dir) {
  LoadedFamily out;
  config::ParseText(text, origin, &out.family);
  std::vector<std::string> problems = config::CheckFieldRules(out.family, origin);
  if (problems.empty()) problems = CheckFamily(out.family, origin);
  if (!problems.empty()) throw config::ConfigError(problems);
  out.origin = origin;
  out.base_dir = base_dir;
  out.base = FromMessage(out.family.base(), origin + ": base", base_dir);
  return out;
}

LoadedFamily LoadFamily(const std::string& path) {
  LoadedFamily out;
  config::ParseTextFile(path, &out.family);
  std::vector<std::string> problems = config::CheckFieldRules(out.family, path);
  if (problems.empty()) problems = CheckFamily(out.family, path);
  if (!problems.empty()) throw config::ConfigError(problems);
  out.origin = path;
  out.base_dir = std::filesystem::path(path).parent_path().string();
  out.base = FromMessage(out.family.base(), path + ": base", out.base_dir);
  return out;
}

LoadedFamily BuiltInFamily(std::string_view id) {
  if (id != "f" && id != "g" && id != "h")
    throw std::invalid_argument("scenario::BuiltInFamily: setups f, g, h have families, not '" +
                                std::string(id) + "'");
  const std::string name = std::string(id) + "_family.pbtxt";
  return ParseFamily(std::string(BuiltInText(name)), "built-in:" + name, PaperScenarioDir());
}

LoadedScenario Instantiate(const LoadedFamily& family, std::uint64_t seed) {
  return Drawer(family, seed).Draw();
}

}  // namespace swarmcare::scenario
