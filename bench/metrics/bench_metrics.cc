// Cost of the per-run metrics for the batch runner: setup h's size (120 s, ground truth at 100 Hz
// = 12 000 samples, two robots, three passers-by, the home with five tables). The ripple is the
// expensive part (distance to a growing trail); BM_RippleBruteForce is the baseline of the grid
// index ComputeMetrics uses, measured in the same run: the printed ratio is the speed-up.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "swarmcare/metrics/metrics.h"
#include "swarmcare/world/example_scenes.h"

namespace {

using namespace swarmcare;

metrics::Recording SetupHSized() {
  metrics::Recording rec;
  rec.info.robot_count = 2;
  rec.info.passer_by_count = 3;
  rec.info.passer_by_radius_m = {0.25, 0.25, 0.25};
  rec.info.passer_by_inattentive = {false, false, true};
  const int n = 12000;
  auto person_at = [](double t) {
    return Vec2{5.0 + 3.5 * std::cos(0.05 * t) + 0.3 * std::sin(0.8 * t), 3.0 + 2.0 * std::sin(0.07 * t)};
  };
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.01;
    metrics::Sample s;
    s.time_s = t;
    const Vec2 p = person_at(t), ahead = person_at(t + 0.01);
    s.person = {p.x, p.y, std::atan2(ahead.y - p.y, ahead.x - p.x)};
    for (int r = 0; r < 2; ++r) {
      const Vec2 q = person_at(t - 2.0 * (r + 1)) + Vec2{0.1 * std::sin(t), 0.1 * std::cos(0.7 * t)};
      metrics::RobotSample rs;
      rs.pose = {q.x, q.y, s.person.heading_rad};
      rs.speed_mps = 0.5;
      rs.target = r == 0 ? metrics::kTargetPerson : 0;
      rs.has_slot = true;
      rs.slot_m = person_at(t - 2.0 * (r + 1));
      s.robots.push_back(rs);
    }
    for (int i = 0; i < 3; ++i)
      s.passers_by.push_back({{1.0 + 2.5 * i + std::cos(0.3 * t + i), 1.0 + 2.0 * std::sin(0.2 * t + i)}, {}});
    rec.samples.push_back(s);
  }
  return rec;
}

const metrics::Recording& Recording() {
  static const metrics::Recording rec = SetupHSized();
  return rec;
}

double compute_ns = 0.0, brute_ns = 0.0;

void BM_ComputeMetrics(benchmark::State& state) {
  const world::Scene scene(world::SetupHDescription());
  for (auto _ : state) {
    metrics::RunMetrics m = metrics::ComputeMetrics(Recording(), scene);
    benchmark::DoNotOptimize(m.robots[0].ripple_rms_m);
  }
  state.counters["samples"] = static_cast<double>(Recording().samples.size());
}
BENCHMARK(BM_ComputeMetrics)->Unit(benchmark::kMillisecond);

// The ripple of both robots by brute force: each sample against the whole trail so far.
void BM_RippleBruteForce(benchmark::State& state) {
  for (auto _ : state) {
    std::vector<Vec2> trail;
    double sum = 0.0;
    for (const metrics::Sample& s : Recording().samples) {
      trail.push_back({s.person.x_m, s.person.y_m});
      for (const metrics::RobotSample& r : s.robots)
        sum += metrics::PointPolylineDistance({r.pose.x_m, r.pose.y_m}, trail);
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_RippleBruteForce)->Unit(benchmark::kMillisecond);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_name.function_name == "BM_ComputeMetrics") compute_ns = run.GetAdjustedRealTime();
      if (run.run_name.function_name == "BM_RippleBruteForce") brute_ns = run.GetAdjustedRealTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  if (compute_ns > 0.0 && brute_ns > 0.0)
    std::printf("all metrics with the trail index vs the brute-force ripple alone: %.1fx faster\n",
                brute_ns / compute_ns);
  benchmark::Shutdown();
  return 0;
}
