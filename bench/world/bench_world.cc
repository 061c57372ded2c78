// Speed targets of issue 3 (world half), measured on the setup-h snapshot (example_scenes.h):
// - one 640×480 Kinect frame (noisy and noiseless) under 2 ms; the per-pixel reference renderer
//   and a plain copy of a frame are measured in the same run as baselines;
// - proximity + RFID + encoder sensing for one robot per 10 ms tick under 5 µs.
#include <benchmark/benchmark.h>

#include <cstring>

#include "swarmcare/world/depth_renderer.h"
#include "swarmcare/world/example_scenes.h"
#include "swarmcare/world/sensors.h"

namespace swarmcare::world {
namespace {

void BM_RenderSetupH(benchmark::State& state) {
  const SetupHSnapshot h = BuildSetupHSnapshot();
  const bool noisy = state.range(0) != 0;
  DepthRenderer renderer(KinectModel{}, 1);
  const CameraMount mount = PaperKinectMount();
  DepthFrame frame;
  double stamp = 0.0;
  for (auto _ : state) {
    if (noisy) {
      renderer.Render(h.scene, h.follower_pose, mount, stamp, &frame);
    } else {
      renderer.RenderNoiseless(h.scene, h.follower_pose, mount, stamp, &frame);
    }
    benchmark::DoNotOptimize(frame.data.data());
    stamp += 1.0 / 30.0;
  }
  state.SetLabel(noisy ? "640x480 noisy" : "640x480 noiseless");
}
BENCHMARK(BM_RenderSetupH)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

// The noisy frame with each kernel set (0 SSE2/scalar, 1 AVX2, 2 AVX-512; all give the same
// frame): what the wider vectors buy. A set the CPU lacks is labelled as such.
void BM_RenderSetupHKernels(benchmark::State& state) {
  const SetupHSnapshot h = BuildSetupHSnapshot();
  const auto requested = static_cast<DepthRenderer::Kernels>(state.range(0));
  DepthRenderer renderer(KinectModel{}, 1);
  renderer.set_kernels(requested);
  const CameraMount mount = PaperKinectMount();
  DepthFrame frame;
  double stamp = 0.0;
  for (auto _ : state) {
    renderer.Render(h.scene, h.follower_pose, mount, stamp, &frame);
    benchmark::DoNotOptimize(frame.data.data());
    stamp += 1.0 / 30.0;
  }
  static const char* const kNames[] = {"SSE2/scalar", "AVX2", "AVX-512"};
  state.SetLabel(renderer.kernels() == requested ? kNames[state.range(0)] : "not on this CPU");
}
BENCHMARK(BM_RenderSetupHKernels)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// The same frame from other robots' viewpoints in setup h (the leader looking at the person, a
// robot in room 2 looking back through the doorway, a high camera seeing table tops).
void BM_RenderSetupHOtherViews(benchmark::State& state) {
  const SetupHSnapshot h = BuildSetupHSnapshot();
  DepthRenderer renderer(KinectModel{}, 1);
  CameraMount mount = PaperKinectMount();
  const Pose2D poses[3] = {h.leader_pose, {7.5, 3.0, 3.14159}, {1.0, 5.0, -0.6}};
  DepthFrame frame;
  int i = 0;
  for (auto _ : state) {
    renderer.Render(h.scene, poses[i % 3], mount, 0.0, &frame);
    benchmark::DoNotOptimize(frame.data.data());
    ++i;
  }
}
BENCHMARK(BM_RenderSetupHOtherViews)->Unit(benchmark::kMicrosecond);

void BM_RenderSetupHQvga(benchmark::State& state) {
  const SetupHSnapshot h = BuildSetupHSnapshot();
  DepthRenderer renderer(KinectQvgaModel(), 1);
  const CameraMount mount = PaperKinectMount();
  DepthFrame frame;
  for (auto _ : state) {
    renderer.Render(h.scene, h.follower_pose, mount, 0.0, &frame);
    benchmark::DoNotOptimize(frame.data.data());
  }
}
BENCHMARK(BM_RenderSetupHQvga)->Unit(benchmark::kMicrosecond);

// Baseline: the per-pixel exact ray cast against every primitive.
void BM_RenderPerPixelReference(benchmark::State& state) {
  const SetupHSnapshot h = BuildSetupHSnapshot();
  const CameraMount mount = PaperKinectMount();
  DepthFrame frame;
  for (auto _ : state) {
    RenderPerPixelReference(h.scene, KinectModel{}, h.follower_pose, mount, 0.0, &frame);
    benchmark::DoNotOptimize(frame.data.data());
  }
}
BENCHMARK(BM_RenderPerPixelReference)->Unit(benchmark::kMicrosecond);

// Baseline: a plain copy of one 640×480 uint16 frame.
void BM_CopyFrame(benchmark::State& state) {
  DepthFrame a, b;
  a.data.assign(640 * 480, 1234);
  b.data.resize(a.data.size());
  for (auto _ : state) {
    std::memcpy(b.data.data(), a.data.data(), a.data.size() * sizeof(std::uint16_t));
    benchmark::DoNotOptimize(b.data.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CopyFrame)->Unit(benchmark::kMicrosecond);

// One 10 ms tick of one robot's sensing: four proximity rays, the RFID floor fix and person tag
// (10 Hz: due on every 10th tick), both wheel encoders.
void BM_SensingTick(benchmark::State& state) {
  const SetupHSnapshot h = BuildSetupHSnapshot();
  ProximitySensors proximity(ProximityModel{}, 1);
  RfidSensor rfid(RfidModel{}, 2);
  WheelEncoders encoders(EncoderModel{}, 3);
  const Vec2 person = h.scene.Cylinder(h.person_body_id).a;
  double stamp = 0.0;
  for (auto _ : state) {
    const ProximityReadings ranges = proximity.Read(h.scene, h.follower_pose, h.follower_body_id);
    const RfidReading fix = rfid.ReadFloorTag({h.follower_pose.x_m, h.follower_pose.y_m}, stamp);
    const RfidReading tag = rfid.ReadPersonTag(person, stamp);
    const EncoderReading wheels = encoders.Read(8.8, 11.2, stamp);
    benchmark::DoNotOptimize(ranges);
    benchmark::DoNotOptimize(fix);
    benchmark::DoNotOptimize(tag);
    benchmark::DoNotOptimize(wheels);
    stamp += 0.01;
  }
}
BENCHMARK(BM_SensingTick)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace swarmcare::world

BENCHMARK_MAIN();
