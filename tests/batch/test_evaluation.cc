// simulator::EvaluateTeam on short in-process lockstep runs of the paper's setup a (two robots
// behind a walking person, no obstacles): the ground truth becomes metrics with the scenario's
// formation slots and criteria.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "swarmcare/launcher/run.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/scenario/simulation_setup.h"
#include "swarmcare/simulator/evaluation.h"
#include "swarmcare/simulator/from_scenario.h"

namespace swarmcare {
namespace {

constexpr double kShortRunS = 3.0;

TEST(BatchEvaluateTeam, ShortRunOfSetupAGivesMetricsWithSlotsAndCriteria) {
  const scenario::LoadedScenario loaded = scenario::BuiltIn("a");
  simulator::SimulationSetup setup = simulator::FromScenario(loaded);
  setup.duration_s = kShortRunS;
  launcher::InProcessRun run(setup);
  const simulator::RunResult result = run.Run();
  ASSERT_EQ(result.outcome, simulator::RunResult::Outcome::kCompleted);

  const metrics::RunMetrics m = simulator::EvaluateTeam(run.simulator(), 0, loaded);
  // Recorded every 0.05 s for 3 s.
  EXPECT_NEAR(m.sample_count, kShortRunS / 0.05, 1.0);
  ASSERT_EQ(m.robots.size(), 2u);
  // The robots start on their column slots 1 m and 2 m behind the person and follow at 0.5 m/s:
  // in 3 s the slots (filled from the formation) stay within a few tens of cm of them.
  for (const metrics::RobotMetrics& r : m.robots) {
    EXPECT_TRUE(std::isfinite(r.mean_following_error_m));
    EXPECT_GE(r.max_following_error_m, r.mean_following_error_m);
    EXPECT_LT(r.mean_following_error_m, 0.3);
  }
  // Leader: 1 m centre distance at the start minus the radii (0.2 + 0.25) = 0.55 m; it never gets
  // closer than the criterion's 0.3 m, and never further than it started plus the person's lead.
  EXPECT_GT(m.robots[0].min_clearance_person_m, 0.3);
  EXPECT_LE(m.robots[0].min_clearance_person_m, 0.55 + 0.05);
  // The follower is a robot length further back.
  EXPECT_GT(m.robots[1].min_clearance_person_m, m.robots[0].min_clearance_person_m);
  EXPECT_TRUE(m.collisions.empty());
  // Setup a's criteria are all evaluated and hold.
  EXPECT_EQ(m.criteria.size(), 5u);
  for (const metrics::CriterionResult& c : m.criteria) EXPECT_TRUE(c.passed) << c.name;
  EXPECT_TRUE(m.passed);
  EXPECT_FALSE(m.series.time_s.empty());

  simulator::EvaluationOptions without_series;
  without_series.keep_time_series = false;
  const metrics::RunMetrics lean = simulator::EvaluateTeam(run.simulator(), 0, loaded, without_series);
  EXPECT_TRUE(lean.series.time_s.empty());
  EXPECT_EQ(lean.robots[1].mean_following_error_m, m.robots[1].mean_following_error_m);
}

TEST(BatchEvaluateTeam, StrictCriterionFailsTheRun) {
  const scenario::LoadedScenario loaded = scenario::BuiltIn("a");
  simulator::SimulationSetup setup = simulator::FromScenario(loaded);
  setup.duration_s = 1.0;
  launcher::InProcessRun run(setup);
  run.Run();
  scenario::SimulationSetup strict = scenario::ToSimulationSetup(loaded);
  // Nobody keeps 5 m from the person in a column 1 m behind it.
  strict.criteria.min_clearance_to_person_m = 5.0;
  const metrics::RunMetrics m = simulator::EvaluateTeam(run.simulator(), 0, strict);
  EXPECT_FALSE(m.passed);
  EXPECT_EQ(m.FirstFailure(), "min_clearance_to_person_m");
}

// (An empty recording cannot be made through the public API: the simulator records the start
// state when it is built.)
TEST(BatchEvaluateTeam, RejectsAMissingTeamAndAnotherTeamSize) {
  const scenario::LoadedScenario loaded = scenario::BuiltIn("a");
  simulator::SimulationSetup setup = simulator::FromScenario(loaded);
  setup.duration_s = 0.5;
  launcher::InProcessRun run(setup);
  run.Run();
  EXPECT_THROW(simulator::EvaluateTeam(run.simulator(), 1, loaded), std::out_of_range);
  scenario::SimulationSetup three = scenario::ToSimulationSetup(loaded);
  three.team_size = 3;
  EXPECT_THROW(simulator::EvaluateTeam(run.simulator(), 0, three), std::invalid_argument);
}

}  // namespace
}  // namespace swarmcare
