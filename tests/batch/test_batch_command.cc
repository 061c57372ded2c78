// `swarmcare batch` (services/cli batch_command): scenario sources, the per-seed runs, the
// summary's independence of thread count and timing, the replay files, the exit status.
#include <gtest/gtest.h>
#include <google/protobuf/util/message_differencer.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <fstream>
#include <sstream>

#include "batch_command.h"
#include "swarmcare/metrics/batch.h"
#include "swarmcare/report/report.h"
#include "swarmcare/scenario/family.h"

namespace swarmcare::cli {
namespace {

// Short runs keep the suite within seconds: the determinism holds from the first tick on.
constexpr double kShortRunS = 2.0;

std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / ("batch-test-" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

struct BatchOutput {
  int exit_code = -1;
  std::string out;
  nlohmann::json json;
};

BatchOutput RunCommand(BatchOptions options, const std::string& dir_name) {
  options.out_dir = FreshDir(dir_name).string();
  options.progress = "none";
  std::ostringstream out, err;
  BatchOutput result;
  result.exit_code = RunBatch(options, out, err);
  result.out = out.str();
  if (std::filesystem::exists(std::filesystem::path(options.out_dir) / "batch.json"))
    result.json = ReadJson(std::filesystem::path(options.out_dir) / "batch.json");
  return result;
}

TEST(BatchSource, TellsFamiliesFromScenarios) {
  const ScenarioSource h_family = ScenarioSource::Load("built-in:h_family");
  EXPECT_TRUE(h_family.is_family());
  EXPECT_EQ(h_family.name(), "h_family");
  EXPECT_EQ(h_family.ForSeed(7).scenario.name(), "h_family-7");
  EXPECT_EQ(h_family.ForSeed(7).scenario.run().seed(), 7u);
  const ScenarioSource a = ScenarioSource::Load("built-in:a");
  EXPECT_FALSE(a.is_family());
  // A scenario's seed is applied to the run (noise), the scenario itself is the same.
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a.ForSeed(1).scenario, a.ForSeed(2).scenario));
  // Files: by header, and without one by what they parse as.
  const std::filesystem::path dir = FreshDir("source");
  std::filesystem::create_directories(dir);
  const std::string family_text(scenario::BuiltInText("f_family.pbtxt"));
  const std::string body = family_text.substr(family_text.find("\nname:") + 1);
  std::ofstream(dir / "headerless_family.pbtxt") << body;
  EXPECT_TRUE(ScenarioSource::Load((dir / "headerless_family.pbtxt").string()).is_family());
  std::ofstream(dir / "broken.pbtxt") << "name: \"x\"\nno_such_field: 1\n";
  try {
    ScenarioSource::Load((dir / "broken.pbtxt").string());
    ADD_FAILURE() << "a file that is neither loaded";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("neither a Scenario nor a ScenarioFamily"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ScenarioSource::Load((dir / "missing.pbtxt").string()), config::ConfigError);
}

// The required determinism: the same handful of seeds gives the same per-run metrics and summary
// on one thread and on two, and twice in a row.
TEST(BatchCommand, SummaryIsIdenticalBetweenRunsAndBetweenOneAndTwoJobs) {
  BatchOptions options;
  options.scenario = "built-in:h_family";
  options.seeds = 3;
  options.first_seed = 11;
  options.duration_s = kShortRunS;
  options.jobs = 1;
  const BatchOutput one = RunCommand(options, "jobs1");
  options.jobs = 2;
  const BatchOutput two = RunCommand(options, "jobs2");
  const BatchOutput again = RunCommand(options, "jobs2-again");
  ASSERT_FALSE(one.json.is_null());
  ASSERT_FALSE(two.json.is_null());
  ASSERT_EQ(one.json["runs"].size(), 3u);
  for (const auto& r : one.json["runs"]) EXPECT_TRUE(r["ok"].get<bool>()) << r.dump();
  EXPECT_EQ(one.json["summary"], two.json["summary"]);
  EXPECT_EQ(one.json["runs"], two.json["runs"]);
  EXPECT_EQ(two.json["summary"], again.json["summary"]);
  EXPECT_EQ(two.json["runs"], again.json["runs"]);
  EXPECT_EQ(one.json["summary"]["runs"].get<int>(), 3);
  // The printed summary differs only in the output folder named at its end.
  auto without_paths = [](const std::string& text) { return text.substr(0, text.find("replay a seed")); };
  EXPECT_EQ(without_paths(one.out), without_paths(two.out));
  EXPECT_EQ(one.exit_code, two.exit_code);
  // Different seeds are different runs (the family varies the walk): not all metrics equal.
  const auto& runs = one.json["runs"];
  EXPECT_NE(runs[0]["metrics"]["robots"], runs[1]["metrics"]["robots"]);
}

// Rendering only the pixels the perception reads (the default) changes no run: the same seeds of
// the busiest family give the same per-run metrics with full frames. 6 s: past the first robot
// stops and passers-by in view (seed 11, 2 s, already differs from seed 12).
TEST(BatchCommand, PerceivedPixelsAndFullFramesGiveTheSameRuns) {
  BatchOptions options;
  options.scenario = "built-in:h_family";
  options.seeds = 2;
  options.first_seed = 11;
  options.duration_s = 6.0;
  options.jobs = 2;
  const BatchOutput perceived = RunCommand(options, "perceived-pixels");
  options.full_frames = true;
  const BatchOutput full = RunCommand(options, "full-frames");
  ASSERT_FALSE(perceived.json.is_null());
  ASSERT_FALSE(full.json.is_null());
  ASSERT_EQ(perceived.json["runs"].size(), 2u);
  for (const auto& r : perceived.json["runs"]) EXPECT_TRUE(r["ok"].get<bool>()) << r.dump();
  EXPECT_EQ(perceived.json["runs"], full.json["runs"]);
  EXPECT_EQ(perceived.json["summary"], full.json["summary"]);
}

// Command lines found by fuzzing: a duration under one tick (it simulated nothing and passed),
// NaN, a negative first seed (it wrapped round to 2^64 - 5), and seeds past the largest.
TEST(BatchCommand, BadDurationsAndSeedRangesAreRefused) {
  auto parses = [](std::vector<std::string> args) {
    CLI::App app;
    BatchOptions options;
    AddBatchOptions(&app, &options);
    std::reverse(args.begin(), args.end());
    try {
      app.parse(args);
      return true;
    } catch (const CLI::ParseError&) {
      return false;
    }
  };
  EXPECT_TRUE(parses({"--scenario", "built-in:h", "--duration", "0.01"}));
  EXPECT_FALSE(parses({"--scenario", "built-in:h", "--duration", "1e-9"}));
  EXPECT_FALSE(parses({"--scenario", "built-in:h", "--duration", "nan"}));
  EXPECT_FALSE(parses({"--scenario", "built-in:h", "--first-seed", "-5"}));
  BatchOptions options;
  options.scenario = "built-in:h";
  options.first_seed = std::numeric_limits<std::uint64_t>::max();
  options.seeds = 2;
  const BatchOutput past = RunCommand(options, "seeds-past-the-largest");
  EXPECT_EQ(past.exit_code, 2);
  EXPECT_TRUE(past.json.is_null()) << "nothing ran";
}

TEST(BatchCommand, WorstSeedsComeWithAReplayableScenarioFile) {
  BatchOptions options;
  options.scenario = "built-in:g_family";
  options.seeds = 2;
  options.first_seed = 3;
  options.duration_s = 1.0;
  options.worst = 2;
  options.jobs = 2;
  const BatchOutput result = RunCommand(options, "replay");
  ASSERT_FALSE(result.json.is_null());
  ASSERT_EQ(result.json["replay"].size(), 2u);
  const ScenarioSource family = ScenarioSource::Load("built-in:g_family");
  for (const auto& replay : result.json["replay"]) {
    const std::uint64_t seed = replay["seed"].get<std::uint64_t>();
    const std::string command = replay["command"].get<std::string>();
    EXPECT_NE(result.out.find(command), std::string::npos);
    EXPECT_NE(command.find("--seed " + std::to_string(seed)), std::string::npos);
    EXPECT_NE(command.find("--duration 1"), std::string::npos);
    // The file the command names loads as the very scenario the batch ran (robot configuration
    // aside, which it names by absolute path).
    const std::string prefix = "--scenario ";
    const std::size_t at = command.find(prefix) + prefix.size();
    const std::string file = command.substr(at, command.find(' ', at) - at);
    scenario::LoadedScenario replayed = scenario::LoadScenario(file);
    scenario::LoadedScenario ran = family.ForSeed(seed);
    EXPECT_EQ(std::filesystem::canonical(replayed.robot_config_path),
              std::filesystem::canonical(ran.robot_config_path));
    replayed.scenario.mutable_team()->clear_robot_config();
    ran.scenario.mutable_team()->clear_robot_config();
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(replayed.scenario, ran.scenario))
        << "seed " << seed;
  }
}

TEST(BatchCommand, ExitStatusFollowsTheCriteria) {
  // Setup a for 1 s: the robots stay behind the person at their slots, every criterion holds.
  BatchOptions options;
  options.scenario = "built-in:a";
  options.seeds = 2;
  options.duration_s = 1.0;
  const BatchOutput pass = RunCommand(options, "pass");
  EXPECT_EQ(pass.exit_code, 0) << pass.out;
  EXPECT_EQ(pass.json["summary"]["passed_runs"].get<int>(), 2);
  EXPECT_NE(pass.out.find("swarmcare run --scenario built-in:a --seed 1 --duration 1"), std::string::npos)
      << pass.out;

  // The same with a criterion nobody meets: a clearance of 5 m to the person.
  const std::filesystem::path dir = FreshDir("strict-scenario");
  std::filesystem::create_directories(dir);
  std::string text(scenario::BuiltInText("a.pbtxt"));
  const std::string key = "min_clearance_to_person_m: 0.3";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "min_clearance_to_person_m: 5.0");
  // (a.pbtxt names no robot configuration: the default one, wherever the copy lives)
  const std::filesystem::path strict = dir / "strict.pbtxt";
  std::ofstream(strict) << text;
  options.scenario = strict.string();
  const BatchOutput fail = RunCommand(options, "fail");
  EXPECT_EQ(fail.exit_code, 1) << fail.out;
  EXPECT_EQ(fail.json["summary"]["passed_runs"].get<int>(), 0);
  EXPECT_NE(fail.out.find("fails min_clearance_to_person_m"), std::string::npos) << fail.out;

  options.scenario = (dir / "missing.pbtxt").string();
  EXPECT_EQ(RunCommand(options, "missing").exit_code, 2);
}

}  // namespace
}  // namespace swarmcare::cli
