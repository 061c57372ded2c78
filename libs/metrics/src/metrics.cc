#include "swarmcare/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include "swarmcare/world/geometry.h"

namespace swarmcare::metrics {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The trail of a target is extended this far backwards along its initial heading.
constexpr double kTrailBackExtensionM = 100.0;

Vec2 PositionOf(const Pose2D& pose) { return {pose.x_m, pose.y_m}; }
Vec2 HeadingOf(const Pose2D& pose) { return {std::cos(pose.heading_rad), std::sin(pose.heading_rad)}; }

void CheckRecording(const Recording& recording) {
  const RecordingInfo& info = recording.info;
  if (recording.samples.empty()) throw std::invalid_argument("metrics: empty recording");
  if (info.passer_by_radius_m.size() != static_cast<std::size_t>(info.passer_by_count) ||
      info.passer_by_inattentive.size() != static_cast<std::size_t>(info.passer_by_count))
    throw std::invalid_argument("metrics: passer-by radius/inattentive lists do not match the count");
  double previous = -kInf;
  for (const Sample& s : recording.samples) {
    if (!(s.time_s > previous)) throw std::invalid_argument("metrics: sample times not increasing");
    previous = s.time_s;
    if (s.robots.size() != static_cast<std::size_t>(info.robot_count) ||
        s.passers_by.size() != static_cast<std::size_t>(info.passer_by_count))
      throw std::invalid_argument("metrics: a sample's robot or passer-by count differs from the info");
    for (const RobotSample& r : s.robots)
      if (static_cast<int>(r.mode) >= kRobotModeCount)
        throw std::invalid_argument("metrics: unknown robot mode " + std::to_string(static_cast<int>(r.mode)));
      else if (static_cast<int>(r.stop_cause) >= kStopCauseCount)
        throw std::invalid_argument("metrics: unknown stop cause " + std::to_string(static_cast<int>(r.stop_cause)));
  }
}

std::vector<double> TimeWeights(const std::vector<Sample>& samples) {
  const std::size_t n = samples.size();
  std::vector<double> w(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) w[k] = samples[k + 1].time_s - samples[k].time_s;
  if (n >= 2) w[n - 1] = w[n - 2];
  return w;
}

bool HeightsOverlap(double a0, double a1, double b0, double b1) { return a0 < b1 && b0 < a1; }

ContactKind ContactOf(world::BodyKind kind) {
  switch (kind) {
    case world::BodyKind::kWall: return ContactKind::kWall;
    case world::BodyKind::kTable: return ContactKind::kTable;
    default: return ContactKind::kBox;
  }
}

bool IsStatic(world::BodyKind kind) {
  return kind == world::BodyKind::kWall || kind == world::BodyKind::kTable ||
         kind == world::BodyKind::kBox;
}

// One overlap at one sample.
struct Contact {
  ContactKind what;
  int index;
  double penetration_m;
  Vec2 direction;            // from the robot's centre towards the contact (unit)
  Vec2 other_velocity_mps;   // of the other body (zero for obstacles)
  bool other_is_passer_by;
};

Vec2 Unit(Vec2 v) {
  const double n = Norm(v);
  return n > 0.0 ? (1.0 / n) * v : Vec2{0.0, 0.0};
}

// A growing polyline (a target's trail) with a uniform grid over its segments, so the distance
// from a point to the whole trail costs about the segments near the point instead of all of them
// (a 120 s trail at 100 Hz has 12 000). Exact: rings of cells are searched outwards until the
// ring's distance exceeds the best distance found. The first segment (the 100 m backward
// extension) is always checked directly instead of being put into ~400 cells.
class TrailIndex {
 public:
  static constexpr double kCellM = 0.5;

  void Add(Vec2 p) {
    points_.push_back(p);
    if (points_.size() < 2) return;
    const int segment = static_cast<int>(points_.size()) - 2;
    if (segment == 0) return;  // the backward extension
    const Vec2 a = points_[points_.size() - 2], b = p;
    const int x0 = Cell(std::min(a.x, b.x)), x1 = Cell(std::max(a.x, b.x));
    const int y0 = Cell(std::min(a.y, b.y)), y1 = Cell(std::max(a.y, b.y));
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y) cells_[Key(x, y)].push_back(segment);
    min_cell_x_ = std::min(min_cell_x_, x0);
    max_cell_x_ = std::max(max_cell_x_, x1);
    min_cell_y_ = std::min(min_cell_y_, y0);
    max_cell_y_ = std::max(max_cell_y_, y1);
  }

