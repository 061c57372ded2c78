// Round-trip latency baseline on loopback: a raw Cyclone DDS C API ping-pong of a RobotPose
// (the control-topic sample, 136 bytes serialized) against the same ping-pong through the
// transport layer (DdsBus typed writer/reader), measured in the same run against the same echo
// process. The later robot-node latency benchmark compares itself with the raw figure.
//
// Both ping sides write swarmcare/robot_pose in partition swarmcare.team.1 with the control QoS
// of topics.h; a child process (this executable with --pong) echoes every sample into
// swarmcare.team.2 with the raw C API. Counters: median_us, p99_us per benchmark; the DdsBus one
// also prints ratio_to_raw (median / raw median, raw measured first).
//
// DDS domain 130 (transport benchmarks), config deploy/cyclonedds/loopback.xml.
//
//   bench_transport [--benchmark_* flags]
#include <benchmark/benchmark.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "swarmcare.h"
#include "swarmcare/transport/dds/entity.h"
#include "swarmcare/transport/dds_bus.h"

extern char** environ;

namespace {

using namespace swarmcare;
using namespace swarmcare::transport;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kDomain = 130;
const std::string kConfig = std::string("file://") + SWARMCARE_BENCH_LOOPBACK_CONFIG;
constexpr std::uint32_t kStopRobotId = 0xFFFFFFFFu;

// Raw C endpoints on the robot_pose topic in one partition each for reading and writing.
struct RawEndpoints {
  RawEndpoints(dds_entity_t participant, const char* read_partition, const char* write_partition)
      : waitset(participant) {
    const auto qos = dds::MakeQos(TopicQos(TopicId::kRobotPose));
    topic = dds::Entity(dds::Check(
        dds_create_topic(participant, &swarmcare_RobotPose_desc,
                         std::string(TopicOf(TopicId::kRobotPose).topic_name).c_str(), qos->get(),
                         nullptr),
        "dds_create_topic"));
    dds::Qos sub_qos, pub_qos;
    dds_qset_partition(sub_qos.get(), 1, &read_partition);
    dds_qset_partition(pub_qos.get(), 1, &write_partition);
    subscriber = dds::Entity(dds::Check(
        dds_create_subscriber(participant, sub_qos.get(), nullptr), "dds_create_subscriber"));
    publisher = dds::Entity(dds::Check(dds_create_publisher(participant, pub_qos.get(), nullptr),
                                       "dds_create_publisher"));
    reader = dds::Entity(dds::Check(dds_create_reader(subscriber.get(), topic.get(), qos->get(),
                                                      nullptr),
                                    "dds_create_reader"));
    writer = dds::Entity(dds::Check(dds_create_writer(publisher.get(), topic.get(), qos->get(),
                                                      nullptr),
                                    "dds_create_writer"));
    const dds_entity_t unread = dds::Check(
        dds_create_readcondition(reader.get(), DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE |
                                                   DDS_ANY_INSTANCE_STATE),
        "dds_create_readcondition");
    waitset.Attach(unread);
  }

  // Takes one sample into `out` (a plain struct: no loan needed, nothing to free).
  bool TakeOne(swarmcare_RobotPose& out) {
    void* buffer[1] = {&out};
    dds_sample_info_t info;
    const dds_return_t n = dds::Check(dds_take(reader.get(), buffer, &info, 1, 1), "dds_take");
    return n == 1 && info.valid_data;
  }

  bool WaitMatched(Duration timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      dds_publication_matched_status_t pub;
      dds_subscription_matched_status_t sub;
      dds::Check(dds_get_publication_matched_status(writer.get(), &pub), "matched");
      dds::Check(dds_get_subscription_matched_status(reader.get(), &sub), "matched");
      if (pub.current_count >= 1 && sub.current_count >= 1) return true;
      dds_sleepfor(DDS_MSECS(5));
    }
    return false;
  }

  dds::Entity topic, subscriber, publisher, reader, writer;
  dds::WaitSet waitset;
};

int RunPong() {
  dds::Participant participant(kDomain, kConfig, "bench_transport_pong");
  RawEndpoints echo(participant.get(), "swarmcare.team.1", "swarmcare.team.2");
  const auto end = Clock::now() + std::chrono::minutes(5);
  swarmcare_RobotPose sample{};
  while (Clock::now() < end) {
    if (echo.waitset.Wait(std::chrono::seconds(1)) == 0) continue;
    while (echo.TakeOne(sample)) {
      if (sample.robot_id == kStopRobotId) return 0;
      dds::Check(dds_write(echo.writer.get(), &sample), "dds_write");
    }
  }
  return 0;
}

struct Percentiles {
  double median_us;
  double p99_us;
};

