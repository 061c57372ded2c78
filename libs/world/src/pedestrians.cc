#include "swarmcare/world/pedestrians.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "swarmcare/world/geometry.h"

namespace swarmcare::world {

namespace {
void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("swarmcare::world pedestrians: " + what);
}
Vec2 Unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
constexpr double kMinLookM = 0.2;       // the shortest way ahead a walker checks for robots
constexpr double kProgressStepM = 0.05;  // progress towards a waypoint, in these milestones
constexpr double kRoundingM = 1e-9;      // distances this close are equal
}  // namespace

// ---- PathWalker ----------------------------------------------------------------------------------

PathWalker::PathWalker(std::vector<Vec2> waypoints, const PathWalkerParams& params)
    : waypoints_(std::move(waypoints)), params_(params) {
  Require(!waypoints_.empty(), "PathWalker needs at least one waypoint");
  Require(params.speed_mps > 0.0 && params.max_turn_rate_radps > 0.0,
          "PathWalker speed and turn rate must be > 0");
  Require(params.corner_radius_m >= 0.0 && params.arrival_tolerance_m > 0.0,
          "PathWalker radii must be ≥ 0 (tolerance > 0)");
  const RobotAvoidanceParams& a = params.robots;
  Require(params.body_radius_m > 0.0, "PathWalker body_radius_m must be > 0");
  Require(a.clearance_m >= 0.0 && a.min_clearance_m >= 0.0 && a.look_ahead_m > 0.0 && a.brake_time_s > 0.0 &&
              a.patience_s >= 0.0 && a.squeeze_s > 0.0 && a.wall_margin_m >= 0.0,
          "PathWalker robot avoidance: clearance, margin, patience ≥ 0; look-ahead, brake time > 0");
  Require(a.look_ahead_m >= kMinLookM && a.edge_look_ahead_m >= kMinLookM,
          "PathWalker robot avoidance: look-aheads ≥ 0.2 m");
  Require(a.edge_clearance_m >= 0.0, "PathWalker robot avoidance: edge clearance ≥ 0");
  Require(a.heading_step_rad >= 1e-3 && a.max_detour_rad >= 0.0 && a.max_detour_rad <= std::numbers::pi,
          "PathWalker robot avoidance: heading step ≥ 1 mrad, max detour in [0, π]");
  pose_.x_m = waypoints_[0].x;
  pose_.y_m = waypoints_[0].y;
  target_ = waypoints_.size() > 1 ? 1 : 0;
  if (waypoints_.size() > 1) {
    const Vec2 d = waypoints_[1] - waypoints_[0];
    pose_.heading_rad = std::atan2(d.y, d.x);
  }
}

void PathWalker::AppendWaypoint(Vec2 waypoint_m) {
  waypoints_.push_back(waypoint_m);
  if (arrived_) {  // resume towards the new waypoint
    arrived_ = false;
    target_ = waypoints_.size() - 1;
  }
}

Vec2 PathWalker::velocity_mps() const { return speed_mps_ * Unit(pose_.heading_rad); }

namespace {

// The heading nearest goal_rad, k·step_rad either side for k = 1..steps, along which is_free holds;
// of two equally near, the one needing less turning from heading_rad. nullopt: none.
template <class IsFree>
std::optional<double> NearestFreeHeadingAside(double goal_rad, double heading_rad, double step_rad, int steps,
                                              IsFree is_free) {
  for (int k = 1; k <= steps; ++k) {
    const double left = WrapAngle(goal_rad + k * step_rad);
    const double right = WrapAngle(goal_rad - k * step_rad);
    const bool left_free = is_free(left), right_free = is_free(right);
    if (left_free && right_free)  // the side she is already turned towards
      return std::abs(WrapAngle(left - heading_rad)) <= std::abs(WrapAngle(right - heading_rad)) ? left : right;
    if (left_free) return left;
    if (right_free) return right;
  }
  return std::nullopt;
}

}  // namespace