  double Distance(Vec2 q) const {
    if (points_.empty()) return kInf;
    if (points_.size() == 1) return Norm(q - points_[0]);
    double best_sq = SegmentDistanceSquared(q, 0);
    if (cells_.empty()) return std::sqrt(best_sq);
    const int cx = Cell(q.x), cy = Cell(q.y);
    // Rings beyond the indexed area hold nothing; stop there at the latest.
    const int max_ring = std::max({std::abs(cx - min_cell_x_), std::abs(cx - max_cell_x_),
                                   std::abs(cy - min_cell_y_), std::abs(cy - max_cell_y_)});
    for (int ring = 0; ring <= max_ring; ++ring) {
      // Every point of a cell on ring r is at least (r − 1)·cell away from q (q lies in ring 0).
      const double ring_gap = (ring - 1) * kCellM;
      if (ring_gap > 0.0 && ring_gap * ring_gap > best_sq) break;
      for (int x = cx - ring; x <= cx + ring; ++x) {
        const bool edge_column = x == cx - ring || x == cx + ring;
        for (int y = cy - ring; y <= cy + ring; y += edge_column ? 1 : 2 * ring) {
          if (CellDistanceSquared(q, x, y) < best_sq) {
            const auto it = cells_.find(Key(x, y));
            if (it != cells_.end())
              for (int segment : it->second) best_sq = std::min(best_sq, SegmentDistanceSquared(q, segment));
          }
          if (ring == 0) break;
        }
      }
    }
    return std::sqrt(best_sq);
  }

 private:
  // Squared distance from q to segment i (points i, i + 1); no hypot in the inner loop.
  double SegmentDistanceSquared(Vec2 q, int i) const {
    const Vec2 a = points_[static_cast<std::size_t>(i)], b = points_[static_cast<std::size_t>(i) + 1];
    const Vec2 ab = b - a, aq = q - a;
    const double length_sq = Dot(ab, ab);
    const double u = length_sq > 0.0 ? std::clamp(Dot(aq, ab) / length_sq, 0.0, 1.0) : 0.0;
    const Vec2 d = aq - u * ab;
    return Dot(d, d);
  }
  // Squared distance from q to the square of cell (x, y).
  static double CellDistanceSquared(Vec2 q, int x, int y) {
    const double dx = std::max({x * kCellM - q.x, 0.0, q.x - (x + 1) * kCellM});
    const double dy = std::max({y * kCellM - q.y, 0.0, q.y - (y + 1) * kCellM});
    return dx * dx + dy * dy;
  }
  static int Cell(double v) { return static_cast<int>(std::floor(v / kCellM)); }
  static std::int64_t Key(int x, int y) {
    return (static_cast<std::int64_t>(x) << 32) ^ static_cast<std::int64_t>(static_cast<std::uint32_t>(y));
  }
  std::vector<Vec2> points_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
  int min_cell_x_ = std::numeric_limits<int>::max(), max_cell_x_ = std::numeric_limits<int>::min();
  int min_cell_y_ = std::numeric_limits<int>::max(), max_cell_y_ = std::numeric_limits<int>::min();
};

}  // namespace

const char* RobotModeName(RobotMode mode) {
  switch (mode) {
    case RobotMode::kStarting: return "starting";
    case RobotMode::kFollowing: return "following";
    case RobotMode::kAvoiding: return "avoiding";
    case RobotMode::kStopped: return "stopped";
    case RobotMode::kProtectiveStop: return "protective_stop";
  }
  return "unknown";
}

const char* StopCauseName(StopCause cause) {
  switch (cause) {
    case StopCause::kNone: return "none";
    case StopCause::kRehabilitee: return "rehabilitee";
    case StopCause::kSideBeam: return "side_beam";
    case StopCause::kFrontSector: return "front_sector";
    case StopCause::kKinectSector: return "kinect_sector";
  }
  return "unknown";
}

const char* RobotRoleName(RobotRole role) {
  switch (role) {
    case RobotRole::kUnassigned: return "unassigned";
    case RobotRole::kLeader: return "leader";
    case RobotRole::kFollower: return "follower";
  }
  return "unknown";
}

