// Scenario files (scenario.proto): load, validate, and the paper's eight setups built in.
//
// Loading = strict text-format parse (unknown fields, bad enum names and syntax errors are errors)
// + the schema's field rules + semantic checks, all problems collected into one config::ConfigError
// whose lines read "<file>: <field.path>: <problem>". Semantic checks (ValidateScenario):
// - walls of non-zero length; tables, boxes, people, robots inside the room (the walls' bounding box);
// - the person's path: every leg, swept by the person's disc, clear of walls and of bodies taller
//   than step_over_height_m (a dining table; a low table is stepped over); waypoints not on a table;
// - a random walk: start clear, region inside the room, min_step < max_step, a first reachable
//   waypoint exists (same planner as the simulator, world::RandomWalkPlanner);
// - passers-by: start and waypoints not inside walls/tables/boxes, legs not through walls;
// - the team: explicit starts count = size, no robot inside an obstacle, overlapping another robot,
//   the person or a passer-by, or outside the room; the robot configuration loads;
// - sensors: a Kinect model the renderer accepts.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "swarmcare/config/robot.pb.h"
#include "swarmcare/config/text_config.h"
#include "swarmcare/metrics/metrics.h"
#include "swarmcare/scenario/scenario.pb.h"

namespace swarmcare::scenario {

// A validated scenario and the robot configuration it names.
struct LoadedScenario {
  Scenario scenario;
  std::string origin;             // file path, or "built-in:<id>"
  std::string robot_config_path;  // resolved (absolute or relative to the working directory)
  config::RobotConfig robot_config;
};

// Semantic checks (see the header comment) of a scenario whose field rules already hold; robots
// are discs of robot_radius_m, robot_height_m tall. One message per problem.
std::vector<std::string> ValidateScenario(const Scenario& scenario, const std::string& origin,
                                          double robot_radius_m, double robot_height_m);

// Reads, parses and validates a scenario file; its robot_config path is relative to the file's
// folder. Throws config::ConfigError listing every problem.
LoadedScenario LoadScenario(const std::string& path);

// The same from text; `base_dir` resolves a relative robot_config ("" = working directory).
LoadedScenario ParseScenario(const std::string& text, const std::string& origin,
                             const std::string& base_dir = "");

// Validates an already-built message (e.g. one drawn from a family). Throws config::ConfigError.
LoadedScenario FromMessage(const Scenario& scenario, const std::string& origin,
                           const std::string& base_dir = "");

// The paper's setups "a" … "h" (deploy/scenarios/paper/<id>.pbtxt, compiled into the library so
// a launcher needs no file), with the default robot configuration. Throws std::invalid_argument
// for another id.
LoadedScenario BuiltIn(std::string_view id);
std::vector<std::string> BuiltInIds();
// The text of a built-in setup file (<id>.pbtxt or <id>_family.pbtxt for f, g, h).
std::string_view BuiltInText(std::string_view file_name);

// The folder holding the shipped setups in the source tree (deploy/scenarios/paper).
std::string PaperScenarioDir();

// The criteria of a scenario for metrics::Evaluate, and the metrics options it implies.
metrics::PassCriteria CriteriaOf(const Scenario& scenario);
metrics::MetricsOptions MetricsOptionsOf(const Scenario& scenario);

}  // namespace swarmcare::scenario
