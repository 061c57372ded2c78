// Batch-runner speed (issue 6): simulated seconds per wall second of in-process lockstep runs of
// setup h with full sensing (640x480 Kinect at 33.3 Hz per robot, proximity, RFID, encoders, the
// perception service and the robot nodes), on one worker thread and on --jobs threads. Target:
// at least 100x real time aggregated over the machine's two cores. Measured twice in the same run:
// as `swarmcare batch` runs (each Kinect renders the pixels its perception reads,
// launcher::InProcessOptions) and with full frames (every pixel rendered, `--full-frames`), which
// give the same runs to the bit; the ratio of the two is printed. A plain program (not a ctest
// test): bench/batch/README.md has the figures and how they were measured.
//
//   bench_batch [--scenario built-in:h] [--seeds 4] [--duration 20] [--jobs 2] [--skip-single]
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "batch_command.h"
#include "swarmcare/simulator/from_scenario.h"

namespace {

struct Measured {
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double busy_thread_s = 0.0;  // summed per-run wall time on the worker threads
  int failed = 0;
};

Measured Measure(const swarmcare::cli::ScenarioSource& source, const std::vector<std::uint64_t>& seeds,
                 unsigned jobs, double duration_s, bool full_frames) {
  swarmcare::launcher::InProcessOptions in_process;
  in_process.render_only_perceived_pixels = !full_frames;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<swarmcare::cli::SeedRun> runs =
      swarmcare::cli::RunSeeds(source, seeds, jobs, duration_s, {}, {}, in_process);
  Measured m;
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const auto& r : runs) {
    m.simulated_s += r.simulated_s;
    m.busy_thread_s += r.wall_s;
    if (!r.ok) {
      ++m.failed;
      std::fprintf(stderr, "seed %llu: %s\n", static_cast<unsigned long long>(r.seed), r.error.c_str());
    }
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmcare batch speed: simulated seconds per wall second"};
  std::string scenario = "built-in:h";
  std::uint32_t seed_count = 4;
  double duration_s = 20.0;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool skip_single = false;
  app.add_option("--scenario", scenario, "Scenario or family")->capture_default_str();
  app.add_option("--seeds", seed_count, "Seeds per measurement")->capture_default_str();
  app.add_option("--duration", duration_s, "Simulated seconds per run")->capture_default_str();
  app.add_option("--jobs", jobs, "Worker threads of the aggregate measurement")->capture_default_str();
  app.add_flag("--skip-single", skip_single, "Only the aggregate measurement");
  CLI11_PARSE(app, argc, argv);

  const swarmcare::cli::ScenarioSource source = swarmcare::cli::ScenarioSource::Load(scenario);
  const swarmcare::simulator::SimulationSetup setup =
      swarmcare::simulator::FromScenario(source.ForSeed(1));
  std::printf("scenario %s: %zu robot(s), Kinect %s %dx%d, %u seeds x %.1f s simulated, %u hardware threads\n",
              scenario.c_str(), setup.teams.empty() ? 0 : setup.teams[0].robots.size(),
              setup.kinect_enabled ? "on" : "OFF", setup.kinect.width, setup.kinect.height,
              seed_count, duration_s, std::thread::hardware_concurrency());
  std::vector<std::uint64_t> seeds;
  for (std::uint32_t i = 0; i < seed_count; ++i) seeds.push_back(1 + i);

  int failed = 0;
  double aggregate[2] = {0.0, 0.0};  // [full frames, perceived pixels]
  for (const bool full_frames : {false, true}) {
    const char* how = full_frames ? "full frames" : "perceived pixels (as swarmcare batch)";
    if (!skip_single) {
      const Measured one = Measure(source, seeds, 1, duration_s, full_frames);
      failed += one.failed;
      std::printf("%s, jobs 1: %.1f s simulated in %.2f s wall = %.1fx real time (per core)\n", how,
                  one.simulated_s, one.wall_s, one.simulated_s / one.wall_s);
    }
    const Measured all = Measure(source, seeds, jobs, duration_s, full_frames);
    failed += all.failed;
    aggregate[full_frames ? 0 : 1] = all.simulated_s / all.wall_s;
    std::printf("%s, jobs %u: %.1f s simulated in %.2f s wall = %.1fx real time aggregate, %.1fx per worker thread\n",
                how, jobs, all.simulated_s, all.wall_s, all.simulated_s / all.wall_s,
                all.simulated_s / all.busy_thread_s);
  }
  std::printf("perceived pixels / full frames: %.2fx\n", aggregate[1] / aggregate[0]);
  std::printf("target: >= 100x real time aggregate (as swarmcare batch runs): %s\n",
              aggregate[1] >= 100.0 ? "met" : "MISSED");
  return failed == 0 ? 0 : 1;
}
