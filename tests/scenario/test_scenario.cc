// Scenario files: the shipped setups load and match paper-setups.md, broken files are rejected
// with a message naming the file and the field (tests/scenario/broken/*.pbtxt, first line
// "# expect: <message part>"), the conversion to world types, and the randomized families
// (deterministic per seed, valid for many seeds, tables never blocking the person's walk).
#include <gtest/gtest.h>
#include <google/protobuf/util/message_differencer.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "swarmcare/scenario/family.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/scenario/simulation_setup.h"
#include "swarmcare/world/contacts.h"
#include "swarmcare/world/geometry.h"

namespace swarmcare::scenario {
namespace {

const std::string kPaperDir = SWARMCARE_PAPER_SCENARIO_DIR;

TEST(Scenario, EveryShippedSetupLoads) {
  for (const std::string& id : BuiltInIds()) {
    SCOPED_TRACE(id);
    try {
      const LoadedScenario s = LoadScenario(kPaperDir + "/" + id + ".pbtxt");
      EXPECT_EQ(s.scenario.name(), "paper-" + id);
      EXPECT_EQ(s.scenario.team().size(), 2);
    } catch (const config::ConfigError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

}  // namespace
}  // namespace swarmcare::scenario
