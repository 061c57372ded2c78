// Moving people: the rehabilitee (path following, seeded random walk) and passers-by (paths or the
// social-force model). Fixed time step, deterministic: randomness comes only from each model's own
// seeded std::mt19937_64.
#pragma once

#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "swarmcare/common/types.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::world {

// ---- Path following ----------------------------------------------------------------------------
// A walker on a polyline of waypoints, as a unicycle: it turns towards the current waypoint at most
// max_turn_rate_radps (smooth turns, no heading jumps), walks at speed_mps scaled by
// max(0, cos(remaining heading error)) so it slows into sharp corners instead of orbiting the
// waypoint, and switches to the next waypoint corner_radius_m before reaching it (corner rounding).
// On the last waypoint (unless loop) it stops within arrival_tolerance_m without overshooting.
//
// An attentive walker (RobotAvoidanceParams::enabled, the default) keeps out of the robots' way, as
// the passers-by do through the social force (paper-setups.md: people steer around robots). When a
// robot is within look_ahead_m + clearance_m of her, each step
// - she heads for the direction nearest her waypoint's, searched in steps of heading_step_rad up
//   to ±max_detour_rad (of two equally near, the one needing less turning), along which for
//   look_ahead_m (less on the last metres to her waypoint, at least 0.2 m) she stays clearance_m
//   clear of every robot's body where it is now (from a robot she is already closer to: she does
//   not approach it); a direction other than her waypoint's must also keep wall_margin_m from
//   walls and from bodies she cannot step over (z_max > step_over_height_m); her planned way is
//   clear of those by construction, and where stepping round robots has left her with a wall or
//   such a body across the straight way to her waypoint, "her waypoint's" direction is the one
//   nearest it whose way ahead keeps that margin (robots near or not), looking look_ahead_m
//   ahead, else half that, else 0.2 m and all round (in a corner nothing may be clear further out);
// - if no direction keeps clearance_m she searches again with min_clearance_m (she passes
//   closer rather than stand boxed in between two robots and a wall), and then with
//   edge_clearance_m over edge_look_ahead_m: she edges past a robot stopped next to her (the
//   Figure-6 stop leaves it ~0.3 m from her, inside min_clearance_m, where she could only move
//   away from it) by half a metre at a time, never closer than the escort's 0.3 m target;
// - her speed is capped at (way left before she is that clearance from a robot ahead) /
//   brake_time_s, so she slows into the gap instead of entering it;
// - if no direction is free she stands where she is (a person does not walk up to a robot that
//   blocks her way), turning towards her waypoint, until one is: the robots must make room. With
//   a finite patience_s, held up by the robots (no direction free, slowed by one ahead, or
//   crawling below a tenth of her speed while turned aside, with no progress of 5 cm towards her
//   waypoint) for that long, she walks on regardless (squeezes past) for squeeze_s, then looks
//   again.
// Only robots count: passers-by steer round her themselves (SocialForceModel). The robots are
// taken where they stand; a robot driving at her closes the gap itself (the robot node's
// Figure-6 stop is what answers that). An inattentive walker (enabled = false, or Step without a
// scene) ignores robots: the stress case in which the person walks into her escort.
struct RobotAvoidanceParams {
  bool enabled = true;
  double clearance_m = 0.45;      // body to body: out of Hall's intimate zone (≤ 0.45 m)
  double min_clearance_m = 0.35;  // what she accepts when nothing keeps clearance_m
  double edge_clearance_m = 0.30;   // the last tier: boxed in, she edges past at this
  double edge_look_ahead_m = 0.5;   // ... looking this far (at least 0.2 m)
  double look_ahead_m = 1.0;
  double max_detour_rad = 100.0 * std::numbers::pi / 180.0;
  double heading_step_rad = 5.0 * std::numbers::pi / 180.0;
  double brake_time_s = 0.5;
  // Never, by default: at 5 s squeezing past made most of her contacts (deploy/scenarios/
  // EXPERIMENTS.md, "The rehabilitee and her escort"), and a contact with her should be the robots' doing.
  double patience_s = std::numeric_limits<double>::infinity();
  double squeeze_s = 2.0;
  double step_over_height_m = 0.3;
  double wall_margin_m = 0.15;  // as RandomWalkParams::margin_m: the robots follow her way
};

struct PathWalkerParams {
  double speed_mps = 0.5;              // rehabilitation pace (paper-setups.md)
  double max_turn_rate_radps = 1.5;
  double corner_radius_m = 0.15;
  double arrival_tolerance_m = 0.01;
  bool loop = false;                   // after the last waypoint go back to the first
  double body_radius_m = 0.25;         // the walker's own disc (for keeping clear of robots)
  RobotAvoidanceParams robots;
};

class PathWalker {
 public:
  // Starts at waypoints[0] facing waypoints[1] (or heading 0). Throws std::invalid_argument if there
  // are no waypoints or a parameter is out of range (speed, turn rate ≤ 0, radii < 0).
  PathWalker(std::vector<Vec2> waypoints, const PathWalkerParams& params);

