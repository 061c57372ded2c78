// Scenario files: the shipped setups load and match paper-setups.md, broken files are rejected
// with a message naming the file and the field (tests/scenario/broken/*.pbtxt, first line
// "# expect: <message part>"), the conversion to world types, and the randomized families
// (deterministic per seed, valid for many seeds, tables never blocking the person's walk).
#include <gtest/gtest.h>
#include <google/protobuf/util/message_differencer.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "swarmcare/testing/broken_corpus.h"
#include "swarmcare/config/robot_config.h"
#include "swarmcare/scenario/family.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/scenario/simulation_setup.h"
#include "swarmcare/world/contacts.h"
#include "swarmcare/world/example_scenes.h"
#include "swarmcare/world/geometry.h"

namespace swarmcare::scenario {
namespace {

using google::protobuf::util::MessageDifferencer;

const std::string kPaperDir = SWARMCARE_PAPER_SCENARIO_DIR;

Vec2 V(const Point& p) { return {p.x_m(), p.y_m()}; }

world::Primitive Footprint(const world::TableSpec& t) {
  world::Primitive p;
  p.shape = world::ShapeType::kRectangle;
  p.a = t.centre_m;
  p.axis = {std::cos(t.yaw_rad), std::sin(t.yaw_rad)};
  p.half_length_m = 0.5 * t.length_m;
  p.half_width_m = 0.5 * t.width_m;
  return p;
}

double FootprintDistance(const world::Primitive& a, const world::Primitive& b) {
  Vec2 ca[4], cb[4];
  world::RectangleCorners(a, ca);
  world::RectangleCorners(b, cb);
  double d = 1e9;
  for (int i = 0; i < 4; ++i) {
    d = std::min(d, world::SegmentPrimitiveDistance(ca[i], ca[(i + 1) % 4], b));
    d = std::min(d, world::SegmentPrimitiveDistance(cb[i], cb[(i + 1) % 4], a));
  }
  return d;
}

TEST(Scenario, EveryShippedFileLoads) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kPaperDir)) {
    if (entry.path().extension() != ".pbtxt") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    try {
      if (entry.path().stem().string().ends_with("_family")) (void)LoadFamily(entry.path().string());
      else (void)LoadScenario(entry.path().string());
    } catch (const config::ConfigError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_EQ(files, 11);  // a … h and three families
}

TEST(Scenario, BuiltInSetupsEqualTheShippedFiles) {
  for (const std::string& id : BuiltInIds()) {
    SCOPED_TRACE(id);
    const LoadedScenario built_in = BuiltIn(id);
    const LoadedScenario file = LoadScenario(kPaperDir + "/" + id + ".pbtxt");
    EXPECT_TRUE(MessageDifferencer::Equals(built_in.scenario, file.scenario));
    EXPECT_EQ(built_in.robot_config_path, config::DefaultRobotConfigPath());
  }
  EXPECT_THROW(BuiltIn("z"), std::invalid_argument);
  EXPECT_THROW(BuiltInFamily("a"), std::invalid_argument);
}

// paper-setups.md: the home, the person, the team and each setup's obstacles and passers-by.
TEST(Scenario, ShippedSetupsFollowPaperSetups) {
  const std::map<std::string, std::pair<int, int>> tables_and_passers = {
      {"a", {0, 0}}, {"b", {0, 0}}, {"c", {6, 0}}, {"d", {1, 0}},
      {"e", {2, 0}}, {"f", {3, 1}}, {"g", {4, 2}}, {"h", {5, 3}}};
  for (const std::string& id : BuiltInIds()) {
    SCOPED_TRACE(id);
    const LoadedScenario loaded = BuiltIn(id);
    const Scenario& s = loaded.scenario;
    const SimulationSetup setup = ToSimulationSetup(loaded);
    EXPECT_EQ(s.room().walls_size(), 6);
    EXPECT_EQ(s.tables_size(), tables_and_passers.at(id).first);
    EXPECT_EQ(s.passers_by_size(), tables_and_passers.at(id).second);
    EXPECT_DOUBLE_EQ(setup.person.radius_m, 0.25);
    EXPECT_DOUBLE_EQ(setup.person.walk.speed_mps, 0.5);
    EXPECT_DOUBLE_EQ(setup.rfid.person_sigma_m, 0.05);
    EXPECT_DOUBLE_EQ(setup.robot_radius_m, 0.2);
    for (const world::PedestrianSpec& p : setup.passers_by) {
      EXPECT_GE(p.desired_speed_mps, 0.8);
      EXPECT_LE(p.desired_speed_mps, 1.2);
      EXPECT_DOUBLE_EQ(p.radius_m, 0.25);
    }
    // Robots 1 m and 2 m behind the person, facing its initial heading.
    ASSERT_EQ(setup.robot_start_poses.size(), 2u);
    const Vec2 heading{std::cos(setup.person.start_heading_rad), std::sin(setup.person.start_heading_rad)};
    for (int k = 0; k < 2; ++k) {
      const Pose2D& r = setup.robot_start_poses[static_cast<std::size_t>(k)];
      const Vec2 expected = setup.person.start_m - (k + 1.0) * heading;
      EXPECT_NEAR(r.x_m, expected.x, 1e-12);
      EXPECT_NEAR(r.y_m, expected.y, 1e-12);
      EXPECT_NEAR(r.heading_rad, setup.person.start_heading_rad, 1e-12);
    }
  }
  // c: two rows of three dining tables with an aisle 1.4 m wide between them.
  const SimulationSetup c = ToSimulationSetup(BuiltIn("c"));
  double lower_top = -1e9, upper_bottom = 1e9;
  for (const world::TableSpec& t : c.scene.tables) {
    EXPECT_FALSE(t.solid);
    EXPECT_DOUBLE_EQ(t.height_m, 0.75);
    Vec2 corners[4];
    world::RectangleCorners(Footprint(t), corners);
    for (const Vec2& q : corners) {
      if (t.centre_m.y < 3.0) lower_top = std::max(lower_top, q.y);
      else upper_bottom = std::min(upper_bottom, q.y);
    }
  }
  EXPECT_NEAR(upper_bottom - lower_top, 1.4, 1e-9);
  // d and e: low tables (0.3 m, solid) lying across the straight path; e's 1.5 m apart along it.
  for (const char* id : {"d", "e"}) {
    const SimulationSetup s = ToSimulationSetup(BuiltIn(id));
    for (const world::TableSpec& t : s.scene.tables) {
      EXPECT_TRUE(t.solid);
      EXPECT_DOUBLE_EQ(t.height_m, 0.3);
      EXPECT_LT(world::SegmentPrimitiveDistance(s.person.path_m.front(), s.person.path_m.back(), Footprint(t)),
                1e-12);
    }
  }
  const SimulationSetup e = ToSimulationSetup(BuiltIn("e"));
  EXPECT_NEAR(std::abs(e.scene.tables[0].centre_m.x - e.scene.tables[1].centre_m.x), 1.5, 1e-12);
  // Durations of f, g, h and h's tables equal the world's reference scene.
  EXPECT_DOUBLE_EQ(ToSimulationSetup(BuiltIn("f")).duration_s, 60.0);
  EXPECT_DOUBLE_EQ(ToSimulationSetup(BuiltIn("g")).duration_s, 90.0);
  const SimulationSetup h = ToSimulationSetup(BuiltIn("h"));
  EXPECT_DOUBLE_EQ(h.duration_s, 120.0);
  const world::SceneDescription reference = world::SetupHDescription();
  ASSERT_EQ(h.scene.tables.size(), reference.tables.size());
  for (std::size_t i = 0; i < reference.tables.size(); ++i) {
    EXPECT_NEAR(h.scene.tables[i].centre_m.x, reference.tables[i].centre_m.x, 1e-12);
    EXPECT_NEAR(h.scene.tables[i].centre_m.y, reference.tables[i].centre_m.y, 1e-12);
    EXPECT_NEAR(h.scene.tables[i].yaw_rad, reference.tables[i].yaw_rad, 1e-12);
    EXPECT_EQ(h.scene.tables[i].solid, reference.tables[i].solid);
  }
}

TEST(Scenario, EveryBrokenFileIsRejectedWithItsMessage) {
  const int files = testing::ExpectEveryFileRejected(
      SWARMCARE_BROKEN_SCENARIO_DIR, [](const std::string& path) { LoadScenario(path); });
  EXPECT_GE(files, 25);
}

TEST(Scenario, AllProblemsAreReportedAtOnce) {
  std::string text(BuiltInText("d.pbtxt"));
  const std::string team = "team {\n";
  text.insert(text.find(team) + team.size(),
              "robots { position { x_m: 2.5 y_m: 3.0 } heading_deg: 0 }"
              " robots { position { x_m: 2.6 y_m: 3.0 } heading_deg: 0 }\n");
  try {
    ParseScenario(text, "two-problems.pbtxt");
    FAIL() << "accepted";
  } catch (const config::ConfigError& e) {
    // Robot 0 inside the low table and robot 1 overlapping robot 0 (and the table).
    EXPECT_GE(e.problems().size(), 2u) << e.what();
    EXPECT_NE(std::string(e.what()).find("team.robots[0]: starts inside tables[0] (low)"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("team.robots[1]: overlaps robot 0"), std::string::npos);
  }
}

TEST(Scenario, RobotConfigIsResolvedRelativeToTheScenarioFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarmcare_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "robots");
  std::filesystem::copy_file(config::DefaultRobotConfigPath(), dir / "robots" / "mine.pbtxt",
                             std::filesystem::copy_options::overwrite_existing);
  std::string text(BuiltInText("a.pbtxt"));
  const std::string team = "team {\n";
  text.insert(text.find(team) + team.size(), "robot_config: \"robots/mine.pbtxt\"\n");
  { std::ofstream(dir / "a.pbtxt") << text; }
  const LoadedScenario loaded = LoadScenario((dir / "a.pbtxt").string());
  EXPECT_EQ(loaded.robot_config_path, (dir / "robots" / "mine.pbtxt").string());
  EXPECT_EQ(loaded.robot_config.name(), "swarmcare-default");
  std::filesystem::remove_all(dir);
}

TEST(Scenario, FormationSlots) {
  const std::vector<Vec2> column = FormationSlotOffsets(Team::COLUMN, 3, 1.0);
  EXPECT_NEAR(column[2].x, -3.0, 1e-12);
  EXPECT_NEAR(column[2].y, 0.0, 1e-12);
  // Wedge: followers on the arms of a 60° V behind the leader, 1 spacing from it, left then right.
  const std::vector<Vec2> wedge = FormationSlotOffsets(Team::WEDGE, 3, 1.0);
  EXPECT_NEAR(Norm(wedge[1] - wedge[0]), 1.0, 1e-12);
  EXPECT_NEAR(Norm(wedge[2] - wedge[0]), 1.0, 1e-12);
  EXPECT_GT(wedge[1].y, 0.0);
  EXPECT_LT(wedge[2].y, 0.0);
  EXPECT_NEAR(std::atan2(wedge[1].y - wedge[0].y, -(wedge[1].x - wedge[0].x)), std::numbers::pi / 6, 1e-12);
  const std::vector<Vec2> line = FormationSlotOffsets(Team::LINE_ABREAST, 5, 0.8);
  for (const Vec2& v : line) EXPECT_NEAR(v.x, -0.8, 1e-12);
  EXPECT_NEAR(line[3].y, 1.6, 1e-12);
  EXPECT_NEAR(line[4].y, -1.6, 1e-12);
  EXPECT_THROW(FormationSlotOffsets(Team::COLUMN, 0, 1.0), std::invalid_argument);
}

TEST(Scenario, SeedsAreDistinctPerStreamAndRobot) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL})
    for (SeedStream stream : {SeedStream::kPersonWalk, SeedStream::kSocialForce, SeedStream::kProximity,
                              SeedStream::kRfid, SeedStream::kEncoders, SeedStream::kKinect})
      for (int robot = 0; robot < 6; ++robot) seeds.insert(DeriveSeed(seed, stream, robot));
  EXPECT_EQ(seeds.size(), 3u * 6u * 6u);
  EXPECT_EQ(DeriveSeed(5, SeedStream::kRfid, 1), DeriveSeed(5, SeedStream::kRfid, 1));
}

