// Speed of the Kinect perception (issue 3): one 640×480 frame must take at most 4× a plain copy
// of the same frame (measured in this run) and under 1 ms. BM_CopyFrame is the baseline; the
// perception benchmarks report copy_ratio = their time / the copy's time as a counter.
#include <benchmark/benchmark.h>

#include <ctime>
#include <cstring>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "../../tests/perception/analytic_scene.h"
#include "swarmcare/perception/depth_processor.h"
#include "swarmcare/perception/recorded.h"

namespace {

using swarmcare::CameraMount;
using swarmcare::DepthFrame;
namespace perception = swarmcare::perception;

const CameraMount kMount{0.1, 0.0, 0.8, 0.0, 15.0 * 3.14159265358979323846 / 180.0};

DepthFrame RealFrame() {
  const auto loaded = perception::LoadDepthPng(std::string(SWARMCARE_REAL_DEPTH_DIR) + "/tum_fr1_depth.png",
                                               {517.3, 516.5, 318.6, 255.3}, 1.0 / 5000.0, 0.0, 640, 480);
  if (!loaded.ok()) throw std::runtime_error(loaded.message);
  return loaded.frame;
}

DepthFrame RoomFrame(int width = 640, int height = 480) {
  swarmcare::test::AnalyticScene scene;
  scene.boxes.push_back({2.2, 2.4, -3.0, 3.0, 0.0, 2.5});     // wall
  scene.boxes.push_back({1.5, 2.1, -0.6, 0.6, 0.70, 0.75});   // table top
  scene.boxes.push_back({1.2, 1.5, 0.5, 0.8, 0.0, 1.7});      // person-sized box
  swarmcare::test::AnalyticCamera camera;
  camera.noise_at_1m_m = 0.0015;
  camera.dropout_probability = 0.01;
  camera.width = width;
  camera.height = height;
  return swarmcare::test::RenderAnalytic(scene, camera, kMount, 0.0, 3);
}

// CPU time of this thread: the machine is shared, so wall time would charge other processes'
// load to whichever benchmark they happened to overlap.
double ThreadSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// Seconds (thread CPU) per copy of the frame, best of 20 batches, measured in the same run as
// the perception benchmark that uses it.
double CopySeconds(const DepthFrame& frame) {
  std::vector<std::uint16_t> target(frame.data.size());
  const std::size_t bytes = frame.data.size() * sizeof(std::uint16_t);
  for (int i = 0; i < 200; ++i) std::memcpy(target.data(), frame.data.data(), bytes);  // warm
  double best = 1e9;
  for (int trial = 0; trial < 20; ++trial) {
    const double start_s = ThreadSeconds();
    for (int i = 0; i < 100; ++i) {
      std::memcpy(target.data(), frame.data.data(), bytes);
      benchmark::DoNotOptimize(target.data());
      benchmark::ClobberMemory();
    }
    best = std::min(best, (ThreadSeconds() - start_s) / 100);
  }
  return best;
}

void BM_CopyFrame(benchmark::State& state) {
  const DepthFrame frame = RealFrame();
  std::vector<std::uint16_t> target(frame.data.size());
  for (auto _ : state) {
    std::memcpy(target.data(), frame.data.data(), frame.data.size() * sizeof(std::uint16_t));
    benchmark::DoNotOptimize(target.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(frame.data.size() * sizeof(std::uint16_t)));
}
BENCHMARK(BM_CopyFrame);

void BM_CvCopyTo(benchmark::State& state) {
  DepthFrame frame = RealFrame();
  const cv::Mat source(frame.height, frame.width, CV_16UC1, frame.data.data());
  cv::Mat target(frame.height, frame.width, CV_16UC1);
  for (auto _ : state) {
    source.copyTo(target);
    benchmark::DoNotOptimize(target.data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CvCopyTo);

// For the record: an OpenCV 3×3 median filter of the same frame (the textbook speckle filter),
// which alone would exceed the budget; perception uses a neighbour-consistency test instead.
void BM_CvMedianBlur3(benchmark::State& state) {
  DepthFrame frame = RealFrame();
  const cv::Mat source(frame.height, frame.width, CV_16UC1, frame.data.data());
  cv::Mat target;
  for (auto _ : state) {
    cv::medianBlur(source, target, 3);
    benchmark::DoNotOptimize(target.data);
  }
}
BENCHMARK(BM_CvMedianBlur3)->Unit(benchmark::kMicrosecond);

// Steady state of a robot: same mount every frame (geometry cached), new stamps.
void RunPerception(benchmark::State& state, DepthFrame frame, int processing_width_px) {
  perception::PerceptionSettings settings;
  settings.processing_width_px = processing_width_px;
  perception::DepthSectorProcessor processor(settings);
  perception::PerceptionResult result;
  const perception::EgoMotion ego{0.3, 0.1, true};
  const double copy_s = CopySeconds(frame);
  double stamp_s = 0.0;
  const double start_s = ThreadSeconds();
  for (auto _ : state) {
    frame.stamp_s = (stamp_s += 1.0 / 30.0);
    processor.Process(frame, kMount, ego, &result);
    benchmark::DoNotOptimize(result.proximity_sectors[1].range_m);
  }
  const double per_frame_s = (ThreadSeconds() - start_s) / static_cast<double>(state.iterations());
  if (!result.ok()) state.SkipWithError("perception rejected the frame");
  // Thread-CPU ratio against the best-of-20 memcpy of the same frame measured in this run.
  state.counters["copy_us"] = copy_s * 1e6;
  state.counters["frame_us"] = per_frame_s * 1e6;
  state.counters["copy_ratio"] = per_frame_s / copy_s;
  state.counters["grid_px"] = result.stats.grid_pixels;
}

void BM_PerceptionRealFrame(benchmark::State& state) { RunPerception(state, RealFrame(), perception::PerceptionSettings{}.processing_width_px); }
BENCHMARK(BM_PerceptionRealFrame)->Unit(benchmark::kMicrosecond);

void BM_PerceptionRoomFrame(benchmark::State& state) { RunPerception(state, RoomFrame(), perception::PerceptionSettings{}.processing_width_px); }
BENCHMARK(BM_PerceptionRoomFrame)->Unit(benchmark::kMicrosecond);

// The same room at 320×240 (the perception services of bench_scale; the same 80×60 grid, stride 4),
// against a copy of its own 154 KB frame.
void BM_PerceptionRoomFrameQvga(benchmark::State& state) { RunPerception(state, RoomFrame(320, 240), perception::PerceptionSettings{}.processing_width_px); }
BENCHMARK(BM_PerceptionRoomFrameQvga)->Unit(benchmark::kMicrosecond);

// Finer grids, for the record (the default is 80 columns); their min pixel counts stay at the
// defaults, so only the time is meaningful.
void BM_PerceptionRealFrameGrid(benchmark::State& state) {
  RunPerception(state, RealFrame(), static_cast<int>(state.range(0)));
}
BENCHMARK(BM_PerceptionRealFrameGrid)->Arg(160)->Arg(320)->Arg(640)->Unit(benchmark::kMicrosecond);

// A mount change every frame (the hand-held sequence case): geometry rebuilt each time.
void BM_PerceptionMountChanges(benchmark::State& state) {
  DepthFrame frame = RealFrame();
  perception::DepthSectorProcessor processor;
  perception::PerceptionResult result;
  double stamp_s = 0.0;
  CameraMount mount = kMount;
  for (auto _ : state) {
    frame.stamp_s = (stamp_s += 1.0 / 30.0);
    mount.pitch_down_rad += 1e-6;
    processor.Process(frame, mount, {}, &result);
    benchmark::DoNotOptimize(result.proximity_sectors[1].range_m);
  }
}
BENCHMARK(BM_PerceptionMountChanges)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