void PathWalker::FindRobotsWithinReach(const Scene& scene) {
  const RobotAvoidanceParams& a = params_.robots;
  near_robots_.clear();
  for (const Primitive& q : scene.primitives()) {
    if (q.kind != BodyKind::kRobot || q.shape != ShapeType::kCircle) continue;
    const double keep = q.radius_m + params_.body_radius_m + a.clearance_m;
    if (Norm(q.a - position_m()) <= keep + a.look_ahead_m) near_robots_.push_back(&q);
  }
}

bool PathWalker::WayIsClear(const Scene& scene, Vec2 from, Vec2 to, double clearance_m,
                            bool check_static) const {
  for (const Primitive* r : near_robots_) {
    const double keep = r->radius_m + params_.body_radius_m + clearance_m;
    if (Norm(from - r->a) < keep) {
      if (Dot(to - from, from - r->a) < 0.0) return false;  // already too close: only away
    } else if (PointSegmentDistance(r->a, from, to) < keep) {
      return false;
    }
  }
  return !check_static || StaticWayIsClear(scene, from, to);
}

bool PathWalker::StaticWayIsClear(const Scene& scene, Vec2 from, Vec2 to) const {
  const RobotAvoidanceParams& a = params_.robots;
  const double body_keep = params_.body_radius_m + a.wall_margin_m;
  for (const Primitive& q : scene.primitives()) {
    if (q.shape == ShapeType::kCircle) continue;
    if (!PersonCannotStepOver(q, a.step_over_height_m)) continue;
    // Only what the way itself approaches: a body she is already closer to than the margin
    // (corner rounding past a table) does not block every direction.
    // (The tolerance: the way's distance and hers come from different formulas; a way that keeps
    // her distance exactly, along a table's edge, must not read as approaching it by rounding.)
    if (SegmentPrimitiveDistance(from, to, q) < std::min(body_keep, SignedDistance(from, q)) - kRoundingM) {
      return false;
    }
  }
  return true;
}

double PathWalker::GoalAroundStaticBodies(const Scene& scene, double goal_rad, double distance_m) const {
  const Vec2 p = position_m();
  if (StaticWayIsClear(scene, p, waypoints_[target_])) return goal_rad;
  const RobotAvoidanceParams& a = params_.robots;
  const double look = std::clamp(distance_m, kMinLookM, a.look_ahead_m);
  const int steps = static_cast<int>(std::floor(a.max_detour_rad / a.heading_step_rad));
  // In a corner nothing may be clear a full look-ahead out (f_family seed 61: the way along a wall
  // past a table's end came within her margin of the far wall 1 m out, and her waypoint's way
  // went 0.40 m into the table): she looks nearer, and at the nearest all round, before giving up.
  // All round: at least `steps`, as max_detour_rad ≤ π.
  const int all_round = static_cast<int>(std::floor(std::numbers::pi / a.heading_step_rad));
  const struct {
    double look_m;
    int steps;
  } tiers[] = {{look, steps}, {std::max(kMinLookM, 0.5 * look), steps}, {kMinLookM, all_round}};
  for (const auto& [tier_look, tier_steps] : tiers) {
    if (const std::optional<double> aside = NearestFreeHeadingAside(
            goal_rad, pose_.heading_rad, a.heading_step_rad, tier_steps,
            [&](double heading) { return StaticWayIsClear(scene, p, p + tier_look * Unit(heading)); }))
      return *aside;
  }
  return goal_rad;  // nothing clear even close by: her waypoint's way
}

