// Turning a finished run into metrics: the one function every way of running uses (the
// simulator executable at the end of a multi-process run, `swarmcare run --in-process`, the batch
// runner, the main job), so a seed replayed as processes is measured exactly as in the batch.
//
//   recording = sim.MetricsRecording(team)      ground truth, modes and roles from RobotStatus
//   FillFormationSlots(scenario, &recording)    slots from the scenario's formation and spacing
//   metrics = ComputeMetrics(recording, the simulator's scene, the scenario's metrics options)
//   Evaluate(the scenario's pass criteria, &metrics)
//
// The scenario supplies what the simulator does not know (the formation, the criteria, the
// metrics options such as the passer-by allowed distance); its seed plays no part, so a run whose
// seed was overridden is evaluated against the same scenario.
#pragma once

#include <cstddef>
#include <optional>

#include "swarmcare/metrics/metrics.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/scenario/simulation_setup.h"
#include "swarmcare/simulator/simulator.h"

namespace swarmcare::simulator {

struct EvaluationOptions {
  // Keep RunMetrics::series (per-sample time series, for CSV and plots). The batch runner turns it
  // off: thousands of runs need only the aggregates.
  bool keep_time_series = true;
};

// Metrics of team `team_index` (setup order) of a finished (or stopped) run, evaluated against the
// scenario's criteria (RunMetrics::criteria and ::passed filled). RunMetrics::name is the
// recording's name ("<setup> (seed <s>, team <id>)"). Throws std::out_of_range for a team index
// that does not exist, std::invalid_argument when nothing was recorded (no tick ran, or the
// simulator was built with record_ground_truth = false) or the recording's team size differs
// from the scenario's.
metrics::RunMetrics EvaluateTeam(const Simulator& sim, std::size_t team_index,
                                 const scenario::SimulationSetup& scenario,
                                 const EvaluationOptions& options = {});

// The same with a loaded scenario (converted with scenario::ToSimulationSetup).
metrics::RunMetrics EvaluateTeam(const Simulator& sim, std::size_t team_index,
                                 const scenario::LoadedScenario& scenario,
                                 const EvaluationOptions& options = {});

}  // namespace swarmcare::simulator