// The setup drives the world library: setup a's person walks its loop 1 m from the walls; setup
// f's random walk is reproducible and never enters a table taller than 0.3 m.
TEST(Scenario, SetupDrivesTheWorldModels) {
  const SimulationSetup a = ToSimulationSetup(BuiltIn("a"));
  const world::Scene scene_a(a.scene);
  PersonMotion person_a(a, scene_a);
  double walked = 0.0;
  Vec2 last{person_a.pose().x_m, person_a.pose().y_m};
  for (int k = 0; k < 6000; ++k) {  // 60 s at 10 ms
    person_a.Step(scene_a, 0.01);
    const Vec2 p{person_a.pose().x_m, person_a.pose().y_m};
    walked += Norm(p - last);
    last = p;
    EXPECT_GE(p.x, 1.0 - 0.05);
    EXPECT_LE(p.x, 4.0 + 0.05);
    EXPECT_GE(p.y, 1.0 - 0.05);
    EXPECT_LE(p.y, 5.0 + 0.05);
  }
  EXPECT_NEAR(walked, 0.5 * 60.0, 2.0);  // 0.5 m/s, slower only in the corners
  EXPECT_FALSE(person_a.arrived());       // a loop never ends

  const SimulationSetup f = ToSimulationSetup(BuiltIn("f"));
  EXPECT_TRUE(f.person.random_walk);
  const world::Scene scene_f(f.scene);
  PersonMotion first(f, scene_f), second(f, scene_f);
  for (int k = 0; k < 3000; ++k) {
    first.Step(scene_f, 0.01);
    second.Step(scene_f, 0.01);
    const world::BodyDisc body{{first.pose().x_m, first.pose().y_m}, f.person.radius_m, 0.3, 1.7, -1};
    ASSERT_FALSE(world::InCollision(scene_f, body)) << "t = " << k * 0.01;
  }
  EXPECT_EQ(first.pose().x_m, second.pose().x_m);
  EXPECT_EQ(first.pose().y_m, second.pose().y_m);
  // The person sees her escort unless the file says otherwise.
  EXPECT_TRUE(f.person.walk.robots.enabled);
  EXPECT_DOUBLE_EQ(f.person.walk.robots.clearance_m, 0.45);
  EXPECT_DOUBLE_EQ(f.person.walk.body_radius_m, f.person.radius_m);
  LoadedScenario inattentive = BuiltIn("f");
  inattentive.scenario.mutable_person()->set_inattentive(true);
  inattentive.scenario.mutable_person()->set_robot_clearance_m(0.6);
  inattentive.scenario.mutable_person()->set_radius_m(0.3);
  inattentive.scenario.mutable_person()->set_step_over_height_m(0.2);
  const SimulationSetup f_inattentive = ToSimulationSetup(inattentive);
  EXPECT_FALSE(f_inattentive.person.walk.robots.enabled);
  EXPECT_DOUBLE_EQ(f_inattentive.person.walk.robots.clearance_m, 0.6);
  EXPECT_DOUBLE_EQ(f_inattentive.person.walk.body_radius_m, 0.3);
  EXPECT_DOUBLE_EQ(f_inattentive.person.walk.robots.step_over_height_m, 0.2);

  // Passers-by become social-force agents; sensors take the robot configuration's layout.
  const SimulationSetup h = ToSimulationSetup(BuiltIn("h"));
  world::Scene scene_h(h.scene);
  world::SocialForceModel passers(h.social_force, h.social_force_seed);
  for (const world::PedestrianSpec& spec : h.passers_by) passers.AddPedestrian(&scene_h, spec);
  EXPECT_EQ(passers.size(), 3);
  const config::RobotConfig rc = config::LoadRobotConfig(config::DefaultRobotConfigPath());
  EXPECT_DOUBLE_EQ(h.proximity.max_range_m, rc.proximity().range_max_m());
  EXPECT_DOUBLE_EQ(h.proximity.layout[0].x_m, rc.body().half_track_m());
  EXPECT_NO_THROW(world::ValidateKinectModel(h.kinect));
  EXPECT_EQ(h.kinect.width, 640);
  const metrics::RecordingInfo info = RecordingInfoOf(h);
  EXPECT_EQ(info.robot_count, 2);
  EXPECT_EQ(info.passer_by_count, 3);
  ASSERT_TRUE(h.criteria.max_robot_caused_collisions.has_value());
  EXPECT_EQ(*h.criteria.max_robot_caused_collisions, 0);
  EXPECT_DOUBLE_EQ(*h.criteria.min_clearance_to_person_m, 0.3);
  EXPECT_FALSE(h.criteria.max_ripple_rms_m.has_value());
}