PathWalker::Steering PathWalker::SteerClearOfRobots(const Scene& scene, double goal_rad,
                                                    double look_m) const {
  const RobotAvoidanceParams& a = params_.robots;
  const Vec2 p = position_m();
  // Her planned way is clear of walls and tables by construction: only the robots can block it.
  // A way aside must keep clear of those too.
  const int steps = static_cast<int>(std::floor(a.max_detour_rad / a.heading_step_rad));
  struct Tier {
    double clearance_m, look_m;
  };
  const double min_clearance = std::min(a.min_clearance_m, a.clearance_m);
  const Tier tiers[] = {{a.clearance_m, look_m},
                        {min_clearance, look_m},
                        {std::min(a.edge_clearance_m, min_clearance), std::min(look_m, a.edge_look_ahead_m)}};
  for (const auto& [clearance, look] : tiers) {
    auto is_free = [&](double heading, double c) {
      return WayIsClear(scene, p, p + look * Unit(heading), c, heading != goal_rad);
    };
    if (is_free(goal_rad, clearance)) return {goal_rad, false, clearance};
    if (const std::optional<double> aside =
            NearestFreeHeadingAside(goal_rad, pose_.heading_rad, a.heading_step_rad, steps,
                                    [&](double heading) { return is_free(heading, clearance); }))
      return {*aside, false, clearance};
  }
  return {goal_rad, true, tiers[2].clearance_m};
}

double PathWalker::SpeedCapNearRobots(double heading_rad, double clearance_m) const {
  const RobotAvoidanceParams& a = params_.robots;
  const Vec2 p = position_m(), u = Unit(heading_rad);
  double cap = std::numeric_limits<double>::infinity();
  for (const Primitive* r : near_robots_) {
    const double keep = r->radius_m + params_.body_radius_m + clearance_m;
    if (Norm(p - r->a) < keep) {
      if (Dot(u, p - r->a) < 0.0) return 0.0;
      continue;
    }
    const double t = RayCircle(p, u, r->a, keep);
    if (t != kNoHit) cap = std::min(cap, t / a.brake_time_s);
  }
  return cap;
}

void PathWalker::Step(double dt_s, const Scene* scene) {
  if (arrived_ || !(dt_s > 0.0)) {
    speed_mps_ = 0.0;
    return;
  }
  const std::size_t n = waypoints_.size();
  Vec2 to{};
  double distance = 0.0;
  bool last = false;
  for (std::size_t guard = 0; guard <= n; ++guard) {
    to = waypoints_[target_] - position_m();
    distance = Norm(to);
    last = !params_.loop && target_ + 1 == n;
    if (last) {
      if (distance <= params_.arrival_tolerance_m) {
        arrived_ = true;
        speed_mps_ = 0.0;
        return;
      }
      break;
    }
    if (distance > params_.corner_radius_m) break;
    target_ = (target_ + 1) % n;
  }
  const bool attentive = scene != nullptr && params_.robots.enabled;
  // Progress towards the waypoint, in milestones of kProgressStepM (a crawl does not count).
  bool progressed = false;
  if (target_ != progress_target_ || distance < best_distance_m_ - kProgressStepM) {
    progress_target_ = target_;
    best_distance_m_ = distance;
    progressed = true;
  }
  if (attentive) {
    FindRobotsWithinReach(*scene);
  } else {
    near_robots_.clear();
  }
  double goal = distance > 0.0 ? std::atan2(to.y, to.x) : pose_.heading_rad;
  // Her planned legs are clear of walls and tables by construction, but stepping round robots can
  // leave her where the straight way to her waypoint crosses one (g_family seed 13: 6.4-8.6 s
  // through a dining table, 0.13 m deep with her centre, and the leader followed her trail in).
  if (attentive && distance > 0.0) goal = GoalAroundStaticBodies(*scene, goal, distance);
  double heading_wanted = goal;
  double speed_cap = std::numeric_limits<double>::infinity();
  const bool squeezing = attentive && held_s_ > params_.robots.patience_s;
  Steering steer{goal, false, params_.robots.clearance_m};
  if (attentive && !near_robots_.empty()) {
    const double look = std::clamp(distance, kMinLookM, params_.robots.look_ahead_m);
    steer = SteerClearOfRobots(*scene, goal, look);
    if (!squeezing) {
      heading_wanted = steer.heading_rad;
      if (steer.blocked) speed_cap = 0.0;  // she stands where she is
    }
  }
  const double error = distance > 0.0 ? WrapAngle(heading_wanted - pose_.heading_rad) : 0.0;
  const double max_turn = params_.max_turn_rate_radps * dt_s;
  const double turn = std::clamp(error, -max_turn, max_turn);
  pose_.heading_rad = WrapAngle(pose_.heading_rad + turn);
  double speed = params_.speed_mps * std::max(0.0, std::cos(error - turn));
  if (last) speed = std::min(speed, distance / dt_s);
  const double free_speed = speed;
  if (attentive && !squeezing && !near_robots_.empty()) {
    speed_cap = std::min(speed_cap, SpeedCapNearRobots(pose_.heading_rad, steer.clearance_m));
  }
  speed = std::min(speed, speed_cap);
  if (attentive) {
    // Held up: no free way, slowed by a robot ahead, or crawling while turned aside. The spell
    // ends with progress towards the waypoint only, so stepping to and fro round robots that stay
    // in her way adds up to patience_s; then she squeezes past for squeeze_s and looks again.
    const bool held_by_robots = steer.blocked || speed < free_speed ||
                                (speed < 0.1 * params_.speed_mps && steer.heading_rad != goal);
    if (squeezing) {
      held_s_ += dt_s;
      if (held_s_ > params_.robots.patience_s + params_.robots.squeeze_s) held_s_ = 0.0;
    } else if (progressed) {
      held_s_ = 0.0;
    } else if (!near_robots_.empty() && held_by_robots) {
      held_s_ += dt_s;
      held_total_s_ += dt_s;
    }
  }
  pose_.x_m += speed * dt_s * std::cos(pose_.heading_rad);
  pose_.y_m += speed * dt_s * std::sin(pose_.heading_rad);
  speed_mps_ = speed;
}

