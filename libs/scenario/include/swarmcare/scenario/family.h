// Randomized scenario families (f, g, h of paper-setups.md): a family file (ScenarioFamily in
// scenario.proto) and a seed give one concrete, validated scenario. The seed varies
// - the tables: dining_count + low_count tables drawn in the family's regions, each at least
//   min_gap_to_walls_m from every wall (so no doorway is blocked), min_gap_between_m from the
//   others, min_gap_to_start_m from the person's and the robots' starts, outside keep_out areas;
// - the walk: a world::RandomWalkPlanner walk on that layout from the base's random_walk start,
//   written out as an explicit path long enough for the run (1.3 × speed × duration + 5 m);
// - the passers-by: the first crossing_count pace back and forth across a leg of the walk, the
//   others loop through random points of the region; speeds in [min, max]; the first
//   inattentive_count ignore the robots.
// The same family and seed always give the same scenario (only seeded std::mt19937_64 and
// integer-to-real conversions this library controls are used).
#pragma once

#include <cstdint>
#include <string>

#include "swarmcare/scenario/scenario.h"

namespace swarmcare::scenario {

struct LoadedFamily {
  ScenarioFamily family;
  std::string origin;
  std::string base_dir;  // resolves the base's robot_config
  LoadedScenario base;   // the base scenario, validated
};

// Throw config::ConfigError naming the file and field.
LoadedFamily LoadFamily(const std::string& path);
LoadedFamily ParseFamily(const std::string& text, const std::string& origin,
                         const std::string& base_dir = "");
// The built-in family of setup "f", "g" or "h" (deploy/scenarios/paper/<id>_family.pbtxt).
LoadedFamily BuiltInFamily(std::string_view id);

// One concrete scenario for `seed` (its run.seed is `seed`, its name "<family>-<seed>").
// Throws std::runtime_error if no valid layout is found in a bounded number of attempts.
LoadedScenario Instantiate(const LoadedFamily& family, std::uint64_t seed);

}  // namespace swarmcare::scenario