// ScenarioWorld: every body in the scene, people moving deterministically, robots where the
// simulator puts them, and ground-truth snapshots for the metrics.
TEST(Scenario, ScenarioWorldHoldsEveryBodyAndIsDeterministic) {
  const SimulationSetup h = ToSimulationSetup(BuiltIn("h"));
  ScenarioWorld first(h), second(h);
  EXPECT_EQ(first.scene().body_count(), 6 + 5 + 1 + 2 + 3);
  EXPECT_EQ(first.scene().body_kind(first.person_body_id()), world::BodyKind::kPerson);
  ASSERT_EQ(first.robot_body_ids().size(), 2u);
  EXPECT_EQ(first.scene().body_kind(first.robot_body_ids()[1]), world::BodyKind::kRobot);
  for (int k = 0; k < 1000; ++k) {  // 10 s; the robots stand at their starts
    first.StepPeople(0.01);
    second.StepPeople(0.01);
  }
  first.SetRobotState(0, {3.0, 3.0, 0.5}, 0.4);
  second.SetRobotState(0, {3.0, 3.0, 0.5}, 0.4);
  EXPECT_NEAR(first.scene().Cylinder(first.robot_body_ids()[0]).velocity_mps.x, 0.4 * std::cos(0.5), 1e-12);
  const metrics::Sample a = first.Snapshot(10.0, std::vector<metrics::RobotSample>(2));
  const metrics::Sample b = second.Snapshot(10.0, std::vector<metrics::RobotSample>(2));
  ASSERT_EQ(a.passers_by.size(), 3u);
  for (std::size_t p = 0; p < 3; ++p) {
    EXPECT_EQ(a.passers_by[p].position_m.x, b.passers_by[p].position_m.x);
    EXPECT_EQ(a.passers_by[p].position_m.y, b.passers_by[p].position_m.y);
  }
  EXPECT_EQ(a.person.x_m, b.person.x_m);
  EXPECT_DOUBLE_EQ(a.robots[0].pose.x_m, 3.0);
  EXPECT_DOUBLE_EQ(a.robots[0].speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(a.robots[1].pose.x_m, h.robot_start_poses[1].x_m);
  // The person walked (0.5 m/s, slower in turns) and the passers-by moved.
  EXPECT_GT(Norm(Vec2{a.person.x_m, a.person.y_m} - h.person.start_m), 1.0);
  EXPECT_GT(Norm(a.passers_by[0].position_m - h.passers_by[0].start_m), 2.0);
  EXPECT_THROW(first.SetRobotState(2, {}, 0.0), std::out_of_range);
  EXPECT_THROW(first.Snapshot(0.0, {}), std::invalid_argument);
}

// Slots from the formation: the leader 1 m behind the person, the follower 1 m behind the leader
// (COLUMN, spacing 1); a follower 0.3 m to the side of its slot has a 0.3 m following error.
TEST(Scenario, FormationSlotsFillARecording) {
  const SimulationSetup d = ToSimulationSetup(BuiltIn("d"));
  metrics::Recording rec;
  rec.info = RecordingInfoOf(d);
  for (int k = 0; k < 10; ++k) {
    metrics::Sample s;
    s.time_s = 0.1 * k;
    s.person = {7.5 - 0.05 * k, 3.0, std::numbers::pi};  // walking −x
    metrics::RobotSample leader, follower;
    leader.role = metrics::RobotRole::kLeader;
    leader.target = metrics::kTargetPerson;
    leader.pose = {s.person.x_m + 1.0, 3.0, std::numbers::pi};
    follower.role = metrics::RobotRole::kFollower;
    follower.target = 0;
    follower.pose = {s.person.x_m + 2.0, 3.3, std::numbers::pi};
    s.robots = {leader, follower};
    rec.samples.push_back(s);
  }
  rec.samples[5].robots[1].has_slot = true;  // a recorded slot is kept
  rec.samples[5].robots[1].slot_m = {100.0, 100.0};
  FillFormationSlots(d, &rec);
  const metrics::RobotSample& l = rec.samples[3].robots[0];
  const metrics::RobotSample& f = rec.samples[3].robots[1];
  ASSERT_TRUE(l.has_slot && f.has_slot);
  EXPECT_NEAR(Norm(Vec2{l.pose.x_m, l.pose.y_m} - l.slot_m), 0.0, 1e-12);
  EXPECT_NEAR(Norm(Vec2{f.pose.x_m, f.pose.y_m} - f.slot_m), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(rec.samples[5].robots[1].slot_m.x, 100.0);
  // The wedge: follower 1 on the leader's left arm, i.e. to the person's left behind the leader.
  SimulationSetup wedge = d;
  wedge.formation = Team::WEDGE;
  metrics::Recording w = rec;
  for (metrics::Sample& s : w.samples)
    for (metrics::RobotSample& r : s.robots) r.has_slot = false;
  FillFormationSlots(wedge, &w);
  const Vec2 slot = w.samples[0].robots[1].slot_m;
  EXPECT_NEAR(slot.x, 7.5 + 1.0 + std::sqrt(3.0) / 2.0, 1e-12);  // behind the leader (−x walk)
  EXPECT_NEAR(slot.y, 3.0 - 0.5, 1e-12);                           // left of a −x walker is −y
}

// Trail slots at a corner (COLUMN, spacing 1). The person walks an L at 0.05 m per sample:
// (1,1) → (4,1) heading +x, then (4,1) → (4,4) heading +y; the leader drives the same L 1 m of
// path behind, the follower 2 m behind:
//
//        y ^       person (4, 1.5)
//          |         |
//    (1,1) +---------+ (4,1)     leader slot = (3.5, 1): 1 m back along the L (round the corner)
//                    |           rigid offset in the person's frame would be (4, 0.5)
//
// Every robot sits on its slot (error 0); a leader put on the rigid offset point instead is
// √0.5 m from its slot; before the walk the slot lies 1 m behind the start, where the leader starts.
TEST(Scenario, FormationSlotsFollowTheTargetsTrailRoundACorner) {
  const SimulationSetup d = ToSimulationSetup(BuiltIn("d"));
  auto on_l = [](double arc_m) {  // a point of the L (extended backwards along −x before the start)
    if (arc_m <= 3.0) return Pose2D{1.0 + arc_m, 1.0, 0.0};
    return Pose2D{4.0, 1.0 + (arc_m - 3.0), std::numbers::pi / 2.0};
  };
  metrics::Recording rec;
  rec.info = RecordingInfoOf(d);
  for (int k = 0; k <= 90; ++k) {
    const double arc = 0.05 * k;
    metrics::Sample s;
    s.time_s = 0.1 * k;
    s.person = on_l(arc);
    metrics::RobotSample leader, follower;
    leader.role = metrics::RobotRole::kLeader;
    leader.target = metrics::kTargetPerson;
    leader.pose = on_l(arc - 1.0);
    follower.role = metrics::RobotRole::kFollower;
    follower.target = 0;
    follower.pose = on_l(arc - 2.0);
    s.robots = {leader, follower};
    rec.samples.push_back(s);
  }
  metrics::Recording displaced = rec;
  FillFormationSlots(d, &rec);
  for (const metrics::Sample& s : rec.samples)
    for (const metrics::RobotSample& r : s.robots) {
      ASSERT_TRUE(r.has_slot) << "t = " << s.time_s;
      EXPECT_NEAR(Norm(Vec2{r.pose.x_m, r.pose.y_m} - r.slot_m), 0.0, 1e-9) << "t = " << s.time_s;
    }
  EXPECT_NEAR(rec.samples[0].robots[0].slot_m.x, 0.0, 1e-12);  // 1 m behind the start (1, 1)
  EXPECT_NEAR(rec.samples[0].robots[1].slot_m.x, -1.0, 1e-12);
  // Person at (4, 1.5): the leader's slot is round the corner on the person's path.
  const metrics::Sample& at = rec.samples[70];
  EXPECT_NEAR(at.person.y_m, 1.5, 1e-9);
  EXPECT_NEAR(at.robots[0].slot_m.x, 3.5, 1e-9);
  EXPECT_NEAR(at.robots[0].slot_m.y, 1.0, 1e-9);
  // Person at (4, 2.5), leader at (4, 1.5): the follower's slot is 1 m back along the leader's path.
  EXPECT_NEAR(rec.samples[90].robots[1].slot_m.x, 3.5, 1e-9);
  EXPECT_NEAR(rec.samples[90].robots[1].slot_m.y, 1.0, 1e-9);
  // A leader on the rigid offset (4, 0.5) instead: √0.5 m from its trail slot.
  displaced.samples[70].robots[0].pose = {4.0, 0.5, std::numbers::pi / 2.0};
  FillFormationSlots(d, &displaced);
  const metrics::RobotSample& off = displaced.samples[70].robots[0];
  EXPECT_NEAR(Norm(Vec2{off.pose.x_m, off.pose.y_m} - off.slot_m), std::sqrt(0.5), 1e-9);
}

TEST(ScenarioFamily, SameSeedSameScenarioOtherSeedOther) {
  for (const char* id : {"f", "g", "h"}) {
    SCOPED_TRACE(id);
    const LoadedFamily family = BuiltInFamily(id);
    const LoadedScenario once = Instantiate(family, 42);
    const LoadedScenario again = Instantiate(family, 42);
    const LoadedScenario other = Instantiate(family, 43);
    EXPECT_TRUE(MessageDifferencer::Equals(once.scenario, again.scenario));
    EXPECT_FALSE(MessageDifferencer::Equals(once.scenario, other.scenario));
    EXPECT_EQ(once.scenario.run().seed(), 42u);
    // The family file on disk gives the same scenario as the built-in one.
    const LoadedFamily from_file = LoadFamily(kPaperDir + "/" + std::string(id) + "_family.pbtxt");
    EXPECT_TRUE(MessageDifferencer::Equals(Instantiate(from_file, 42).scenario, once.scenario));
  }
}

// 200 seeds per family: every scenario validates, the tables keep their gaps (walls, doorway,
// each other, the starts), the walk never goes through a wall or a tall table and is long enough,
// and a crossing passer-by's beat crosses a leg of the walk.
TEST(ScenarioFamily, TwoHundredSeedsEachAreValid) {
  for (const char* id : {"f", "g", "h"}) {
    SCOPED_TRACE(id);
    const LoadedFamily family = BuiltInFamily(id);
    const TablePlacement& tp = family.family.tables();
    const PasserByPlacement& pp = family.family.passers_by();
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
      SCOPED_TRACE(seed);
      const LoadedScenario drawn = Instantiate(family, seed);
      const Scenario& s = drawn.scenario;
      EXPECT_NO_THROW(FromMessage(s, "drawn"));  // validates again, independently
      EXPECT_EQ(s.tables_size(), tp.dining_count() + tp.low_count());
      EXPECT_EQ(s.passers_by_size(), pp.count());
      const SimulationSetup setup = ToSimulationSetup(drawn);
      const world::Scene scene(setup.scene);
      std::vector<world::Primitive> feet;
      for (const world::TableSpec& t : setup.scene.tables) feet.push_back(Footprint(t));
      for (std::size_t i = 0; i < feet.size(); ++i) {
        for (const world::WallSpec& w : setup.scene.walls)
          EXPECT_GE(world::SegmentPrimitiveDistance(w.a_m, w.b_m, feet[i]), tp.min_gap_to_walls_m() - 1e-9);
        for (std::size_t j = 0; j < i; ++j)
          EXPECT_GE(FootprintDistance(feet[i], feet[j]), tp.min_gap_between_m() - 1e-9);
        for (const Area& keep : tp.keep_out()) {
          const Vec2 c = feet[i].a;
          const bool centre_inside = c.x > keep.min().x_m() && c.x < keep.max().x_m() &&
                                     c.y > keep.min().y_m() && c.y < keep.max().y_m();
          EXPECT_FALSE(centre_inside);
        }
        for (const Pose2D& r : setup.robot_start_poses)
          EXPECT_GE(world::SignedDistance({r.x_m, r.y_m}, feet[i]) - setup.robot_radius_m,
                    tp.min_gap_to_start_m() - 1e-9);
      }
      // The walk: explicit, long enough, legs clear of walls and tables taller than 0.3 m.
      ASSERT_FALSE(setup.person.random_walk);
      double length = 0.0;
      for (std::size_t k = 0; k + 1 < setup.person.path_m.size(); ++k) {
        const Vec2 a = setup.person.path_m[k], b = setup.person.path_m[k + 1];
        length += Norm(b - a);
        for (const world::Primitive& q : scene.primitives()) {
          if (q.kind != world::BodyKind::kWall && q.z_max_m <= 0.3) continue;
          EXPECT_GE(world::SegmentPrimitiveDistance(a, b, q), setup.person.radius_m);
        }
      }
      EXPECT_GE(length, setup.person.walk.speed_mps * setup.duration_s);
      // Passers-by: speeds in range, the first crossing_count cross a leg of the walk.
      for (int p = 0; p < s.passers_by_size(); ++p) {
        const PasserBy& pb = s.passers_by(p);
        EXPECT_GE(pb.speed_mps(), pp.min_speed_mps());
        EXPECT_LE(pb.speed_mps(), pp.max_speed_mps());
        EXPECT_EQ(pb.inattentive(), p < pp.inattentive_count());
        if (p < pp.crossing_count()) {
          bool crosses = false;
          for (std::size_t k = 0; k + 1 < setup.person.path_m.size(); ++k)
            crosses = crosses || world::SegmentSegmentDistance(V(pb.start()), V(pb.waypoints(0)),
                                                               setup.person.path_m[k],
                                                               setup.person.path_m[k + 1]) < 1e-9;
          EXPECT_TRUE(crosses);
        }
      }
    }
  }
}

}  // namespace
}  // namespace swarmcare::scenario
