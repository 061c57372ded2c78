// `swarmcare stability`: reports, exit codes (0 stable, 1 unstable, 2 bad input, 3 no verdict),
// JSON, grid maps; through the command library and through the real executable.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "stability_command.h"

namespace swarmcare::cli {
namespace {

const std::string kData = SWARMCARE_CLI_DATA_DIR;

struct Result {
  int code;
  std::string out, err;
};

Result RunCommand(StabilityOptions o) {
  std::ostringstream out, err;
  const int code = RunStability(o, out, err);
  return {code, out.str(), err.str()};
}

TEST(StabilityCommand, DefaultConfigEnvelopeIsStable) {
  const Result r = RunCommand({});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ENVELOPE: 2880 stable, 0 unstable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Routh-Hurwitz"), std::string::npos);
}

TEST(StabilityCommand, UnstableConfigurationExitsWithOneAndShowsTheFailingCondition) {
  StabilityOptions o;
  o.config_path = kData + "/errata_example_cphi1.pbtxt";
  o.width_m = 0.7;
  o.wall_ahead_m = 0.7;
  o.speed_mps = 0.5;
  const Result r = RunCommand(o);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("a2*a1 - a0 > 0"), std::string::npos);
  EXPECT_NE(r.out.find("FAILS"), std::string::npos);
  EXPECT_NE(r.out.find("VERDICT: unstable"), std::string::npos) << r.out;
  o.config_path = kData + "/errata_example_cphi3.pbtxt";
  EXPECT_EQ(RunCommand(o).code, 0);
}

TEST(StabilityCommand, BrokenConfigurationExitsWithTwoNamingTheField) {
  StabilityOptions o;
  o.config_path = std::string(SWARMCARE_BROKEN_CONFIG_DIR) + "/negative_mass.pbtxt";
  const Result r = RunCommand(o);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("body.mass_kg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("allowed"), std::string::npos) << r.err;
}

TEST(StabilityCommand, BadOperatingPointIsBadInput) {
  StabilityOptions o;
  o.width_m = -1.0;
  o.speed_mps = 0.5;
  EXPECT_EQ(RunCommand(o).code, 2);
  StabilityOptions half;
  half.width_m = 0.3;  // no speed
  EXPECT_EQ(RunCommand(half).code, 2);
}

TEST(StabilityCommand, OutsideTheBandThereIsNoVerdict) {
  StabilityOptions o;
  o.width_m = 2.0;
  o.speed_mps = 0.5;
  const Result r = RunCommand(o);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("not applicable"), std::string::npos);
}

TEST(StabilityCommand, JsonPointCarriesEigenvaluesAndConditions) {
  StabilityOptions o;
  o.width_m = 0.35;
  o.speed_mps = 0.5;
  o.json = true;
  const Result r = RunCommand(o);
  ASSERT_EQ(r.code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "stable");
  EXPECT_EQ(j["heading"]["eigenvalues"].size(), 3u);
  EXPECT_EQ(j["heading"]["routh_hurwitz"].size(), 4u);
  EXPECT_EQ(j["translation"]["verdict"], "neutral");  // no wall ahead
  EXPECT_TRUE(j["D_m"].is_null());
}

TEST(StabilityCommand, GridMapMarksUnstableCells) {
  StabilityOptions o;
  o.config_path = kData + "/errata_example_cphi1.pbtxt";
  o.width_range = {0.35, 1.15, 9};
  o.speed_range = {0.1, 0.8, 8};
  const Result r = RunCommand(o);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find('U'), std::string::npos);
  EXPECT_NE(r.out.find('S'), std::string::npos);  // slow enough is stable: C_φ·L/I > ν0
}

int RunBinary(const std::string& args, std::string* output) {
  const std::string command = std::string(SWARMCARE_CLI_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return -1;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) *output += buffer;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(StabilityExecutable, ExitCodesAndHelp) {
  std::string out;
  EXPECT_EQ(RunBinary("stability --help", &out), 0);
  for (const char* option : {"--config", "--width", "--wall-ahead", "--speed", "--width-range",
                             "--speed-range", "--json", "--no-wall-ahead"})
    EXPECT_NE(out.find(option), std::string::npos) << option << " undocumented:\n" << out;
  out.clear();
  EXPECT_EQ(RunBinary("stability --config " + kData + "/errata_example_cphi1.pbtxt -W 0.7 -D 0.7 -v 0.5", &out), 1) << out;
  out.clear();
  EXPECT_EQ(RunBinary("stability --config " + std::string(SWARMCARE_BROKEN_CONFIG_DIR) + "/sigma_zero.pbtxt", &out), 2);
  EXPECT_NE(out.find("shape.sigma_m"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(RunBinary("stability --width abc", &out), 2) << out;
  out.clear();
  EXPECT_EQ(RunBinary("stability", &out), 0) << out;
}

}  // namespace
}  // namespace swarmcare::cli