const char* ContactKindName(ContactKind kind) {
  switch (kind) {
    case ContactKind::kWall: return "wall";
    case ContactKind::kTable: return "table";
    case ContactKind::kBox: return "box";
    case ContactKind::kPerson: return "person";
    case ContactKind::kPasserBy: return "passer_by";
    case ContactKind::kRobot: return "robot";
  }
  return "unknown";
}

const char* CollisionCauseName(CollisionCause cause) {
  switch (cause) {
    case CollisionCause::kRobotMovedTowards: return "robot_moved_towards";
    case CollisionCause::kPasserByWalkedIntoStoppedRobot: return "passer_by_walked_into_stopped_robot";
    case CollisionCause::kOther: return "other";
  }
  return "unknown";
}

double PointPolylineDistance(Vec2 point, const std::vector<Vec2>& polyline) {
  if (polyline.empty()) return kInf;
  if (polyline.size() == 1) return Norm(point - polyline[0]);
  double best = kInf;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i)
    best = std::min(best, world::PointSegmentDistance(point, polyline[i], polyline[i + 1]));
  return best;
}

RunMetrics ComputeMetrics(const Recording& recording, const world::Scene& static_scene,
                          const MetricsOptions& options) {
  CheckRecording(recording);
  const RecordingInfo& info = recording.info;
  const std::vector<Sample>& samples = recording.samples;
  const std::size_t n = samples.size();
  const int robot_count = info.robot_count;
  const std::vector<double> weight = TimeWeights(samples);
  const double r_robot = info.robot_radius_m;

  RunMetrics out;
  out.name = info.name;
  out.sample_count = static_cast<int>(n);
  out.duration_s = samples.back().time_s - samples.front().time_s;
  out.robots.assign(static_cast<std::size_t>(robot_count), RobotMetrics{});

  TimeSeries& series = out.series;
  if (options.keep_time_series) {
    series.time_s.reserve(n);
    for (const Sample& s : samples) series.time_s.push_back(s.time_s);
    const auto per_robot = std::vector<std::vector<double>>(static_cast<std::size_t>(robot_count),
                                                            std::vector<double>(n, kNaN));
    series.following_error_m = per_robot;
    series.clearance_obstacles_m = per_robot;
    series.clearance_people_m = per_robot;
    series.lateral_deviation_m = per_robot;
    series.formation_healthy.assign(n, false);
  }

  // Static primitives that a robot body can touch.
  std::vector<const world::Primitive*> obstacles;
  for (const world::Primitive& p : static_scene.primitives())
    if (IsStatic(p.kind) && HeightsOverlap(0.0, info.robot_height_m, p.z_min_m, p.z_max_m))
      obstacles.push_back(&p);

  // Trails of the person and of each robot, for the ripple.
  TrailIndex person_trail;
  std::vector<TrailIndex> robot_trail(static_cast<std::size_t>(robot_count));
  {
    const Pose2D& p0 = samples.front().person;
    person_trail.Add(PositionOf(p0) - kTrailBackExtensionM * HeadingOf(p0));
    for (int r = 0; r < robot_count; ++r) {
      const Pose2D& q0 = samples.front().robots[static_cast<std::size_t>(r)].pose;
      robot_trail[static_cast<std::size_t>(r)].Add(PositionOf(q0) -
                                                         kTrailBackExtensionM * HeadingOf(q0));
    }
  }

  std::vector<double> following_sum(static_cast<std::size_t>(robot_count), 0.0);
  std::vector<double> following_time(static_cast<std::size_t>(robot_count), 0.0);
  // The error integral per robot by mode and by stop cause; divided by following_time at the end.
  std::vector<std::array<double, kRobotModeCount>> error_by_mode(static_cast<std::size_t>(robot_count));
  std::vector<std::array<double, kStopCauseCount>> error_by_cause(static_cast<std::size_t>(robot_count));
  std::vector<double> ripple_sq(static_cast<std::size_t>(robot_count), 0.0);
  std::vector<int> ripple_count(static_cast<std::size_t>(robot_count), 0);
  for (RobotMetrics& m : out.robots) {
    m.min_clearance_obstacles_m = kInf;
    m.min_clearance_person_m = kInf;
    m.min_clearance_passers_by_m = kInf;
    m.min_clearance_robots_m = kInf;
  }

  // Open collision events keyed by (robot, what, index) → index into out.collisions, with the
  // sample index at which they were last seen.
  std::map<std::tuple<int, int, int>, std::pair<std::size_t, std::size_t>> open_events;
  double healthy_time = 0.0, total_time = 0.0;
  bool in_unhealthy = false;

  for (std::size_t k = 0; k < n; ++k) {
    const Sample& s = samples[k];
    const Vec2 person = PositionOf(s.person);
    person_trail.Add(person);
    for (int r = 0; r < robot_count; ++r)
      robot_trail[static_cast<std::size_t>(r)].Add(
          PositionOf(s.robots[static_cast<std::size_t>(r)].pose));

    bool healthy = robot_count > 0;
    for (int r = 0; r < robot_count; ++r) {
      const std::size_t ri = static_cast<std::size_t>(r);
      const RobotSample& robot = s.robots[ri];
      RobotMetrics& m = out.robots[ri];
      const Vec2 c = PositionOf(robot.pose);
      const Vec2 v = robot.speed_mps * HeadingOf(robot.pose);

      m.time_in_mode_s[static_cast<std::size_t>(robot.mode)] += weight[k];
      if (robot.mode == RobotMode::kStopped)
        m.time_stopped_by_cause_s[static_cast<std::size_t>(robot.stop_cause)] += weight[k];
      if (robot.target_lost) m.target_lost_s += weight[k];

      // Following error.
      if (robot.has_slot) {
        const double e = Norm(c - robot.slot_m);
        following_sum[ri] += e * weight[k];
        following_time[ri] += weight[k];
        error_by_mode[ri][static_cast<std::size_t>(robot.mode)] += e * weight[k];
        if (robot.mode == RobotMode::kStopped)
          error_by_cause[ri][static_cast<std::size_t>(robot.stop_cause)] += e * weight[k];
        m.max_following_error_m = std::max(m.max_following_error_m, e);
        if (e > options.formation_threshold_m) healthy = false;
        if (options.keep_time_series) series.following_error_m[ri][k] = e;
      } else {
        healthy = false;
      }

      // Ripple: lateral deviation from the target's trail.
      const TrailIndex* trail = nullptr;
      if (robot.target == kTargetPerson) trail = &person_trail;
      else if (robot.target >= 0 && robot.target < robot_count && robot.target != r)
        trail = &robot_trail[static_cast<std::size_t>(robot.target)];
      if (trail != nullptr) {
        const double lateral = trail->Distance(c);
        ripple_sq[ri] += lateral * lateral;
        ++ripple_count[ri];
        m.max_lateral_deviation_m = std::max(m.max_lateral_deviation_m, lateral);
        if (options.keep_time_series) series.lateral_deviation_m[ri][k] = lateral;
      }

      // Contacts at this sample.
      std::vector<Contact> contacts;
      // Obstacles: per body, the deepest of its primitives.
      std::map<int, Contact> by_body;
      double min_obstacle = kInf;
      for (const world::Primitive* p : obstacles) {
        Vec2 closest;
        const double d = world::SignedDistance(c, *p, &closest) - r_robot;
        min_obstacle = std::min(min_obstacle, d);
        if (d < 0.0) {
          Contact contact{ContactOf(p->kind), p->body_id, -d, Unit(closest - c), {}, false};
          // A centre inside a rectangle: the contact lies opposite to the closest boundary point.
          if (world::SignedDistance(c, *p) < 0.0) contact.direction = -1.0 * contact.direction;
          auto it = by_body.find(p->body_id);
          if (it == by_body.end() || it->second.penetration_m < contact.penetration_m)
            by_body[p->body_id] = contact;
        }
      }
      for (const auto& [id, contact] : by_body) contacts.push_back(contact);
      m.min_clearance_obstacles_m = std::min(m.min_clearance_obstacles_m, min_obstacle);

      // The rehabilitee.
      const double person_clearance = Norm(person - c) - r_robot - info.person_radius_m;
      m.min_clearance_person_m = std::min(m.min_clearance_person_m, person_clearance);
      double min_people = person_clearance;
      if (person_clearance < 0.0)
        contacts.push_back({ContactKind::kPerson, -1, -person_clearance, Unit(person - c),
                            s.person_velocity_mps, false});
      // Passers-by.
      for (int p = 0; p < info.passer_by_count; ++p) {
        const PasserBySample& pb = s.passers_by[static_cast<std::size_t>(p)];
        const double d = Norm(pb.position_m - c) - r_robot -
                         info.passer_by_radius_m[static_cast<std::size_t>(p)];
        m.min_clearance_passers_by_m = std::min(m.min_clearance_passers_by_m, d);
        min_people = std::min(min_people, d);
        if (d < 0.0)
          contacts.push_back({ContactKind::kPasserBy, p, -d, Unit(pb.position_m - c),
                              pb.velocity_mps, true});
      }
      // Other robots.
      for (int o = 0; o < robot_count; ++o) {
        if (o == r) continue;
        const RobotSample& other = s.robots[static_cast<std::size_t>(o)];
        const Vec2 oc = PositionOf(other.pose);
        const double d = Norm(oc - c) - 2.0 * r_robot;
        m.min_clearance_robots_m = std::min(m.min_clearance_robots_m, d);
        if (d < 0.0)
          contacts.push_back({ContactKind::kRobot, o, -d, Unit(oc - c),
                              other.speed_mps * HeadingOf(other.pose), false});
      }
      if (options.keep_time_series) {
        series.clearance_obstacles_m[ri][k] = min_obstacle;
        series.clearance_people_m[ri][k] = min_people;
      }

      // Open or extend collision events.
      for (const Contact& contact : contacts) {
        const auto key = std::make_tuple(r, static_cast<int>(contact.what), contact.index);
        auto it = open_events.find(key);
        if (it != open_events.end() && it->second.second + 1 == k) {
          CollisionEvent& e = out.collisions[it->second.first];
          e.duration_s += weight[k];
          e.max_penetration_m = std::max(e.max_penetration_m, contact.penetration_m);
          it->second.second = k;
          continue;
        }
        CollisionEvent e;
        e.robot = r;
        e.start_time_s = s.time_s;
        e.duration_s = weight[k];
        e.what = contact.what;
        e.what_index = contact.index;
        e.max_penetration_m = contact.penetration_m;
        // Cause: judged at this sample and the one before.
        bool moved_towards = Dot(v, contact.direction) > options.moving_towards_speed_mps;
        bool stopped = std::abs(robot.speed_mps) <= options.stop_speed_mps;
        if (k > 0) {
          const RobotSample& before = samples[k - 1].robots[ri];
          const Vec2 v_before = before.speed_mps * HeadingOf(before.pose);
          moved_towards = moved_towards ||
                          Dot(v_before, contact.direction) > options.moving_towards_speed_mps;
          stopped = stopped && std::abs(before.speed_mps) <= options.stop_speed_mps;
        }
        const bool passer_moved_in =
            contact.other_is_passer_by &&
            Dot(contact.other_velocity_mps, -1.0 * contact.direction) > options.moving_towards_speed_mps;
        if (moved_towards) e.cause = CollisionCause::kRobotMovedTowards;
        else if (stopped && passer_moved_in) e.cause = CollisionCause::kPasserByWalkedIntoStoppedRobot;
        else e.cause = CollisionCause::kOther;
        open_events[key] = {out.collisions.size(), k};
        out.collisions.push_back(e);
      }
    }

    total_time += weight[k];
    if (healthy) healthy_time += weight[k];
    if (options.keep_time_series) series.formation_healthy[k] = healthy;
    if (!healthy && !in_unhealthy) {
      out.team.unhealthy_intervals.push_back({s.time_s, s.time_s});
      in_unhealthy = true;
    } else if (healthy) {
      in_unhealthy = false;
    }
    if (in_unhealthy) out.team.unhealthy_intervals.back().end_time_s = s.time_s + weight[k];
  }
  out.team.formation_health = total_time > 0.0 ? healthy_time / total_time : 0.0;

  // The rehabilitee's clearance to what she cannot walk through (a check of the simulated walk).
  std::vector<const world::Primitive*> her_obstacles;
  for (const world::Primitive& p : static_scene.primitives())
    if (IsStatic(p.kind) && world::PersonCannotStepOver(p, options.person_step_over_height_m))
      her_obstacles.push_back(&p);
  for (std::size_t k = 0; k < n && !her_obstacles.empty(); ++k) {
    const Vec2 her = PositionOf(samples[k].person);
    double clearance = kInf;
    for (const world::Primitive* p : her_obstacles)
      clearance = std::min(clearance, world::SignedDistance(her, *p) - info.person_radius_m);
    out.person_min_clearance_static_m = std::min(out.person_min_clearance_static_m, clearance);
    if (clearance < 0.0) out.person_inside_static_s += weight[k];
  }

  // The rehabilitee's standstill.
  double spell_s = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (Norm(samples[k].person_velocity_mps) <= options.stop_speed_mps) {
      spell_s += weight[k];
      out.person_standstill_s += weight[k];
      out.person_longest_standstill_s = std::max(out.person_longest_standstill_s, spell_s);
    } else {
      spell_s = 0.0;
    }
  }

  for (int r = 0; r < robot_count; ++r) {
    const std::size_t ri = static_cast<std::size_t>(r);
    RobotMetrics& m = out.robots[ri];
    m.mean_following_error_m = following_time[ri] > 0.0 ? following_sum[ri] / following_time[ri] : 0.0;
    if (following_time[ri] > 0.0) {
      for (std::size_t i = 0; i < m.following_error_by_mode_m.size(); ++i)
        m.following_error_by_mode_m[i] = error_by_mode[ri][i] / following_time[ri];
      for (std::size_t i = 0; i < m.following_error_stopped_by_cause_m.size(); ++i)
        m.following_error_stopped_by_cause_m[i] = error_by_cause[ri][i] / following_time[ri];
    }
    m.ripple_rms_m = ripple_count[ri] > 0 ? std::sqrt(ripple_sq[ri] / ripple_count[ri]) : 0.0;
  }
  for (const CollisionEvent& e : out.collisions) {
    RobotMetrics& m = out.robots[static_cast<std::size_t>(e.robot)];
    if (e.cause == CollisionCause::kRobotMovedTowards) ++m.robot_caused_collisions;
    else if (e.cause == CollisionCause::kPasserByWalkedIntoStoppedRobot) ++m.passer_by_contacts;
    else ++m.other_contacts;
  }

  // Protective stops, per robot and passer-by.
  for (int r = 0; r < robot_count; ++r) {
    for (int p = 0; p < info.passer_by_count; ++p) {
      const double reach = r_robot + info.passer_by_radius_m[static_cast<std::size_t>(p)] +
                           options.passer_by_allowed_distance_m;
      std::size_t k = 0;
      while (k < n) {
        auto inside = [&](std::size_t j) {
          const Sample& s = samples[j];
          return Norm(s.passers_by[static_cast<std::size_t>(p)].position_m -
                      PositionOf(s.robots[static_cast<std::size_t>(r)].pose)) < reach;
        };
        if (!inside(k)) {
          ++k;
          continue;
        }
        ProtectiveStopEvent e;
        e.robot = r;
        e.passer_by = p;
        e.enter_time_s = samples[k].time_s;
        std::size_t j = k;
        for (; j < n && inside(j); ++j) {
          const double speed = samples[j].robots[static_cast<std::size_t>(r)].speed_mps;
          if (!e.stopped && std::abs(speed) <= options.stop_speed_mps) {
            e.stopped = true;
            e.reaction_time_s = samples[j].time_s - e.enter_time_s;
          }
        }
        e.left = j < n;
        e.inside_duration_s = (j < n ? samples[j].time_s : samples.back().time_s + weight.back()) -
                              e.enter_time_s;
        out.protective_stops.push_back(e);
        k = j;
      }
    }
  }
  std::stable_sort(out.protective_stops.begin(), out.protective_stops.end(),
                   [](const ProtectiveStopEvent& a, const ProtectiveStopEvent& b) {
                     return a.enter_time_s < b.enter_time_s;
                   });
  return out;
}