  // One step of dt_s. With a scene and params.robots.enabled the walker keeps clear of the robots
  // in it (see RobotAvoidanceParams); without a scene it ignores them.
  void Step(double dt_s, const Scene* scene = nullptr);
  void AppendWaypoint(Vec2 waypoint_m);

  const Pose2D& pose() const { return pose_; }
  Vec2 position_m() const { return {pose_.x_m, pose_.y_m}; }
  double speed_mps() const { return speed_mps_; }
  Vec2 velocity_mps() const;
  bool arrived() const { return arrived_; }
  std::size_t target_index() const { return target_; }
  const std::vector<Vec2>& waypoints() const { return waypoints_; }
  const PathWalkerParams& params() const { return params_; }
  // Time held up by robots (see RobotAvoidanceParams), in all and in the current spell, which
  // progress towards her waypoint ends, or the end of a squeeze (squeeze time does not count in
  // the total).
  double held_total_s() const { return held_total_s_; }
  double held_s() const { return held_s_; }

 private:
  struct Steering {
    double heading_rad = 0.0;
    bool blocked = false;
    double clearance_m = 0.0;  // the clearance the heading keeps (clearance_m or min_clearance_m)
  };
  // near_robots_ := the robots within look_ahead_m + clearance_m.
  void FindRobotsWithinReach(const Scene& scene);
  // The straight way from → to keeps clearance_m from the robots within reach (from one she is
  // already closer to: does not approach it) and, with check_static, does not approach a wall or
  // a body she cannot step over closer than wall_margin_m.
  bool WayIsClear(const Scene& scene, Vec2 from, Vec2 to, double clearance_m,
                  bool check_static) const;
  // The straight way from → to does not approach a wall or a body she cannot step over closer
  // than wall_margin_m (or than she already is).
  bool StaticWayIsClear(const Scene& scene, Vec2 from, Vec2 to) const;
  // Her waypoint's heading if the straight way there is statically clear; else the heading
  // nearest it (±max_detour_rad in heading_step_rad) whose way ahead is: look_ahead_m, else half
  // that, else 0.2 m and all round; else her waypoint's.
  double GoalAroundStaticBodies(const Scene& scene, double goal_rad, double distance_m) const;
  // The heading to walk (RobotAvoidanceParams).
  Steering SteerClearOfRobots(const Scene& scene, double goal_rad, double look_m) const;
  // The speed cap along `heading_rad` that keeps `clearance_m` from the robots within reach.
  double SpeedCapNearRobots(double heading_rad, double clearance_m) const;

  std::vector<Vec2> waypoints_;
  PathWalkerParams params_;
  Pose2D pose_;
  double speed_mps_ = 0.0;
  std::size_t target_ = 0;
  bool arrived_ = false;
  double held_s_ = 0.0;
  double held_total_s_ = 0.0;
  std::size_t progress_target_ = static_cast<std::size_t>(-1);
  double best_distance_m_ = 0.0;  // nearest she has come to the target waypoint
  std::vector<const Primitive*> near_robots_;  // scratch of Step (valid only inside it)
};

// ---- Random walk -------------------------------------------------------------------------------
// A seeded sequence of reachable waypoints (paper-setups.md, "random walk"): each waypoint is drawn
// uniformly in the region, min_step_m..max_step_m from the previous one, and accepted only if
// - the person's disc plus margin_m is clear of walls and of every table/box footprint (the person
//   does not stand on tables), and
// - the straight segment from the previous waypoint, swept by the disc plus margin_m, is clear of
//   walls and of prisms taller than step_over_height_m (the person steps over low tables).
// The margin absorbs the walker's corner rounding. People and robots (cylinders) are ignored.
// A candidate that is not directly reachable may be reached through one of via_points_m (e.g. a
// doorway centre): if from → via → candidate is clear, the via point is returned first and the
// candidate next. Without via points a walk rarely leaves its room through a narrow door.
struct RandomWalkParams {
  Vec2 region_min_m{0.0, 0.0};
  Vec2 region_max_m{5.0, 6.0};
  double person_radius_m = 0.25;
  double margin_m = 0.15;
  double step_over_height_m = 0.3;
  double min_step_m = 1.0;
  double max_step_m = 4.0;
  int max_attempts = 20000;
  std::vector<Vec2> via_points_m;
};

class RandomWalkPlanner {
 public:
  RandomWalkPlanner(const RandomWalkParams& params, std::uint64_t seed);
  // The next waypoint from `from`. Throws std::runtime_error if none is found in max_attempts.
  Vec2 Next(const Scene& scene, Vec2 from);
  // `count` successive waypoints after `start` (start itself not included).
  std::vector<Vec2> Waypoints(const Scene& scene, Vec2 start, int count);
  bool IsPositionClear(const Scene& scene, Vec2 position_m) const;
  bool IsSegmentClear(const Scene& scene, Vec2 from_m, Vec2 to_m) const;
  const RandomWalkParams& params() const { return params_; }

 private:
  RandomWalkParams params_;
  std::mt19937_64 rng_;
  bool has_pending_ = false;  // a candidate reached through a via point, returned next
  Vec2 pending_;
};

