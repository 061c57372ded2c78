// A second process for the DDS tests in transport_test.cpp (not a test itself).
//
//   transport_test_peer echo <domain> <config> <seconds>
//       Echoes every topic: samples read in Partition::Team(1) are written back in Team(2)
//       (robot-scoped topics: Robot(1, 1) to Robot(2, 1));
//       SimTick samples with simulation_id 1 are written back with simulation_id 2. Exits after
//       <seconds>.
//   transport_test_peer pose-writer <domain> <config> <seconds> [robot_id [period_ms]]
//       Writes a RobotPose (team 1, robot robot_id, default 7) every period_ms (default 10) for
//       <seconds>, then deletes its
//       participant and exits 0 (a clean departure). Killed with SIGKILL, it is a crash.
//   transport_test_peer probe <domain> <config> <seconds>
//       Writes a RobotPose in Team(1) every 50 ms until an echo (from an `echo` peer) arrives in
//       Team(2): exits 0 then, 1 if none came within <seconds>. Used across network namespaces.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "swarmcare/transport/dds_bus.h"

namespace {

using namespace swarmcare;
using namespace swarmcare::transport;
using Clock = std::chrono::steady_clock;

// One echo link per topic type.
struct EchoLinkBase {
  virtual ~EchoLinkBase() = default;
  virtual ReaderBase& reader() = 0;
  virtual void Pump() = 0;
};

template <class T>
struct EchoLink final : EchoLinkBase {
  explicit EchoLink(Bus& bus) {
    // Team-scoped topics: Team(1) -> Team(2); robot-scoped: Robot(1, 1) -> Robot(2, 1).
    in = bus.CreateReader<T>(PartitionFor<T>(1, 1));
    out = bus.CreateWriter<T>(PartitionFor<T>(2, 1));
  }
  ReaderBase& reader() override { return *in; }
  void Pump() override {
    for (auto& sample : in->Take()) {
      if constexpr (std::is_same_v<T, msgs::SimTick>) {
        if (sample.data.simulation_id != 1) continue;
        sample.data.simulation_id = 2;
      }
      out->Write(sample.data);
    }
  }
  std::unique_ptr<Reader<T>> in;
  std::unique_ptr<Writer<T>> out;
};

int Echo(Bus& bus, double seconds) {
  std::vector<std::unique_ptr<EchoLinkBase>> links;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (links.push_back(std::make_unique<EchoLink<std::tuple_element_t<I, MessageTypes>>>(bus)),
     ...);
  }(std::make_index_sequence<kTopicCount>{});
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    for (auto& link : links) link->Pump();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return 0;
}

int PoseWriter(Bus& bus, double seconds, std::uint32_t robot_id, int period_ms) {
  auto writer = bus.CreateWriter<msgs::RobotPose>(Partition::Team(1));
  msgs::RobotPose pose;
  pose.team_id = 1;
  pose.robot_id = robot_id;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    pose.x_m += 0.01;
    writer->Write(pose);
    std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
  }
  return 0;
}

int Probe(Bus& bus, double seconds) {
  auto writer = bus.CreateWriter<msgs::RobotPose>(Partition::Team(1));
  auto reader = bus.CreateReader<msgs::RobotPose>(Partition::Team(2));
  msgs::RobotPose pose;
  pose.team_id = 1;
  pose.robot_id = 9;
  pose.x_m = 1.5;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    writer->Write(pose);
    if (reader->WaitForData(std::chrono::milliseconds(50))) {
      for (const auto& sample : reader->Take()) {
        if (sample.data.robot_id == 9 && sample.data.x_m == 1.5) {
          std::printf("probe: echo received\n");
          return 0;
        }
      }
    }
  }
  std::fprintf(stderr, "probe: no echo within %.1f s\n", seconds);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || argc > 7) {
    std::fprintf(stderr, "usage: %s echo|pose-writer|probe <domain> <config> <seconds> [robot_id [period_ms]]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  try {
    DdsBusOptions options;
    options.domain_id = static_cast<std::uint32_t>(std::stoul(argv[2]));
    options.cyclone_config = argv[3];
    options.participant_name = "transport_test_peer";
    const double seconds = std::stod(argv[4]);
    DdsBus bus(options);
    if (mode == "echo") return Echo(bus, seconds);
    if (mode == "pose-writer") {
      return PoseWriter(bus, seconds,
                        argc >= 6 ? static_cast<std::uint32_t>(std::stoul(argv[5])) : 7u,
                        argc >= 7 ? std::stoi(argv[6]) : 10);
    }
    if (mode == "probe") return Probe(bus, seconds);
    std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "transport_test_peer: %s\n", error.what());
    return 1;
  }
}
