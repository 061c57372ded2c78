#include "swarmcare/simulator/evaluation.h"

#include <stdexcept>
#include <string>

namespace swarmcare::simulator {

metrics::RunMetrics EvaluateTeam(const Simulator& sim, std::size_t team_index,
                                 const scenario::SimulationSetup& scenario,
                                 const EvaluationOptions& options) {
  if (team_index >= sim.setup().teams.size()) {
    throw std::out_of_range("EvaluateTeam: team index " + std::to_string(team_index) +
                            " of a setup with " + std::to_string(sim.setup().teams.size()) +
                            " teams");
  }
  metrics::Recording recording = sim.MetricsRecording(team_index);
  if (recording.samples.empty()) {
    throw std::invalid_argument("EvaluateTeam: no ground truth recorded for " +
                                recording.info.name);
  }
  if (recording.info.robot_count != scenario.team_size) {
    throw std::invalid_argument("EvaluateTeam: " + recording.info.name + " has " +
                                std::to_string(recording.info.robot_count) +
                                " robots, scenario " + scenario.name + " a team of " +
                                std::to_string(scenario.team_size));
  }
  scenario::FillFormationSlots(scenario, &recording);
  metrics::MetricsOptions metrics_options = scenario.metrics_options;
  metrics_options.keep_time_series = options.keep_time_series;
  metrics::RunMetrics result =
      metrics::ComputeMetrics(recording, sim.world().scene(), metrics_options);
  metrics::Evaluate(scenario.criteria, &result);
  return result;
}

metrics::RunMetrics EvaluateTeam(const Simulator& sim, std::size_t team_index,
                                 const scenario::LoadedScenario& scenario,
                                 const EvaluationOptions& options) {
  return EvaluateTeam(sim, team_index, scenario::ToSimulationSetup(scenario), options);
}

}  // namespace swarmcare::simulator