int RunMetrics::RobotCausedCollisions() const {
  int total = 0;
  for (const RobotMetrics& m : robots) total += m.robot_caused_collisions;
  return total;
}

int RunMetrics::PasserByContacts() const {
  int total = 0;
  for (const RobotMetrics& m : robots) total += m.passer_by_contacts;
  return total;
}

double RunMetrics::MinClearanceToPerson() const {
  double v = kInf;
  for (const RobotMetrics& m : robots) v = std::min(v, m.min_clearance_person_m);
  return v;
}

double RunMetrics::MinClearanceToPeople() const {
  double v = kInf;
  for (const RobotMetrics& m : robots)
    v = std::min({v, m.min_clearance_person_m, m.min_clearance_passers_by_m});
  return v;
}

double RunMetrics::MinClearanceToObstacles() const {
  double v = kInf;
  for (const RobotMetrics& m : robots) v = std::min(v, m.min_clearance_obstacles_m);
  return v;
}

const RobotMetrics* RunMetrics::WorstFollowingRobot() const {
  const RobotMetrics* worst = nullptr;
  for (const RobotMetrics& m : robots)
    if (worst == nullptr || m.mean_following_error_m > worst->mean_following_error_m) worst = &m;
  return worst;
}

double RunMetrics::WorstMeanFollowingError() const {
  const RobotMetrics* worst = WorstFollowingRobot();
  return worst != nullptr ? std::max(0.0, worst->mean_following_error_m) : 0.0;
}