// ---- Random walk ---------------------------------------------------------------------------------

RandomWalkPlanner::RandomWalkPlanner(const RandomWalkParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {
  Require(params.region_max_m.x > params.region_min_m.x && params.region_max_m.y > params.region_min_m.y,
          "RandomWalkParams region is empty");
  Require(params.person_radius_m > 0.0 && params.margin_m >= 0.0, "RandomWalkParams radius/margin");
  Require(params.min_step_m >= 0.0 && params.max_step_m > params.min_step_m,
          "RandomWalkParams needs 0 ≤ min_step_m < max_step_m");
  Require(params.max_attempts > 0, "RandomWalkParams max_attempts must be > 0");
}

bool RandomWalkPlanner::IsPositionClear(const Scene& scene, Vec2 p) const {
  const double keep = params_.person_radius_m + params_.margin_m;
  for (const Primitive& q : scene.primitives()) {
    if (q.shape == ShapeType::kCircle) continue;  // people and robots move
    if (SignedDistance(p, q) < keep) return false;
  }
  return true;
}

bool RandomWalkPlanner::IsSegmentClear(const Scene& scene, Vec2 a, Vec2 b) const {
  const double keep = params_.person_radius_m + params_.margin_m;
  for (const Primitive& q : scene.primitives()) {
    if (q.shape == ShapeType::kCircle) continue;
    if (!PersonCannotStepOver(q, params_.step_over_height_m)) continue;
    if (SegmentPrimitiveDistance(a, b, q) < keep) return false;
  }
  return true;
}

Vec2 RandomWalkPlanner::Next(const Scene& scene, Vec2 from) {
  if (has_pending_) {
    has_pending_ = false;
    return pending_;
  }
  std::uniform_real_distribution<double> ux(params_.region_min_m.x, params_.region_max_m.x);
  std::uniform_real_distribution<double> uy(params_.region_min_m.y, params_.region_max_m.y);
  for (int attempt = 0; attempt < params_.max_attempts; ++attempt) {
    const Vec2 candidate{ux(rng_), uy(rng_)};
    const double step = Norm(candidate - from);
    if (step < params_.min_step_m || step > params_.max_step_m) continue;
    if (!IsPositionClear(scene, candidate)) continue;
    if (IsSegmentClear(scene, from, candidate)) return candidate;
    for (const Vec2& via : params_.via_points_m) {
      if (Norm(via - from) > 0.0 && IsPositionClear(scene, via) && IsSegmentClear(scene, from, via) &&
          IsSegmentClear(scene, via, candidate)) {
        has_pending_ = true;
        pending_ = candidate;
        return via;
      }
    }
  }
  throw std::runtime_error("swarmcare::world::RandomWalkPlanner: no reachable waypoint found");
}

std::vector<Vec2> RandomWalkPlanner::Waypoints(const Scene& scene, Vec2 start, int count) {
  std::vector<Vec2> out;
  Vec2 from = start;
  for (int i = 0; i < count; ++i) {
    from = Next(scene, from);
    out.push_back(from);
  }
  return out;
}

RandomWalker::RandomWalker(const Scene& scene, Vec2 start_m, const PathWalkerParams& walk,
                           const RandomWalkParams& plan, std::uint64_t seed)
    : planner_(plan, seed), walker_({start_m}, walk) {
  for (const Vec2& w : planner_.Waypoints(scene, start_m, 2)) walker_.AppendWaypoint(w);
}

void RandomWalker::Step(const Scene& scene, double dt_s) {
  while (walker_.target_index() + 2 >= walker_.waypoints().size()) {
    walker_.AppendWaypoint(planner_.Next(scene, walker_.waypoints().back()));
  }
  walker_.Step(dt_s, &scene);
}

// ---- Social force --------------------------------------------------------------------------------

SocialForceModel::SocialForceModel(const SocialForceParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {
  Require(params.relaxation_time_s > 0.0, "SocialForceParams relaxation_time_s must be > 0");
  Require(params.person_range_m > 0.0 && params.obstacle_range_m > 0.0,
          "SocialForceParams ranges must be > 0");
  Require(params.max_speed_factor > 0.0 && params.fluctuation_mps2 >= 0.0,
          "SocialForceParams max_speed_factor > 0, fluctuation ≥ 0");
}

int SocialForceModel::AddPedestrian(Scene* scene, const PedestrianSpec& spec) {
  Require(spec.kind == BodyKind::kPasserBy || spec.kind == BodyKind::kPerson,
          "a pedestrian is a person or a passer-by");
  Require(spec.desired_speed_mps > 0.0, "PedestrianSpec desired_speed_mps must be > 0");
  Agent a;
  a.body_id = scene->AddCylinder(spec.kind, spec.start_m, spec.radius_m, spec.height_m);
  a.spec = spec;
  a.position_m = spec.start_m;
  a.arrived = spec.waypoints_m.empty();
  agents_.push_back(std::move(a));
  return size() - 1;
}

Vec2 SocialForceModel::Acceleration(const Scene& scene, int index) const {
  const Agent& a = agents_.at(index);
  const SocialForceParams& P = params_;
  Vec2 acc{};
  // Driving term towards the current waypoint (rest at the end).
  Vec2 e{};
  if (!a.arrived) {
    const Vec2 to = a.spec.waypoints_m[a.target] - a.position_m;
    const double d = Norm(to);
    if (d > 0.0) e = (1.0 / d) * to;
  }
  acc = acc + (1.0 / P.relaxation_time_s) * (a.spec.desired_speed_mps * e - a.velocity_mps);
  const double cos_view = std::cos(P.view_half_angle_rad);
  // Sideways push for a repulsion `force` from a body in direction `towards` (see the header).
  auto side_push = [&](Vec2 force, Vec2 towards) {
    const double fn = Norm(force);
    if (fn == 0.0 || Dot(e, -1.0 * force) < fn * cos_view) return Vec2{};
    const Vec2 right{e.y, -e.x};
    const double side = Cross(e, towards) >= 0.0 ? 1.0 : -1.0;  // body on the left → go right
    return (P.side_bias * fn * side) * right;
  };

  for (int body = 0; body < scene.body_count(); ++body) {
    if (body == a.body_id) continue;
    const std::span<const Primitive> prims = scene.BodyPrimitives(body);
    const Primitive& first = prims.front();
    if (first.shape == ShapeType::kCircle) {
      if (first.kind == BodyKind::kRobot && a.spec.inattentive) continue;
      const Vec2 r = a.position_m - first.a;
      const double dist = Norm(r);
      if (dist > P.interaction_cutoff_m || dist == 0.0) continue;
      // Elliptic potential of Helbing & Molnár: the other's step y = v_β·Δt.
      const Vec2 y = P.person_step_time_s * first.velocity_mps;
      const Vec2 r2 = r - y;
      const double dist2 = Norm(r2);
      const double sum = dist + dist2;
      const double b = 0.5 * std::sqrt(std::max(sum * sum - Dot(y, y), 0.0));
      const double b_surface = std::max(b - a.spec.radius_m - first.radius_m, 0.0);
      Vec2 force{};
      if (b > 1e-9 && dist2 > 0.0) {
        const Vec2 grad_b = (sum / (4.0 * b)) * ((1.0 / dist) * r + (1.0 / dist2) * r2);
        force = (P.person_strength_m2ps2 / P.person_range_m) *
                std::exp(-b_surface / P.person_range_m) * grad_b;
      }
      // Field of view: forces from behind count less.
      const double fn = Norm(force);
      const double weight = (fn > 0.0 && Dot(e, -1.0 * force) >= fn * cos_view) ? 1.0 : P.behind_weight;
      acc = acc + weight * force + side_push(force, -1.0 * r);
      const double overlap = a.spec.radius_m + first.radius_m - dist;
      if (overlap > 0.0) acc = acc + (P.contact_stiffness_per_s2 * overlap / dist) * r;
      continue;
    }
    // Static body: nearest point of its footprint(s).
    double best = kNoHit;
    Vec2 closest{};
    for (const Primitive& p : prims) {
      Vec2 q;
      const double sd = SignedDistance(a.position_m, p, &q);
      if (sd < best) {
        best = sd;
        closest = q;
      }
    }
    if (best > P.interaction_cutoff_m) continue;
    const Vec2 away = best >= 0.0 ? a.position_m - closest : closest - a.position_m;
    const double len = Norm(away);
    if (len == 0.0) continue;
    const Vec2 n = (1.0 / len) * away;
    const double d = std::max(best, 0.0);
    const Vec2 force =
        (P.obstacle_strength_m2ps2 / P.obstacle_range_m) * std::exp(-d / P.obstacle_range_m) * n;
    acc = acc + force + side_push(force, -1.0 * n);
    const double overlap = a.spec.radius_m - best;
    if (overlap > 0.0) acc = acc + (P.contact_stiffness_per_s2 * overlap) * n;
  }
  return acc;
}

void SocialForceModel::Step(Scene* scene, double dt_s) {
  if (!(dt_s > 0.0)) return;
  std::vector<Vec2> acc(agents_.size());
  for (int i = 0; i < size(); ++i) {
    acc[i] = Acceleration(*scene, i);
    if (params_.fluctuation_mps2 > 0.0) {
      acc[i] = acc[i] + params_.fluctuation_mps2 * Vec2{normal_(rng_), normal_(rng_)};
    }
  }
  for (int i = 0; i < size(); ++i) {
    Agent& a = agents_[i];
    a.velocity_mps = a.velocity_mps + dt_s * acc[i];
    const double v_max = params_.max_speed_factor * a.spec.desired_speed_mps;
    const double speed = Norm(a.velocity_mps);
    if (speed > v_max) a.velocity_mps = (v_max / speed) * a.velocity_mps;
    a.position_m = a.position_m + dt_s * a.velocity_mps;
    if (!a.arrived && Norm(a.spec.waypoints_m[a.target] - a.position_m) < params_.waypoint_radius_m) {
      if (a.target + 1 < a.spec.waypoints_m.size()) {
        ++a.target;
      } else if (a.spec.loop) {
        a.target = 0;
      } else {
        a.arrived = true;
      }
    }
    scene->SetCylinderState(a.body_id, a.position_m, a.velocity_mps);
  }
}

}  // namespace swarmcare::world
