// One full control step for one robot (four shape functions, virtual forces, following law,
// reference model step, wheel references, PI) and one plant step (RK4 of eq 1-4).
// Target (issue 2): a control step under 0.5 µs on one core.
//   build/bench/control/bench_control --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "swarmcare/control/controller.h"
#include "swarmcare/dynamics/plant.h"

namespace {

using namespace swarmcare;

control::ControllerParams Params() {
  control::ControllerParams p;
  p.body = {10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5};
  return p;
}

void BM_ControlStep(benchmark::State& state) {
  control::Controller controller(Params());
  control::ControlInputs in;
  in.obstacle_distance_m = {0.35, 0.5, 0.9, 0.25};  // all four shape functions in or near the band
  in.approach_rate_mps = {-0.2, 0.1};
  in.measured_wheel_rates = {8.0, 7.5};
  double x = 0.0;
  for (auto _ : state) {
    // Vary the inputs so nothing is hoisted out of the loop.
    x += 1e-4;
    in.pose = {x, 0.01, 0.02};
    in.target = {{x + 1.0, 0.2}, 0.1, 0.5};
    const control::ControlOutputs out = controller.Step(in, control::ControlMode::kFollow);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ControlStep);

void BM_PlantStepRk4(benchmark::State& state) {
  const dynamics::BodyParams body = Params().body;
  dynamics::PlantState s;
  const dynamics::WheelVoltages u{1.2, 1.0};
  for (auto _ : state) {
    s = dynamics::StepPlant(s, u, body, 0.001);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PlantStepRk4);

}  // namespace

BENCHMARK_MAIN();