double RunMetrics::MaxFollowingError() const {
  double v = 0.0;
  for (const RobotMetrics& m : robots) v = std::max(v, m.max_following_error_m);
  return v;
}

double RunMetrics::WorstRipple() const {
  double v = 0.0;
  for (const RobotMetrics& m : robots) v = std::max(v, m.ripple_rms_m);
  return v;
}

double RunMetrics::WorstProtectiveStopReaction() const {
  double v = 0.0;
  for (const ProtectiveStopEvent& e : protective_stops)
    v = std::max(v, e.stopped ? e.reaction_time_s : e.inside_duration_s);
  return v;
}

std::string RunMetrics::FirstFailure() const {
  for (const CriterionResult& c : criteria)
    if (!c.passed) return c.name;
  return {};
}

void Evaluate(const PassCriteria& criteria, RunMetrics* metrics) {
  metrics->criteria.clear();
  auto at_most = [&](const char* name, double limit, double measured) {
    metrics->criteria.push_back({name, limit, measured, measured <= limit});
  };
  auto at_least = [&](const char* name, double limit, double measured) {
    metrics->criteria.push_back({name, limit, measured, measured >= limit});
  };
  if (criteria.max_robot_caused_collisions)
    at_most("max_robot_caused_collisions", *criteria.max_robot_caused_collisions,
            metrics->RobotCausedCollisions());
  if (criteria.max_passer_by_contacts)
    at_most("max_passer_by_contacts", *criteria.max_passer_by_contacts, metrics->PasserByContacts());
  if (criteria.min_clearance_to_person_m)
    at_least("min_clearance_to_person_m", *criteria.min_clearance_to_person_m,
             metrics->MinClearanceToPerson());
  if (criteria.min_clearance_to_obstacles_m)
    at_least("min_clearance_to_obstacles_m", *criteria.min_clearance_to_obstacles_m,
             metrics->MinClearanceToObstacles());
  if (criteria.max_mean_following_error_m)
    at_most("max_mean_following_error_m", *criteria.max_mean_following_error_m,
            metrics->WorstMeanFollowingError());
  if (criteria.max_following_error_m)
    at_most("max_following_error_m", *criteria.max_following_error_m, metrics->MaxFollowingError());
  if (criteria.max_ripple_rms_m)
    at_most("max_ripple_rms_m", *criteria.max_ripple_rms_m, metrics->WorstRipple());
  if (criteria.max_protective_stop_reaction_s) {
    // An event whose passer-by left before the limit without a stop is not a violation.
    double worst = 0.0;
    for (const ProtectiveStopEvent& e : metrics->protective_stops) {
      const double reaction = e.stopped ? e.reaction_time_s : e.inside_duration_s;
      worst = std::max(worst, reaction);
    }
    at_most("max_protective_stop_reaction_s", *criteria.max_protective_stop_reaction_s, worst);
  }
  if (criteria.min_formation_health)
    at_least("min_formation_health", *criteria.min_formation_health, metrics->team.formation_health);
  metrics->passed = std::all_of(metrics->criteria.begin(), metrics->criteria.end(),
                                [](const CriterionResult& c) { return c.passed; });
}

}  // namespace swarmcare::metrics
