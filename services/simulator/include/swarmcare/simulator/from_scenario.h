// A scenario file (libs/scenario) as a simulator setup: one team (team_id) escorting the
// scenario's person, robots 1..N at the scenario's start poses with its robot configuration.
// The scenario's person-walk and social-force seeds are kept (scenario::ToSimulationSetup), so
// the person walks the way the scenario's validation planned; sensor noise seeds follow the
// simulator's DeriveSeed (setup.h).
#pragma once

#include <cstdint>
#include <string>

#include "swarmcare/scenario/scenario.h"
#include "swarmcare/simulator/setup.h"

namespace swarmcare::simulator {

// Throws SetupError when the scenario asks for what the simulator cannot do (a tick other than
// the lockstep protocol's 10 ms, a record period that is not a whole number of ticks).
SimulationSetup FromScenario(const scenario::LoadedScenario& loaded, std::uint32_t team_id = 1);

// Loads a scenario file (scenario::LoadScenario; throws config::ConfigError naming file and
// field) or, for "built-in:<id>", one of the paper's setups a-h, and converts it.
SimulationSetup LoadSetupFromScenario(const std::string& path_or_built_in,
                                      std::uint32_t team_id = 1);

}  // namespace swarmcare::simulator
