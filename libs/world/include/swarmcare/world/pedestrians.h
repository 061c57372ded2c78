// Moving people: the rehabilitee (path following, seeded random walk) and passers-by (paths or the
// social-force model). Fixed time step, deterministic: randomness comes only from each model's own
// seeded std::mt19937_64.
#pragma once

#include <cstdint>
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
struct PathWalkerParams {
  double speed_mps = 0.5;              // rehabilitation pace (paper-setups.md)
  double max_turn_rate_radps = 1.5;
  double corner_radius_m = 0.15;
  double arrival_tolerance_m = 0.01;
  bool loop = false;                   // after the last waypoint go back to the first
};

class PathWalker {
 public:
  // Starts at waypoints[0] facing waypoints[1] (or heading 0). Throws std::invalid_argument if there
  // are no waypoints or a parameter is out of range (speed, turn rate ≤ 0, radii < 0).
  PathWalker(std::vector<Vec2> waypoints, const PathWalkerParams& params);

  void Step(double dt_s);
  void AppendWaypoint(Vec2 waypoint_m);

  const Pose2D& pose() const { return pose_; }
  Vec2 position_m() const { return {pose_.x_m, pose_.y_m}; }
  double speed_mps() const { return speed_mps_; }
  Vec2 velocity_mps() const;
  bool arrived() const { return arrived_; }
  std::size_t target_index() const { return target_; }
  const std::vector<Vec2>& waypoints() const { return waypoints_; }
  const PathWalkerParams& params() const { return params_; }

 private:
  std::vector<Vec2> waypoints_;
  PathWalkerParams params_;
  Pose2D pose_;
  double speed_mps_ = 0.0;
  std::size_t target_ = 0;
  bool arrived_ = false;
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

// A person on an endless random walk: a PathWalker kept two waypoints ahead by a planner.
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