// A person on an endless random walk: a PathWalker kept two waypoints ahead by a planner (an
// attentive one: Step passes the scene on).
class RandomWalker {
 public:
  RandomWalker(const Scene& scene, Vec2 start_m, const PathWalkerParams& walk,
               const RandomWalkParams& plan, std::uint64_t seed);
  void Step(const Scene& scene, double dt_s);
  const PathWalker& walker() const { return walker_; }

 private:
  RandomWalkPlanner planner_;
  PathWalker walker_;
};

// ---- Social force (passers-by) -----------------------------------------------------------------
// Helbing & Molnár (1995), "Social force model for pedestrian dynamics", Phys. Rev. E 51, 4282:
//   dv/dt = (v0·e − v)/τ + Σ_β w·(−∇V(b_αβ)) + Σ_B (−∇U(r_αB)) + ξ,   dr/dt = v, |v| ≤ v_max,
// - e: unit vector to the current waypoint, v0 the desired speed, τ = 0.5 s;
// - other people and robots β: V(b) = V0·exp(−b/σ), V0 = 2.1 m²/s², σ = 0.3 m, with the elliptic
//   b of the paper, 2b = √((|r| + |r − v_β·Δt|)² − (|v_β|·Δt)²), Δt = 2 s, r = r_α − r_β (for a
//   standing body b = |r|); w = 1 inside the field of view 2φ = 200° around e, c = 0.5 outside.
//   Molnár's pedestrians are points; ours have bodies, so b is taken between the body surfaces,
//   b − r_α − r_β (as Helbing et al. 2000 use r_ij − d_ij); with centre distances two people would
//   touch before the repulsion (1.3 m/s² at contact) outweighs the drive (v0/τ = 2 m/s²);
// - walls, tables, boxes B: U(d) = U0·exp(−d/R), U0 = 10 m²/s², R = 0.2 m, d the distance from the
//   centre to the nearest point of the footprint;
// - body contact (Helbing, Farkas & Vicsek 2000, "Simulating dynamical features of escape panic",
//   Nature 407, 487): k·(r_α + r_β − d)/m with k = 1.2·10⁵ kg/s², m = 80 kg, when bodies overlap;
//   v_max = 1.3·v0 (same paper);
// - ξ: Gaussian fluctuation, σ = fluctuation_mps2 per axis per step (Helbing et al. 2000 use
//   fluctuations too).
// - Extension (ours): a repulsion from a body ahead (inside the field of view) gets a sideways
//   component side_bias·|f| that turns the walker away from the side the body is on (to the right
//   when it is dead ahead). Without it a walker heading straight at a standing person or a table
//   stalls in front of it until the fluctuation lets it slip past (≈10 s in a test); people decide
//   on a side early.
// An inattentive pedestrian ignores robots entirely (no repulsion, no contact): the stress case.
// Integration: synchronous semi-implicit Euler with the caller's fixed step.
struct SocialForceParams {
  double relaxation_time_s = 0.5;
  double person_strength_m2ps2 = 2.1;
  double person_range_m = 0.3;
  double person_step_time_s = 2.0;
  double view_half_angle_rad = 100.0 * std::numbers::pi / 180.0;
  double behind_weight = 0.5;
  double obstacle_strength_m2ps2 = 10.0;
  double obstacle_range_m = 0.2;
  double contact_stiffness_per_s2 = 1.2e5 / 80.0;
  double max_speed_factor = 1.3;
  double fluctuation_mps2 = 0.05;
  double side_bias = 0.3;
  double waypoint_radius_m = 0.3;
  double interaction_cutoff_m = 4.0;  // bodies farther than this exert no force (< 10⁻⁴ m/s²)
};

struct PedestrianSpec {
  BodyKind kind = BodyKind::kPasserBy;
  Vec2 start_m;
  std::vector<Vec2> waypoints_m;
  double desired_speed_mps = 1.0;
  double radius_m = 0.25;
  double height_m = 1.7;
  bool inattentive = false;
  bool loop = false;
};

class SocialForceModel {
 public:
  struct Agent {
    int body_id = -1;
    PedestrianSpec spec;
    Vec2 position_m;
    Vec2 velocity_mps;
    std::size_t target = 0;
    bool arrived = false;
  };

  // Throws std::invalid_argument on non-positive τ, ranges or speed factor.
  SocialForceModel(const SocialForceParams& params, std::uint64_t seed);

  // Adds the pedestrian's cylinder to the scene and returns the agent's index.
  int AddPedestrian(Scene* scene, const PedestrianSpec& spec);

  // Advances every agent by dt_s from the scene's current state and writes their new positions
  // and velocities back into the scene.
  void Step(Scene* scene, double dt_s);

  // The acceleration the model would apply to agent `index` now (without fluctuation).
  Vec2 Acceleration(const Scene& scene, int index) const;

  int size() const { return static_cast<int>(agents_.size()); }
  const Agent& agent(int index) const { return agents_.at(index); }
  const SocialForceParams& params() const { return params_; }

 private:
  SocialForceParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<Agent> agents_;
};

}  // namespace swarmcare::world
