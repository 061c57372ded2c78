// Loading and validating robot configurations: the shipped default, and a corpus of broken files
// (tests/config/broken/*.pbtxt), each of which names the message it must produce on its first
// line ("# expect: ...").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "swarmcare/config/robot_config.h"
#include "swarmcare/testing/broken_corpus.h"

namespace swarmcare::config {
namespace {

TEST(RobotConfig, ShippedDefaultLoadsAndConverts) {
  const RobotConfig c = LoadRobotConfig(DefaultRobotConfigPath());
  const control::ControllerParams p = ToControllerParams(c);
  EXPECT_DOUBLE_EQ(p.body.mass_kg, 10.0);
  EXPECT_DOUBLE_EQ(p.shape.d_max_m, 0.6);
  EXPECT_DOUBLE_EQ(p.control_period_s, 0.01);
  EXPECT_DOUBLE_EQ(p.following.heading_blend_radius_m, 0.15);  // schema default
  // No sensors listed: the paper's front-corner layout at (L, ±L).
  EXPECT_DOUBLE_EQ(p.proximity[0].x_m, p.body.half_track_m);
  EXPECT_DOUBLE_EQ(p.proximity[0].y_m, -p.body.half_track_m);
  EXPECT_DOUBLE_EQ(c.obstacle_memory().lifetime_s(), 0.0) << "the obstacle memory is off by default";
  EXPECT_DOUBLE_EQ(c.following().person_trail_half_window_s(), 0.5);
  EXPECT_DOUBLE_EQ(p.following.side_yield, 1.0);
  // The swept-path limit: on, with the schema's defaults and the body's radius.
  const RobotConfig schema_defaults;
  EXPECT_DOUBLE_EQ(p.swept_path.deceleration_mps2, 1.0);
  EXPECT_DOUBLE_EQ(p.swept_path.deceleration_mps2, schema_defaults.swept_path_limit().deceleration_mps2());
  EXPECT_DOUBLE_EQ(p.swept_path.memory_s, schema_defaults.swept_path_limit().memory_s());
  EXPECT_DOUBLE_EQ(p.swept_path.remember_within_m, schema_defaults.swept_path_limit().remember_within_m());
  EXPECT_DOUBLE_EQ(p.swept_path.max_memory_s, schema_defaults.swept_path_limit().max_memory_s());
  EXPECT_DOUBLE_EQ(p.swept_path.body_radius_m, c.body().body_radius_m());
}

TEST(RobotConfig, MissingFileIsAClearError) {
  try {
    LoadRobotConfig("/nonexistent/robot.pbtxt");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.pbtxt: cannot open file"), std::string::npos);
  }
}

// /dev/zero never ends: the read stops at the size cap with a clear error instead of taking all
// the memory (found by fuzzing the command line).
TEST(RobotConfig, AFileWithoutEndIsRefusedAtTheSizeCap) {
  try {
    LoadRobotConfig("/dev/zero");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: larger than 64 MiB"), std::string::npos) << e.what();
  }
}

TEST(RobotConfig, EveryBrokenFileIsRejectedWithItsMessage) {
  const int files = testing::ExpectEveryFileRejected(
      SWARMCARE_BROKEN_CONFIG_DIR, [](const std::string& path) { LoadRobotConfig(path); });
  EXPECT_GE(files, 29);
}

TEST(RobotConfig, AllProblemsAreReportedAtOnce) {
  const RobotConfig base = LoadRobotConfig(DefaultRobotConfigPath());
  RobotConfig c = base;
  c.mutable_body()->set_mass_kg(-1);
  c.mutable_limits()->set_max_speed_mps(0);
  const auto problems = ValidateRobotConfig(c, "test");
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("test: body.mass_kg"), std::string::npos);
  EXPECT_NE(problems[1].find("test: limits.max_speed_mps"), std::string::npos);
}

}  // namespace
}  // namespace swarmcare::config