Percentiles Summarize(std::vector<double>& round_trips_us) {
  std::sort(round_trips_us.begin(), round_trips_us.end());
  const auto at = [&](double q) {
    return round_trips_us[static_cast<std::size_t>(q * static_cast<double>(round_trips_us.size() - 1))];
  };
  return {at(0.5), at(0.99)};
}

double g_raw_median_us = 0.0;

void BM_RawCyclonePingPong(benchmark::State& state) {
  dds::Participant participant(kDomain, kConfig, "bench_transport_ping_raw");
  RawEndpoints ping(participant.get(), "swarmcare.team.2", "swarmcare.team.1");
  if (!ping.WaitMatched(std::chrono::seconds(10))) {
    state.SkipWithError("echo process not matched");
    return;
  }
  swarmcare_RobotPose sample{};
  sample.team_id = 1;
  sample.robot_id = 1;
  swarmcare_RobotPose echoed{};
  std::vector<double> round_trips_us;
  round_trips_us.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    sample.sim_tick += 1;
    const auto start = Clock::now();
    dds::Check(dds_write(ping.writer.get(), &sample), "dds_write");
    bool got = false;
    while (!got) {
      if (ping.waitset.Wait(std::chrono::seconds(1)) == 0) {
        state.SkipWithError("echo timed out");
        return;
      }
      while (ping.TakeOne(echoed)) got = got || echoed.sim_tick == sample.sim_tick;
    }
    round_trips_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  const Percentiles p = Summarize(round_trips_us);
  g_raw_median_us = p.median_us;
  state.counters["median_us"] = p.median_us;
  state.counters["p99_us"] = p.p99_us;
}

void BM_DdsBusPingPong(benchmark::State& state) {
  DdsBusOptions options;
  options.domain_id = kDomain;
  options.cyclone_config = kConfig;
  options.participant_name = "bench_transport_ping_bus";
  DdsBus bus(options);
  auto writer = bus.CreateWriter<msgs::RobotPose>(Partition::Team(1));
  auto reader = bus.CreateReader<msgs::RobotPose>(Partition::Team(2));
  if (!writer->WaitForReaders(1, std::chrono::seconds(10)) ||
      !reader->WaitForWriters(1, std::chrono::seconds(10))) {
    state.SkipWithError("echo process not matched");
    return;
  }
  msgs::RobotPose sample;
  sample.team_id = 1;
  sample.robot_id = 1;
  std::vector<double> round_trips_us;
  round_trips_us.reserve(static_cast<std::size_t>(state.max_iterations));
  for (auto _ : state) {
    sample.sim_tick += 1;
    const auto start = Clock::now();
    writer->Write(sample);
    bool got = false;
    while (!got) {
      if (!reader->WaitForData(std::chrono::seconds(1))) {
        state.SkipWithError("echo timed out");
        return;
      }
      for (const auto& echoed : reader->Take()) got = got || echoed.data.sim_tick == sample.sim_tick;
    }
    round_trips_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  const Percentiles p = Summarize(round_trips_us);
  state.counters["median_us"] = p.median_us;
  state.counters["p99_us"] = p.p99_us;
  if (g_raw_median_us > 0.0) state.counters["ratio_to_raw"] = p.median_us / g_raw_median_us;
}

BENCHMARK(BM_RawCyclonePingPong)->Iterations(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DdsBusPingPong)->Iterations(10000)->Unit(benchmark::kMicrosecond);

// Tells the echo process to stop, then reaps it (SIGKILL if it does not stop in 2 s).
void StopPong(pid_t pong) {
  try {
    dds::Participant participant(kDomain, kConfig, "bench_transport_stop");
    RawEndpoints stop(participant.get(), "swarmcare.team.2", "swarmcare.team.1");
    if (stop.WaitMatched(std::chrono::seconds(2))) {
      swarmcare_RobotPose sample{};
      sample.robot_id = kStopRobotId;
      dds_write(stop.writer.get(), &sample);
    }
  } catch (const std::exception&) {
  }
  for (int i = 0; i < 200; ++i) {
    if (waitpid(pong, nullptr, WNOHANG) == pong) return;
    dds_sleepfor(DDS_MSECS(10));
  }
  kill(pong, SIGKILL);
  waitpid(pong, nullptr, 0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--pong") == 0) return RunPong();
  char pong_flag[] = "--pong";
  char* pong_argv[] = {argv[0], pong_flag, nullptr};
  pid_t pong = -1;
  if (posix_spawn(&pong, "/proc/self/exe", nullptr, nullptr, pong_argv, environ) != 0) {
    std::fprintf(stderr, "cannot start the echo process\n");
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  StopPong(pong);
  return 0;
}
