// Run metrics on hand-made trajectories with known answers: following error, clearances (walls,
// table legs under a top the robot passes beneath, people, robots), ripple, collisions and who
// caused them, protective-stop reaction times, time in mode, formation health, pass/fail.
#include <algorithm>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "swarmcare/metrics/batch.h"
#include "swarmcare/metrics/metrics.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::metrics {
namespace {

constexpr double kDt = 0.05;

// n samples at kDt; fill(k, t, sample) sets the poses (robots and passers-by already sized).
Recording Make(int n, int robots, int passers, const std::function<void(int, double, Sample&)>& fill,
               bool inattentive = false) {
  Recording rec;
  rec.info.name = "hand-made";
  rec.info.robot_count = robots;
  rec.info.passer_by_count = passers;
  rec.info.passer_by_radius_m.assign(static_cast<std::size_t>(passers), 0.25);
  rec.info.passer_by_inattentive.assign(static_cast<std::size_t>(passers), inattentive);
  for (int k = 0; k < n; ++k) {
    Sample s;
    s.time_s = k * kDt;
    s.robots.resize(static_cast<std::size_t>(robots));
    s.passers_by.resize(static_cast<std::size_t>(passers));
    s.person = {100.0, 100.0, 0.0};  // far away unless the test places it
    for (int p = 0; p < passers; ++p) s.passers_by[static_cast<std::size_t>(p)].position_m = {-100.0, -100.0 - 10.0 * p};
    fill(k, s.time_s, s);
    rec.samples.push_back(s);
  }
  return rec;
}

world::Scene Empty() { return world::Scene(); }

TEST(Metrics, FollowingErrorMeanIsTimeWeightedAndMaxIsTheLargest) {
  // Error 0.5 m (offset 0.3, 0.4) for the first 10 samples, then 1.0 m for the last 10.
  const Recording rec = Make(20, 1, 0, [](int k, double, Sample& s) {
    RobotSample& r = s.robots[0];
    r.pose = {0.0, 0.0, 0.0};
    r.has_slot = true;
    r.slot_m = k < 10 ? Vec2{0.3, 0.4} : Vec2{0.6, 0.8};
  });
  const RunMetrics m = ComputeMetrics(rec, Empty());
  EXPECT_NEAR(m.robots[0].mean_following_error_m, 0.75, 1e-12);
  EXPECT_NEAR(m.robots[0].max_following_error_m, 1.0, 1e-12);
  EXPECT_NEAR(m.series.following_error_m[0][3], 0.5, 1e-12);
  // Samples without a slot are not counted.
  Recording partial = rec;
  for (int k = 10; k < 20; ++k) partial.samples[static_cast<std::size_t>(k)].robots[0].has_slot = false;
  EXPECT_NEAR(ComputeMetrics(partial, Empty()).robots[0].mean_following_error_m, 0.5, 1e-12);
}

TEST(Metrics, RehabiliteeStandstillIsTheTotalAndTheLongestSpell) {
  // 40 samples at 0.05 s: she walks, stands for samples 5-14 (0.5 s), walks, stands for 20-34
  // (0.75 s), walks. A speed at the stop threshold counts as standing.
  const Recording rec = Make(40, 1, 0, [](int k, double, Sample& s) {
    const bool standing = (k >= 5 && k < 15) || (k >= 20 && k < 35);
    s.person_velocity_mps = standing ? Vec2{0.02, 0.0} : Vec2{0.0, 0.5};
  });
  const RunMetrics m = ComputeMetrics(rec, Empty());
  EXPECT_NEAR(m.person_standstill_s, 25 * kDt, 1e-12);
  EXPECT_NEAR(m.person_longest_standstill_s, 15 * kDt, 1e-12);
}

TEST(Metrics, ClearancesToWallsTableLegsPeopleAndRobots) {
  // Sketch (metres): wall y = 0; robot 0 at (1, 1) r 0.2; person at (3, 1) r 0.25; passer-by at
  // (1, 2) r 0.25; robot 1 at (1, 1.5). A dining table (1.2 × 0.6, top 0.70–0.75) is centred on
  // robot 0: the 0.45 m robot stands under the top, so only the legs count; the nearest leg's
  // inner corner is (0.5, 0.2) from the centre, 0.5385 m.
  world::Scene scene;
  scene.AddWall({-10.0, 0.0}, {10.0, 0.0}, 2.5);
  scene.AddTable(world::DiningTable({1.0, 1.0}));
  const Recording rec = Make(5, 2, 1, [](int, double, Sample& s) {
    s.robots[0].pose = {1.0, 1.0, 0.0};
    s.robots[1].pose = {1.0, 1.5 + 0.0, 0.0};
    s.person = {3.0, 1.0, 0.0};
    s.passers_by[0].position_m = {1.0, 2.0};
  });
  const RunMetrics m = ComputeMetrics(rec, scene);
  const double leg = std::hypot(0.5, 0.2) - 0.2;
  EXPECT_NEAR(m.robots[0].min_clearance_obstacles_m, std::min(leg, 0.8), 1e-9);
  EXPECT_NEAR(m.robots[0].min_clearance_person_m, 2.0 - 0.45, 1e-12);
  EXPECT_NEAR(m.robots[0].min_clearance_passers_by_m, 1.0 - 0.45, 1e-12);
  EXPECT_NEAR(m.robots[0].min_clearance_robots_m, 0.5 - 0.4, 1e-12);
  EXPECT_NEAR(m.robots[1].min_clearance_passers_by_m, 0.5 - 0.45, 1e-12);
  EXPECT_NEAR(m.MinClearanceToPeople(), 0.05, 1e-12);
  EXPECT_TRUE(m.collisions.empty());
  // Without passers-by or other robots the clearances are +inf, not 0.
  const Recording alone = Make(3, 1, 0, [](int, double, Sample& s) { s.robots[0].pose = {1.0, 1.0, 0.0}; });
  EXPECT_TRUE(std::isinf(ComputeMetrics(alone, Empty()).robots[0].min_clearance_robots_m));
  EXPECT_TRUE(std::isinf(ComputeMetrics(alone, Empty()).robots[0].min_clearance_passers_by_m));
}

TEST(Metrics, HerClearanceToWallsAndTablesSheCannotStepOverChecksTheSimulatedWalk) {
  // She (r 0.25) walks along y = 1 from x = 0 to 4 at 0.1 m per sample, through a dining table
  // centred at (2, 1) (1.2 × 0.6: x in [1.4, 2.6]) and over a low table centred at (2, 3), which
  // she steps over. The wall y = 0 is 0.75 m from her disc all the way.
  world::Scene scene;
  scene.AddWall({-10.0, 0.0}, {10.0, 0.0}, 2.5);
  scene.AddTable(world::DiningTable({2.0, 1.0}));
  scene.AddTable(world::LowTable({2.0, 1.0 + 2.0}));
  const Recording rec = Make(41, 1, 0, [](int k, double, Sample& s) {
    s.robots[0].pose = {0.0, -5.0, 0.0};
    s.person = {0.1 * k, 1.0, 0.0};
  });
  const RunMetrics m = ComputeMetrics(rec, scene);
  // At x = 2 her centre is 0.3 m inside the table's top (its nearest edge y = 0.7 or 1.3).
  EXPECT_NEAR(m.person_min_clearance_static_m, -0.3 - 0.25, 1e-9);
  // Her disc overlaps the footprint while her centre is within 0.25 m of x in [1.4, 2.6]: x in
  // (1.15, 2.85), samples 12..28, 17 samples of 0.05 s.
  EXPECT_NEAR(m.person_inside_static_s, 17 * kDt, 1e-9);
  // Walking along y = 3 instead, across the low table: that one she steps over, so only the
  // dining table counts, its far side 1.7 m away.
  const Recording beside = Make(41, 1, 0, [](int k, double, Sample& s) {
    s.robots[0].pose = {0.0, -5.0, 0.0};
    s.person = {0.1 * k, 3.0, 0.0};  // across the low table
  });
  const RunMetrics b = ComputeMetrics(beside, scene);
  EXPECT_NEAR(b.person_min_clearance_static_m, (3.0 - 1.3) - 0.25, 1e-9);  // the dining table's far side
  EXPECT_DOUBLE_EQ(b.person_inside_static_s, 0.0);
  // Taller than she steps over (the scenario's person.step_over_height_m): the low table counts.
  MetricsOptions low;
  low.person_step_over_height_m = 0.2;
  EXPECT_GT(ComputeMetrics(beside, scene, low).person_inside_static_s, 0.0);
  // Nothing she could touch: +inf, not 0.
  EXPECT_TRUE(std::isinf(ComputeMetrics(rec, Empty()).person_min_clearance_static_m));
}

TEST(Metrics, RippleIsTheLateralDistanceToTheTargetsTrail) {
  // The person walks along y = 0 at 0.5 m/s; robot 0 (leader) follows 1 m behind, 0.1 m to the
  // side during the first half and on the trail in the second; robot 1 follows robot 0's trail
  // exactly, 1 m behind it.
  const int n = 200;
  const Recording rec = Make(n, 2, 0, [](int k, double t, Sample& s) {
    s.person = {0.5 * t, 0.0, 0.0};
    s.robots[0].pose = {0.5 * t - 1.0, k < 100 ? 0.1 : 0.0, 0.0};
    s.robots[0].target = kTargetPerson;
    s.robots[1].pose = {0.5 * t - 2.0, 0.0, 0.0};
    s.robots[1].target = 0;
  });
  const RunMetrics m = ComputeMetrics(rec, Empty());
  EXPECT_NEAR(m.robots[0].ripple_rms_m, 0.1 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.robots[0].max_lateral_deviation_m, 0.1, 1e-9);
  // Robot 1 drives along y = 0, but its target is robot 0, whose trail lies at y = 0.1 up to
  // x = 1.45 (t = 5 s): robot 1 (at x = 0.5 t − 2) is 0.1 m off that trail until t ≈ 6.8 s, i.e.
  // for ≈ 138 of 200 samples, and on it afterwards. (Against the person's trail it would be 0.)
  EXPECT_NEAR(m.robots[1].ripple_rms_m, 0.1 * std::sqrt(138.0 / 200.0), 0.002);
  // A robot without target has no ripple.
  Recording none = rec;
  for (Sample& s : none.samples) s.robots[0].target = kNoTarget;
  EXPECT_DOUBLE_EQ(ComputeMetrics(none, Empty()).robots[0].ripple_rms_m, 0.0);
}

// The ripple uses a grid index over the trail; it must equal the brute-force distance to the whole
// polyline (backward extension included) at every sample, for a wiggly trail that crosses itself.
TEST(Metrics, RippleIndexEqualsBruteForce) {
  const int n = 1500;
  auto person_at = [](double t) {
    return Vec2{3.0 * std::cos(0.21 * t) + 0.4 * std::sin(1.7 * t), 2.0 * std::sin(0.33 * t)};
  };
  const Recording rec = Make(n, 1, 0, [&](int, double t, Sample& s) {
    const Vec2 p = person_at(t), ahead = person_at(t + 0.01);
    s.person = {p.x, p.y, std::atan2(ahead.y - p.y, ahead.x - p.x)};
    s.robots[0].pose = {p.x + 0.7 * std::cos(0.9 * t) - 0.5, p.y + 0.6 * std::sin(1.3 * t), 0.0};
    s.robots[0].target = kTargetPerson;
  });
  const RunMetrics m = ComputeMetrics(rec, Empty());
  const Pose2D& p0 = rec.samples.front().person;
  std::vector<Vec2> trail{{p0.x_m - 100.0 * std::cos(p0.heading_rad), p0.y_m - 100.0 * std::sin(p0.heading_rad)}};
  double sum_sq = 0.0;
  for (int k = 0; k < n; ++k) {
    const Sample& s = rec.samples[static_cast<std::size_t>(k)];
    trail.push_back({s.person.x_m, s.person.y_m});
    const double expected = PointPolylineDistance({s.robots[0].pose.x_m, s.robots[0].pose.y_m}, trail);
    ASSERT_NEAR(m.series.lateral_deviation_m[0][static_cast<std::size_t>(k)], expected, 1e-12) << "sample " << k;
    sum_sq += expected * expected;
  }
  EXPECT_NEAR(m.robots[0].ripple_rms_m, std::sqrt(sum_sq / n), 1e-12);
  EXPECT_GT(m.robots[0].ripple_rms_m, 0.05);  // the test is not trivially zero
}

TEST(Metrics, RobotDrivingIntoAWallIsItsFault) {
  // Robot r 0.2 drives +x at 0.5 m/s from x = 1.01 towards the wall x = 2: overlap from x > 1.8.
  world::Scene scene;
  const int wall = scene.AddWall({2.0, -5.0}, {2.0, 5.0}, 2.5);
  const Recording rec = Make(60, 1, 0, [](int, double t, Sample& s) {
    const double x = std::min(1.01 + 0.5 * t, 1.9);  // pushes 0.1 m in, then stands
    s.robots[0].pose = {x, 0.0, 0.0};
    s.robots[0].speed_mps = x < 1.9 ? 0.5 : 0.0;
  });
  const RunMetrics m = ComputeMetrics(rec, scene);
  ASSERT_EQ(m.collisions.size(), 1u);
  const CollisionEvent& e = m.collisions[0];
  EXPECT_EQ(e.what, ContactKind::kWall);
  EXPECT_EQ(e.what_index, wall);
  EXPECT_TRUE(e.robot_caused());
  // First overlapping sample: x = 1.01 + 0.5 t > 1.8 → t > 1.58 → t = 1.6.
  EXPECT_NEAR(e.start_time_s, 1.6, 1e-9);
  EXPECT_NEAR(e.duration_s, 3.0 - 1.6, 1e-9);  // until the end (last sample 2.95, weight 0.05)
  EXPECT_NEAR(e.max_penetration_m, 0.1, 1e-9);
  EXPECT_EQ(m.RobotCausedCollisions(), 1);
  EXPECT_LT(m.robots[0].min_clearance_obstacles_m, 0.0);
}

TEST(Metrics, InattentivePasserByWalkingIntoAStoppedRobotIsCountedApart) {
  // Robot stopped at (5, 3); a passer-by walks −x at 1 m/s from (7, 3) through it.
  const Recording rec = Make(60, 1, 1, [](int, double t, Sample& s) {
    s.robots[0].pose = {5.0, 3.0, 0.0};
    s.robots[0].speed_mps = 0.0;
    s.passers_by[0].position_m = {7.0 - t, 3.0};
    s.passers_by[0].velocity_mps = {-1.0, 0.0};
  }, /*inattentive=*/true);
  const RunMetrics m = ComputeMetrics(rec, Empty());
  ASSERT_EQ(m.collisions.size(), 1u);
  EXPECT_EQ(m.collisions[0].what, ContactKind::kPasserBy);
  EXPECT_EQ(m.collisions[0].cause, CollisionCause::kPasserByWalkedIntoStoppedRobot);
  // Contact while |x − 5| < 0.45: t ∈ (1.55, 2.45).
  EXPECT_NEAR(m.collisions[0].start_time_s, 1.6, 1e-9);
  EXPECT_NEAR(m.collisions[0].duration_s, 0.85, 1e-9);
  EXPECT_EQ(m.RobotCausedCollisions(), 0);
  EXPECT_EQ(m.PasserByContacts(), 1);
  // The same with the robot driving +x towards the passer-by: the robot's fault.
  const Recording moving = Make(60, 1, 1, [](int, double t, Sample& s) {
    s.robots[0].pose = {4.0 + 0.3 * t, 3.0, 0.0};
    s.robots[0].speed_mps = 0.3;
    s.passers_by[0].position_m = {7.0 - t, 3.0};
    s.passers_by[0].velocity_mps = {-1.0, 0.0};
  }, true);
  const RunMetrics m2 = ComputeMetrics(moving, Empty());
  ASSERT_FALSE(m2.collisions.empty());
  EXPECT_EQ(m2.collisions[0].cause, CollisionCause::kRobotMovedTowards);
  // Backing away (speed −0.3 along heading +x, i.e. moving −x) while something runs into it from
  // the front: neither the robot's fault nor a stopped robot.
  const Recording backing = Make(60, 1, 1, [](int, double t, Sample& s) {
    s.robots[0].pose = {5.0 - 0.3 * t, 3.0, 0.0};
    s.robots[0].speed_mps = -0.3;
    s.passers_by[0].position_m = {7.0 - t, 3.0};
    s.passers_by[0].velocity_mps = {-1.0, 0.0};
  }, true);
  const RunMetrics m3 = ComputeMetrics(backing, Empty());
  ASSERT_FALSE(m3.collisions.empty());
  EXPECT_EQ(m3.collisions[0].cause, CollisionCause::kOther);
}

TEST(Metrics, RobotsTouchingEachOtherAreTwoEvents) {
  // Robot 0 drives into standing robot 1: robot 0 caused it, robot 1 did not.
  const Recording rec = Make(40, 2, 0, [](int, double t, Sample& s) {
    s.robots[0].pose = {std::min(0.5 * t, 0.7), 0.0, 0.0};
    s.robots[0].speed_mps = 0.5 * t < 0.7 ? 0.5 : 0.0;
    s.robots[1].pose = {1.0, 0.0, 0.0};
  });
  const RunMetrics m = ComputeMetrics(rec, Empty());
  ASSERT_EQ(m.collisions.size(), 2u);
  for (const CollisionEvent& e : m.collisions) {
    EXPECT_EQ(e.what, ContactKind::kRobot);
    EXPECT_EQ(e.robot_caused(), e.robot == 0);
    EXPECT_EQ(e.what_index, 1 - e.robot);
  }
}

TEST(Metrics, ProtectiveStopReactionTime) {
  // A passer-by stands at (10, 0), r 0.25; the robot (r 0.2) drives +x at 0.5 m/s from x = 8.06.
  // It is inside the allowed 0.5 m once the centres are < 0.95 m apart, x > 9.05, i.e. t > 1.98:
  // from the sample t = 2.0. It brakes linearly from t = 2.0 and its speed reaches 0 at t = 2.6
  // (at t = 2.55 it still does 0.042 m/s > the 0.02 m/s standstill threshold): reaction 0.6 s.
  const Recording rec = Make(100, 1, 1, [](int, double t, Sample& s) {
    const double t_brake = 2.0, t_stop = 2.6;
    double speed = 0.5, x = 8.06 + 0.5 * t;
    if (t >= t_brake - 1e-9) {
      const double u = std::min(t, t_stop) - t_brake;
      speed = t >= t_stop - 1e-9 ? 0.0 : 0.5 * (1.0 - u / (t_stop - t_brake));
      x = 8.06 + 0.5 * t_brake + 0.5 * u - 0.25 * u * u / (t_stop - t_brake);
    }
    s.robots[0].pose = {x, 0.0, 0.0};
    s.robots[0].speed_mps = speed;
    s.passers_by[0].position_m = {10.0, 0.0};
  });
  const RunMetrics m = ComputeMetrics(rec, Empty());
  ASSERT_EQ(m.protective_stops.size(), 1u);
  const ProtectiveStopEvent& e = m.protective_stops[0];
  EXPECT_NEAR(e.enter_time_s, 2.0, 1e-9);
  EXPECT_TRUE(e.stopped);
  EXPECT_NEAR(e.reaction_time_s, 0.6, 1e-9);
  EXPECT_FALSE(e.left);
  RunMetrics evaluated = m;
  PassCriteria criteria;
  criteria.max_protective_stop_reaction_s = 1.0;
  Evaluate(criteria, &evaluated);
  EXPECT_TRUE(evaluated.passed);
  criteria.max_protective_stop_reaction_s = 0.5;
  Evaluate(criteria, &evaluated);
  EXPECT_FALSE(evaluated.passed);
  EXPECT_EQ(evaluated.FirstFailure(), "max_protective_stop_reaction_s");
  EXPECT_NEAR(evaluated.criteria[0].measured, 0.6, 1e-9);

  // A robot that keeps moving while a passer-by walks past within the allowed distance for 1.5 s.
  const Recording ignoring = Make(100, 1, 1, [](int, double t, Sample& s) {
    s.robots[0].pose = {0.0, 0.0, 0.0};
    s.robots[0].speed_mps = 0.3;  // say, turning on the spot is not modelled: it "moves"
    const bool inside = t > 1.0 - 1e-9 && t < 2.5 - 1e-9;
    s.passers_by[0].position_m = {inside ? 0.8 : 3.0, 0.0};
  });
  const RunMetrics m2 = ComputeMetrics(ignoring, Empty());
  ASSERT_EQ(m2.protective_stops.size(), 1u);
  EXPECT_FALSE(m2.protective_stops[0].stopped);
  EXPECT_TRUE(m2.protective_stops[0].left);
  EXPECT_NEAR(m2.protective_stops[0].inside_duration_s, 1.5, 1e-9);
  EXPECT_NEAR(m2.WorstProtectiveStopReaction(), 1.5, 1e-9);
}

// Where the mean following error accrued: the error integral per mode (and per stop cause while
// stopped) over the same time as the mean, so that the parts add up to it.
TEST(Metrics, TheFollowingErrorIsSplitByTheModeItAccruedIn) {
  // 20 s at 20 Hz: following 10 s 0.1 m off the slot, avoiding 5 s 0.4 m off, stopped 5 s 1.0 m
  // off (3 s for a side beam, then 2 s for her). Mean (1 + 2 + 5) / 20 = 0.4 m.
  const Recording rec = Make(400, 1, 0, [](int k, double, Sample& s) {
    RobotSample& r = s.robots[0];
    r.has_slot = true;
    r.mode = k < 200 ? RobotMode::kFollowing : (k < 300 ? RobotMode::kAvoiding : RobotMode::kStopped);
    r.stop_cause = k < 300 ? StopCause::kNone : (k < 360 ? StopCause::kSideBeam : StopCause::kRehabilitee);
    const double error = k < 200 ? 0.1 : (k < 300 ? 0.4 : 1.0);
    r.slot_m = {r.pose.x_m + error, r.pose.y_m};
  });
  // Without a slot a sample counts neither in the mean nor in a part: 2 more seconds of samples
  // without one, in mode avoiding, change nothing.
  Recording longer = rec;
  for (int k = 0; k < 40; ++k) {
    Sample s = longer.samples.back();
    s.time_s += 0.05;
    s.robots[0].has_slot = false;
    s.robots[0].mode = RobotMode::kAvoiding;
    longer.samples.push_back(s);
  }
  const RobotMetrics l = ComputeMetrics(longer, Empty()).robots[0];
  const RobotMetrics m = ComputeMetrics(rec, Empty()).robots[0];
  const auto& by_mode = m.following_error_by_mode_m;
  const auto& by_cause = m.following_error_stopped_by_cause_m;
  EXPECT_NEAR(m.mean_following_error_m, 0.4, 0.01);
  EXPECT_NEAR(by_mode[static_cast<std::size_t>(RobotMode::kFollowing)], 0.05, 0.005);
  EXPECT_NEAR(by_mode[static_cast<std::size_t>(RobotMode::kAvoiding)], 0.1, 0.005);
  EXPECT_NEAR(by_mode[static_cast<std::size_t>(RobotMode::kStopped)], 0.25, 0.005);
  EXPECT_EQ(by_mode[static_cast<std::size_t>(RobotMode::kProtectiveStop)], 0.0);
  EXPECT_NEAR(by_cause[static_cast<std::size_t>(StopCause::kSideBeam)], 0.15, 0.005);
  EXPECT_NEAR(by_cause[static_cast<std::size_t>(StopCause::kRehabilitee)], 0.1, 0.005);
  EXPECT_EQ(by_cause[static_cast<std::size_t>(StopCause::kKinectSector)], 0.0);
  double modes = 0.0, causes = 0.0;
  for (double part : by_mode) modes += part;
  for (double part : by_cause) causes += part;
  EXPECT_NEAR(modes, m.mean_following_error_m, 1e-12) << "the parts add up to the mean";
  EXPECT_NEAR(causes, by_mode[static_cast<std::size_t>(RobotMode::kStopped)], 1e-12);
  EXPECT_NEAR(l.mean_following_error_m, m.mean_following_error_m, 1e-12);
  for (std::size_t i = 0; i < by_mode.size(); ++i) EXPECT_NEAR(l.following_error_by_mode_m[i], by_mode[i], 1e-12) << i;
}

TEST(Metrics, TimeInModeTargetLostAndFormationHealth) {
  // 20 s at 20 Hz: following for 10 s, avoiding 5 s, stopped 5 s; target lost for 2 s. Robot 1 is
  // 0.8 m off its slot (threshold 0.5) during [5, 10): formation healthy 75 % of the time.
  const int n = 400;
  const Recording rec = Make(n, 2, 0, [](int k, double t, Sample& s) {
    for (RobotSample& r : s.robots) {
      r.has_slot = true;
      r.slot_m = {r.pose.x_m, r.pose.y_m};
    }
    s.robots[0].mode = k < 200 ? RobotMode::kFollowing : (k < 300 ? RobotMode::kAvoiding : RobotMode::kStopped);
    s.robots[0].target_lost = k >= 360;
    // Of the 5 s stopped, 3 s by a side beam, then 2 s by her; a cause outside a stop is not counted.
    s.robots[0].stop_cause = k >= 300 ? (k < 360 ? StopCause::kSideBeam : StopCause::kRehabilitee)
                                      : (k < 20 ? StopCause::kKinectSector : StopCause::kNone);
    if (t >= 5.0 - 1e-9 && t < 10.0 - 1e-9) s.robots[1].slot_m = {0.8, 0.0};
  });
  const RunMetrics m = ComputeMetrics(rec, Empty());
  const auto& causes = m.robots[0].time_stopped_by_cause_s;
  EXPECT_NEAR(causes[static_cast<int>(StopCause::kSideBeam)], 3.0, 1e-9);
  EXPECT_NEAR(causes[static_cast<int>(StopCause::kRehabilitee)], 2.0, 1e-9);
  EXPECT_EQ(causes[static_cast<int>(StopCause::kKinectSector)], 0.0);
  EXPECT_EQ(causes[static_cast<int>(StopCause::kNone)], 0.0);
  const auto& modes = m.robots[0].time_in_mode_s;
  EXPECT_NEAR(modes[static_cast<int>(RobotMode::kFollowing)], 10.0, 1e-9);
  EXPECT_NEAR(modes[static_cast<int>(RobotMode::kAvoiding)], 5.0, 1e-9);
  EXPECT_NEAR(modes[static_cast<int>(RobotMode::kStopped)], 5.0, 1e-9);
  EXPECT_NEAR(m.robots[0].target_lost_s, 2.0, 1e-9);
  EXPECT_NEAR(m.team.formation_health, 0.75, 1e-9);
  ASSERT_EQ(m.team.unhealthy_intervals.size(), 1u);
  EXPECT_NEAR(m.team.unhealthy_intervals[0].start_time_s, 5.0, 1e-9);
  EXPECT_NEAR(m.team.unhealthy_intervals[0].end_time_s, 10.0, 1e-9);
  EXPECT_FALSE(m.series.formation_healthy[150]);
  EXPECT_TRUE(m.series.formation_healthy[50]);
}

TEST(Metrics, EvaluateNamesTheFailingCriterion) {
  const Recording rec = Make(20, 1, 0, [](int, double, Sample& s) {
    s.person = {2.0, 0.0, 0.0};
    s.robots[0].pose = {1.0, 0.0, 0.0};  // 1 − 0.45 = 0.55 m from the person
    s.robots[0].has_slot = true;
    s.robots[0].slot_m = {1.0, 0.2};
  });
  RunMetrics m = ComputeMetrics(rec, Empty());
  PassCriteria c;
  c.max_robot_caused_collisions = 0;
  c.min_clearance_to_person_m = 0.3;
  c.max_mean_following_error_m = 0.3;
  Evaluate(c, &m);
  EXPECT_TRUE(m.passed) << m.FirstFailure();
  EXPECT_EQ(m.criteria.size(), 3u);
  c.min_clearance_to_person_m = 0.6;
  Evaluate(c, &m);
  EXPECT_FALSE(m.passed);
  EXPECT_EQ(m.FirstFailure(), "min_clearance_to_person_m");
  // No criteria: a pass.
  Evaluate(PassCriteria{}, &m);
  EXPECT_TRUE(m.passed);
}

TEST(Metrics, InconsistentRecordingsAreRejected) {
  EXPECT_THROW(ComputeMetrics(Recording{}, Empty()), std::invalid_argument);
  Recording rec = Make(5, 1, 0, [](int, double, Sample&) {});
  rec.samples[3].time_s = rec.samples[2].time_s;
  EXPECT_THROW(ComputeMetrics(rec, Empty()), std::invalid_argument);
  Recording wrong = Make(5, 1, 0, [](int, double, Sample&) {});
  wrong.samples[1].robots.clear();
  EXPECT_THROW(ComputeMetrics(wrong, Empty()), std::invalid_argument);
  Recording bad_mode = Make(5, 1, 0, [](int, double, Sample& s) { s.robots[0].mode = static_cast<RobotMode>(7); });
  EXPECT_THROW(ComputeMetrics(bad_mode, Empty()), std::invalid_argument);
}

TEST(Metrics, PointPolylineDistance) {
  const std::vector<Vec2> l{{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}};
  EXPECT_NEAR(PointPolylineDistance({1.0, 0.5}, l), 0.5, 1e-12);
  EXPECT_NEAR(PointPolylineDistance({3.0, 1.0}, l), 1.0, 1e-12);
  EXPECT_NEAR(PointPolylineDistance({-3.0, 4.0}, l), 5.0, 1e-12);
  EXPECT_NEAR(PointPolylineDistance({1.0, 1.0}, {{0.0, 0.0}}), std::sqrt(2.0), 1e-12);
}

TEST(Batch, PercentilesInterpolateLinearly) {
  EXPECT_DOUBLE_EQ(Percentile({3.0, 1.0, 2.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({3.0, 1.0, 2.0, 4.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({3.0, 1.0, 2.0, 4.0}, 1.0), 4.0);
  EXPECT_NEAR(Percentile({0.0, 10.0}, 0.95), 9.5, 1e-12);
  EXPECT_THROW(Percentile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(Percentile({1.0}, 1.5), std::invalid_argument);
}

TEST(Batch, SummaryCountsRatesAndRanksTheWorstSeeds) {
  // Four runs: seed 10 clean, seed 11 one robot-caused collision, seed 12 fails a criterion,
  // seed 13 clean but with a passer-by contact (counted apart, not a collision).
  auto run = [](int collisions, bool passed, double clearance, int contacts) {
    RunMetrics m;
    m.robots.resize(1);
    m.robots[0].robot_caused_collisions = collisions;
    m.robots[0].passer_by_contacts = contacts;
    m.robots[0].min_clearance_person_m = clearance;
    m.robots[0].min_clearance_passers_by_m = 10.0;
    m.robots[0].mean_following_error_m = 0.1 * (collisions + 1);
    m.passed = passed;
    if (!passed) m.criteria.push_back({"max_mean_following_error_m", 0.3, 0.5, false});
    return m;
  };
  const std::vector<RunMetrics> runs{run(0, true, 0.5, 0), run(1, false, 0.2, 0), run(0, false, 0.4, 0),
                                     run(0, true, 0.6, 1)};
  const std::vector<std::uint64_t> seeds{10, 11, 12, 13};
  const BatchSummary s = Summarize(seeds, runs, 3);
  EXPECT_EQ(s.runs, 4);
  EXPECT_EQ(s.collision_free_runs, 3);
  EXPECT_DOUBLE_EQ(s.collision_free_rate, 0.75);
  EXPECT_EQ(s.passed_runs, 2);
  EXPECT_EQ(s.runs_with_passer_by_contacts, 1);
  EXPECT_EQ(s.runs_with_long_person_standstill, 0);
  EXPECT_DOUBLE_EQ(s.min_clearance_to_person_m.min, 0.2);
  EXPECT_DOUBLE_EQ(s.min_clearance_to_person_m.p50, 0.45);
  ASSERT_EQ(s.worst_seeds.size(), 3u);
  EXPECT_EQ(s.worst_seeds[0].seed, 11u);  // the collision first
  EXPECT_EQ(s.worst_seeds[1].seed, 12u);  // then the failure
  EXPECT_EQ(s.worst_seeds[2].seed, 10u);  // then the smallest clearance among the passes
  EXPECT_NE(s.worst_seeds[0].reason.find("1 robot-caused collision"), std::string::npos);
  EXPECT_NE(s.worst_seeds[1].reason.find("fails max_mean_following_error_m"), std::string::npos);
  // Deterministic: the same runs in the same order give the same summary.
  const BatchSummary again = Summarize(seeds, runs, 3);
  EXPECT_EQ(again.worst_seeds[2].seed, s.worst_seeds[2].seed);
  EXPECT_DOUBLE_EQ(again.ripple_rms_m.mean, s.ripple_rms_m.mean);
  EXPECT_THROW(Summarize(std::vector<std::uint64_t>{1}, runs), std::invalid_argument);
  // A run in which she stood still longer than kLongStandstillS is counted.
  std::vector<RunMetrics> boxed_in = runs;
  boxed_in[2].person_longest_standstill_s = kLongStandstillS + 2.0;
  const BatchSummary b = Summarize(seeds, boxed_in, 3);
  EXPECT_EQ(b.runs_with_long_person_standstill, 1);
  EXPECT_DOUBLE_EQ(b.person_longest_standstill_s.max, kLongStandstillS + 2.0);
  // A run in which her simulated walk went through a table is counted.
  EXPECT_EQ(s.runs_with_person_inside_static, 0);
  std::vector<RunMetrics> through = runs;
  through[1].person_inside_static_s = 0.05;
  EXPECT_EQ(Summarize(seeds, through, 3).runs_with_person_inside_static, 1);
  // Time in Figure-6 stops by cause: summed over a run's robots, the mean over the runs.
  EXPECT_EQ(s.mean_time_stopped_by_cause_s[static_cast<std::size_t>(StopCause::kSideBeam)], 0.0);
  std::vector<RunMetrics> stopped = runs;
  ASSERT_GE(stopped[0].robots.size(), 1u);
  stopped[0].robots[0].time_stopped_by_cause_s[static_cast<std::size_t>(StopCause::kSideBeam)] = 6.0;
  stopped.back().robots.back().time_stopped_by_cause_s[static_cast<std::size_t>(StopCause::kSideBeam)] = 3.0;
  stopped.back().robots.back().time_stopped_by_cause_s[static_cast<std::size_t>(StopCause::kRehabilitee)] = 1.5;
  const BatchSummary c = Summarize(seeds, stopped, 3);
  const double n = static_cast<double>(stopped.size());
  EXPECT_DOUBLE_EQ(c.mean_time_stopped_by_cause_s[static_cast<std::size_t>(StopCause::kSideBeam)], 9.0 / n);
  EXPECT_DOUBLE_EQ(c.mean_time_stopped_by_cause_s[static_cast<std::size_t>(StopCause::kRehabilitee)], 1.5 / n);
  EXPECT_EQ(c.mean_time_stopped_by_cause_s[static_cast<std::size_t>(StopCause::kKinectSector)], 0.0);
  // Where the worst robot's mean error accrued: that robot's parts in each run (three robots, the
  // worst in the middle), the mean over the runs; they add up to the mean of the worst robot's mean.
  auto three_robots = [](double first_m, double worst_m, double last_m, double worst_stopped_m) {
    RunMetrics m;
    m.robots.resize(3);
    const double means[3] = {first_m, worst_m, last_m};
    for (std::size_t r = 0; r < 3; ++r) {
      m.robots[r].mean_following_error_m = means[r];
      m.robots[r].following_error_by_mode_m[static_cast<std::size_t>(RobotMode::kFollowing)] = means[r];
    }
    RobotMetrics& worst = m.robots[1];
    worst.following_error_by_mode_m[static_cast<std::size_t>(RobotMode::kFollowing)] -= worst_stopped_m;
    worst.following_error_by_mode_m[static_cast<std::size_t>(RobotMode::kStopped)] = worst_stopped_m;
    worst.following_error_stopped_by_cause_m[static_cast<std::size_t>(StopCause::kSideBeam)] = worst_stopped_m;
    return m;
  };
  const std::vector<RunMetrics> split{three_robots(0.2, 1.0, 0.4, 0.6), three_robots(0.1, 0.5, 0.3, 0.1)};
  const BatchSummary w = Summarize(std::vector<std::uint64_t>{1, 2}, split, 2);
  const auto& parts = w.worst_following_error_by_mode_m;
  EXPECT_DOUBLE_EQ(w.worst_mean_following_error_m.mean, 0.75);
  EXPECT_DOUBLE_EQ(parts[static_cast<std::size_t>(RobotMode::kFollowing)], (0.4 + 0.4) / 2);
  EXPECT_DOUBLE_EQ(parts[static_cast<std::size_t>(RobotMode::kStopped)], (0.6 + 0.1) / 2);
  EXPECT_DOUBLE_EQ(w.worst_following_error_stopped_by_cause_m[static_cast<std::size_t>(StopCause::kSideBeam)],
                   (0.6 + 0.1) / 2);
  EXPECT_EQ(parts[static_cast<std::size_t>(RobotMode::kAvoiding)], 0.0);
}

}  // namespace
}  // namespace swarmcare::metrics
