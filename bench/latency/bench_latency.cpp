// Control-loop latency over DDS on loopback (issue 4, "Speed: latency"): the time from a wheel
// encoder sample written by a simulator side to the wheel command that the REAL robot node
// (the swarmcare-robot-node executable, real-time mode) publishes after the control step it
// triggers, received back at the simulator side; against a raw Cyclone C-API ping-pong of the
// same samples (WheelEncoders out, WheelCommand back: same sizes, same QoS from topics.h, same
// loopback configuration) with a minimal echo process, measured in the same run.
//
// Processes (all supervised by launcher::ProcessGroup, so none outlives the benchmark):
//   this one      the simulator side: a DdsBus participant (like the simulator) publishing
//                 encoders + proximity (50 Hz) + RFID own fix and person tag (10 Hz) + obstacle
//                 scans (30 Hz) for team 1 robot 1 and reading its WheelCommand; and a raw C-API
//                 participant pinging the echo in team 2;
//   robot node    swarmcare-robot-node --config <generated leader config> (team 1, robot 1);
//   echo          this executable with --echo: raw C API, answers every WheelEncoders of team 2
//                 with a WheelCommand carrying the encoder stamp.
// The node stamps its WheelCommand with the time its control step started (CLOCK_REALTIME, like
// the encoder stamp), so the reply to an encoder written at t is the first command with stamp
// >= t. Pings go back to back (one in flight), so the node never idles the 10 ms after which it
// would run an untriggered step. Raw and node round trips alternate in blocks of 500 (so both
// kinds see the same machine load, which on a shared 2-core machine swings the raw round trip
// between ~17 and ~80 us within seconds); the first 20 pings of each block and 200 before the
// first are warm-up and not counted (the first node ping after a raw block could meet a timer
// step).
// The column steps/ping (control_cycles of the node's RobotStatus over the node blocks / encoder
// samples written meanwhile) checks that: 1.000 means every encoder triggered exactly one step, so
// every matched command is the one of the step that consumed that encoder. braking counts replies
// in protective stop (0: the node followed the person the whole round, the full control path).
// Per round and over all rounds: median and p99 of each kind and the ratio of the medians
// (target: <= 1.5).
//
// DDS domain 170 (latency benchmark; 170-179 belong to bench/latency and bench/scale: 170 here,
// 171 the scale run), config deploy/cyclonedds/loopback.xml.
//
//   bench_latency [--round-trips 10000] [--rounds 3] [--domain 170]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarmcare.h"
#include "swarmcare/launcher/process_group.h"
#include "swarmcare/msgs/messages.h"
#include "swarmcare/transport/dds/entity.h"
#include "swarmcare/transport/dds_bus.h"

namespace {

using namespace swarmcare;
using namespace swarmcare::transport;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kConfig = std::string("file://") + SWARMCARE_BENCH_LOOPBACK_CONFIG;
constexpr std::uint32_t kNodeTeam = 1, kEchoTeam = 2, kRobotId = 1;
constexpr int kWarmUpPings = 200;   // once, before the first round
constexpr int kBlock = 500;         // round trips per block; raw and node blocks alternate
constexpr int kBlockWarmUp = 20;    // uncounted pings at the start of each block

std::int64_t RealtimeNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

double MicrosSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// A raw C-API reader of one topic and writer of another, both in one team partition, with the
// topics' QoS from topics.h (the same QoS the DdsBus endpoints of the node get).
class RawPair {
 public:
  RawPair(dds_entity_t participant, const dds_topic_descriptor_t* read_type, TopicId read_id,
          const dds_topic_descriptor_t* write_type, TopicId write_id, std::uint32_t team)
      : waitset_(participant) {
    const std::string partition = "swarmcare.team." + std::to_string(team);
    const char* partitions[] = {partition.c_str()};
    dds::Qos pub_sub_qos;
    dds_qset_partition(pub_sub_qos.get(), 1, partitions);
    subscriber_ = dds::Entity(dds::Check(dds_create_subscriber(participant, pub_sub_qos.get(), nullptr),
                                         "dds_create_subscriber"));
    publisher_ = dds::Entity(dds::Check(dds_create_publisher(participant, pub_sub_qos.get(), nullptr),
                                        "dds_create_publisher"));
    const auto read_qos = dds::MakeQos(TopicQos(read_id));
    const auto write_qos = dds::MakeQos(TopicQos(write_id));
    read_topic_ = dds::Entity(dds::Check(
        dds_create_topic(participant, read_type, std::string(TopicOf(read_id).topic_name).c_str(),
                         read_qos->get(), nullptr),
        "dds_create_topic"));
    write_topic_ = dds::Entity(dds::Check(
        dds_create_topic(participant, write_type, std::string(TopicOf(write_id).topic_name).c_str(),
                         write_qos->get(), nullptr),
        "dds_create_topic"));
    reader_ = dds::Entity(dds::Check(
        dds_create_reader(subscriber_.get(), read_topic_.get(), read_qos->get(), nullptr), "dds_create_reader"));
    writer_ = dds::Entity(dds::Check(
        dds_create_writer(publisher_.get(), write_topic_.get(), write_qos->get(), nullptr), "dds_create_writer"));
    waitset_.Attach(dds::Check(
        dds_create_readcondition(reader_.get(), DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE |
                                                    DDS_ANY_INSTANCE_STATE),
        "dds_create_readcondition"));
  }

  // Takes one sample into `out` (plain structs without sequences: nothing to free).
  template <class Raw>
  bool TakeOne(Raw& out) {
    void* buffer[1] = {&out};
    dds_sample_info_t info;
    const dds_return_t n = dds::Check(dds_take(reader_.get(), buffer, &info, 1, 1), "dds_take");
    return n == 1 && info.valid_data;
  }
  template <class Raw>
  void Write(const Raw& sample) {
    dds::Check(dds_write(writer_.get(), &sample), "dds_write");
  }
  bool Wait(Duration timeout) { return waitset_.Wait(timeout) > 0; }

  bool WaitMatched(Duration timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      dds_publication_matched_status_t pub;
      dds_subscription_matched_status_t sub;
      dds::Check(dds_get_publication_matched_status(writer_.get(), &pub), "matched");
      dds::Check(dds_get_subscription_matched_status(reader_.get(), &sub), "matched");
      if (pub.current_count >= 1 && sub.current_count >= 1) return true;
      dds_sleepfor(DDS_MSECS(5));
    }
    return false;
  }

 private:
  dds::Entity subscriber_, publisher_, read_topic_, write_topic_, reader_, writer_;
  dds::WaitSet waitset_;
};

// The echo: every WheelEncoders of the echo team comes back as a WheelCommand with its stamp.
// Ends with its parent (ProcessGroup also SIGTERMs it).
int RunEcho(std::uint32_t domain) {
  dds::Participant participant(domain, kConfig, "bench_latency_echo");
  RawPair echo(participant.get(), &swarmcare_WheelEncoders_desc, TopicId::kWheelEncoders,
               &swarmcare_WheelCommand_desc, TopicId::kWheelCommand, kEchoTeam);
  const pid_t parent = getppid();
  swarmcare_WheelEncoders in{};
  swarmcare_WheelCommand out{};
  while (getppid() == parent) {
    if (!echo.Wait(1s)) continue;
    while (echo.TakeOne(in)) {
      out.team_id = in.team_id;
      out.robot_id = in.robot_id;
      out.stamp_ns = in.stamp_ns;
      out.sim_tick = in.sim_tick;
      echo.Write(out);
    }
  }
  return 0;
}

struct Stats {
  double median_us = 0.0, p99_us = 0.0;
  std::size_t count = 0;
};

Stats Summarize(std::vector<double> us) {
  Stats s;
  s.count = us.size();
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))]; };
  s.median_us = at(0.5);
  s.p99_us = at(0.99);
  return s;
}

// Raw ping-pong: WheelEncoders to the echo, its WheelCommand back (matched by stamp).
std::vector<double> RawRound(RawPair& ping, int round_trips, int warm_up) {
  swarmcare_WheelEncoders encoders{};
  encoders.team_id = kEchoTeam;
  encoders.robot_id = kRobotId;
  swarmcare_WheelCommand reply{};
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(round_trips));
  for (int i = -warm_up; i < round_trips; ++i) {
    encoders.stamp_ns = RealtimeNowNs();
    const auto start = Clock::now();
    ping.Write(encoders);
    bool got = false;
    while (!got) {
      if (!ping.Wait(1s)) throw std::runtime_error("echo did not answer within 1 s");
      while (ping.TakeOne(reply)) got = got || reply.stamp_ns == encoders.stamp_ns;
    }
    if (i >= 0) us.push_back(MicrosSince(start));
  }
  return us;
}

// The simulator side of one robot: its sensor topics in, its wheel command back.
class SimulatorSide {
 public:
  explicit SimulatorSide(DdsBus& bus)
      : encoders_(bus.CreateWriter<msgs::WheelEncoders>(Partition::Robot(kNodeTeam, kRobotId))),
        proximity_(bus.CreateWriter<msgs::ProximityRanges>(Partition::Robot(kNodeTeam, kRobotId))),
        rfid_(bus.CreateWriter<msgs::RfidFix>(Partition::Team(kNodeTeam))),
        scan_(bus.CreateWriter<msgs::ObstacleScan>(Partition::Robot(kNodeTeam, kRobotId))),
        commands_(bus.CreateReader<msgs::WheelCommand>(Partition::Team(kNodeTeam))),
        statuses_(bus.CreateReader<msgs::RobotStatus>(Partition::Team(kNodeTeam))) {}

  bool WaitMatched(Duration timeout) {
    return encoders_->WaitForReaders(1, timeout) && proximity_->WaitForReaders(1, timeout) &&
           rfid_->WaitForReaders(1, timeout) && scan_->WaitForReaders(1, timeout) &&
           commands_->WaitForWriters(1, timeout) && statuses_->WaitForWriters(1, timeout);
  }

  // The node's control-cycle count of its newest RobotStatus (published every 10th step), and
  // how many encoder samples this side had written when that status arrived: their ratio over a
  // round shows whether every encoder triggered exactly one control step (then the stamp match
  // cannot pick the command of a step that did not see the encoder).
  struct CycleMark {
    std::uint64_t control_cycles = 0;
    std::uint64_t encoders_written = 0;
  };
  CycleMark LatestCycles() {
    for (const auto& s : statuses_->Take())
      if (s.data.robot_id == kRobotId && s.data.control_cycles >= latest_.control_cycles)
        latest_ = {s.data.control_cycles, encoders_written_};
    return latest_;
  }

  // Publishes the slower sensor topics that are due at their simulator rates (50, 10, 30 Hz):
  // a robot standing at the origin, nothing in range, the person 1.5 m ahead.
  void PublishDueSensors() {
    const auto now = Clock::now();
    const std::int64_t stamp = RealtimeNowNs();
    if (now - last_proximity_ >= 20ms) {
      msgs::ProximityRanges p;
      p.team_id = kNodeTeam;
      p.robot_id = kRobotId;
      p.stamp_ns = stamp;
      p.max_range_m = 0.8;  // valid[] all false: no echo within range
      proximity_->Write(p);
      last_proximity_ = now;
    }
    if (now - last_rfid_ >= 100ms) {
      msgs::RfidFix fix;
      fix.team_id = kNodeTeam;
      fix.robot_id = kRobotId;
      fix.stamp_ns = stamp;
      fix.std_dev_m = 0.05;
      fix.valid = true;
      fix.kind = msgs::RfidFixKind::kRobotSelf;
      rfid_->Write(fix);
      fix.kind = msgs::RfidFixKind::kPersonTag;
      fix.x_m = 1.5;
      rfid_->Write(fix);
      last_rfid_ = now;
    }
    if (now - last_scan_ >= 33ms) {
      msgs::ObstacleScan s;
      s.team_id = kNodeTeam;
      s.robot_id = kRobotId;
      s.stamp_ns = stamp;
      s.eq8_status.fill(msgs::SectorStatus::kClear);
      s.max_range_m = 4.0;
      constexpr std::size_t kSectors = 8;  // perception's default fine_sector_count
      s.sector_width_rad = 1.0 / static_cast<double>(kSectors);
      s.first_sector_start_rad = -0.5;
      s.range_m.assign(kSectors, 0.0);
      s.approach_rate_raw_mps.assign(kSectors, 0.0);
      s.approach_rate_compensated_mps.assign(kSectors, 0.0);
      s.status.assign(kSectors, msgs::SectorStatus::kClear);
      scan_->Write(s);
      last_scan_ = now;
    }
  }

  // Writes one encoder sample and waits for the command of the control step it triggered.
  // Returns the round trip in µs; counts commands that came back braking.
  double RoundTrip() {
    PublishDueSensors();
    msgs::WheelEncoders e;
    e.team_id = kNodeTeam;
    e.robot_id = kRobotId;
    e.stamp_ns = RealtimeNowNs();
    const auto start = Clock::now();
    encoders_->Write(e);
    ++encoders_written_;
    while (true) {
      if (!commands_->WaitForData(1s)) throw std::runtime_error("robot node did not answer within 1 s");
      for (const auto& c : commands_->Take()) {
        if (c.data.robot_id != kRobotId || c.data.stamp_ns < e.stamp_ns) continue;
        const double us = MicrosSince(start);
        if (c.data.braking) ++braking_replies_;
        LatestCycles();  // outside the timed part: the status of this step came before its command
        return us;
      }
    }
  }

  std::uint64_t braking_replies() const { return braking_replies_; }
  void ResetCounters() { braking_replies_ = 0; }

 private:
  std::unique_ptr<Writer<msgs::WheelEncoders>> encoders_;
  std::unique_ptr<Writer<msgs::ProximityRanges>> proximity_;
  std::unique_ptr<Writer<msgs::RfidFix>> rfid_;
  std::unique_ptr<Writer<msgs::ObstacleScan>> scan_;
  std::unique_ptr<Reader<msgs::WheelCommand>> commands_;
  std::unique_ptr<Reader<msgs::RobotStatus>> statuses_;
  CycleMark latest_;
  std::uint64_t encoders_written_ = 0;
  Clock::time_point last_proximity_{}, last_rfid_{}, last_scan_{};
  std::uint64_t braking_replies_ = 0;
};

// Control steps and encoder samples between the first and the last status seen in node blocks.
struct StepCount {
  std::uint64_t steps = 0, encoders = 0;
};

// Returns the round trips; adds the node's control steps and the encoders written between the
// first and last status of the block (after its warm-up) to `count`.
std::vector<double> NodeRound(SimulatorSide& sim, int round_trips, int warm_up, StepCount* count) {
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(round_trips));
  SimulatorSide::CycleMark first;
  for (int i = -warm_up; i < round_trips; ++i) {
    if (i == 0) first = sim.LatestCycles();
    const double trip = sim.RoundTrip();
    if (i >= 0) us.push_back(trip);
  }
  const SimulatorSide::CycleMark last = sim.LatestCycles();
  count->steps += last.control_cycles - first.control_cycles;
  count->encoders += last.encoders_written - first.encoders_written;
  return us;
}

// A leader node configuration for team 1 robot 1 at the origin, with the default robot.
std::filesystem::path WriteNodeConfig(const std::filesystem::path& dir) {
  const auto path = dir / "robot-node-latency.pbtxt";
  std::ofstream out(path);
  out << "# written by bench_latency; see robot_node.proto\n"
      << "team_id: " << kNodeTeam << "\nrobot_id: " << kRobotId << "\nrole: LEADER\n"
      << "robot_config: \"" << SWARMCARE_BENCH_ROBOT_CONFIG << "\"\n"
      << "initial_x_m: 0\ninitial_y_m: 0\ninitial_heading_rad: 0\n";
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path;
}

int RunBenchmark(std::uint32_t domain, int round_trips, int rounds) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("swarmcare-bench-latency-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto node_config = WriteNodeConfig(dir);

  launcher::ProcessGroup children;
  const std::map<std::string, std::string> env{{"CYCLONEDDS_URI", kConfig}};
  children.Start({"echo", {"/proc/self/exe", "--echo", "--domain", std::to_string(domain)}, env,
                  (dir / "echo.log").string()});
  children.Start({"robot-node",
                  {SWARMCARE_BENCH_ROBOT_NODE_EXE, "--config", node_config.string(), "--domain",
                   std::to_string(domain), "--dds-config", kConfig, "--log-level", "warn"},
                  env, (dir / "robot-node.log").string()});

  dds::Participant raw_participant(domain, kConfig, "bench_latency_raw_ping");
  RawPair raw_ping(raw_participant.get(), &swarmcare_WheelCommand_desc, TopicId::kWheelCommand,
                   &swarmcare_WheelEncoders_desc, TopicId::kWheelEncoders, kEchoTeam);
  DdsBusOptions bus_options;
  bus_options.domain_id = domain;
  bus_options.cyclone_config = kConfig;
  bus_options.participant_name = "bench_latency_simulator_side";
  DdsBus bus(bus_options);
  SimulatorSide sim(bus);
  if (!raw_ping.WaitMatched(20s)) throw std::runtime_error("echo process not matched in 20 s");
  if (!sim.WaitMatched(20s))
    throw std::runtime_error("robot node not matched in 20 s (log: " + (dir / "robot-node.log").string() + ")");
  // Let the node see every input once (start-up ends, it follows the person); warm both paths up.
  for (auto end = Clock::now() + 500ms; Clock::now() < end;) sim.RoundTrip();
  RawRound(raw_ping, 0, kWarmUpPings);
  StepCount warm_up_count;
  NodeRound(sim, 0, kWarmUpPings, &warm_up_count);

  std::printf("bench_latency: %d rounds x %d round trips of each kind, in alternating blocks of %d (+%d warm-up "
              "each), domain %u; load average %s\n",
              rounds, round_trips, kBlock, kBlockWarmUp, domain, LoadAverage().c_str());
  std::printf("%-6s %14s %11s %15s %12s %12s %10s %11s\n", "round", "raw_median_us", "raw_p99_us",
              "node_median_us", "node_p99_us", "median_ratio", "braking", "steps/ping");
  std::vector<double> all_raw, all_node;
  for (int r = 1; r <= rounds; ++r) {
    // Blocks of kBlock round trips, raw and node alternating (and which goes first alternating),
    // so both kinds see the same machine load within a round.
    std::vector<double> raw, node;
    StepCount count;
    sim.ResetCounters();
    for (int done = 0, b = 0; done < round_trips; done += kBlock, ++b) {
      const int n = std::min(kBlock, round_trips - done);
      auto raw_block = [&] {
        const auto v = RawRound(raw_ping, n, kBlockWarmUp);
        raw.insert(raw.end(), v.begin(), v.end());
      };
      auto node_block = [&] {
        const auto v = NodeRound(sim, n, kBlockWarmUp, &count);
        node.insert(node.end(), v.begin(), v.end());
      };
      if (b % 2 == 0) {
        raw_block();
        node_block();
      } else {
        node_block();
        raw_block();
      }
    }
    const double steps_per_encoder =
        static_cast<double>(count.steps) / static_cast<double>(std::max<std::uint64_t>(1, count.encoders));
    const Stats rs = Summarize(raw), ns = Summarize(node);
    std::printf("%-6d %14.1f %11.1f %15.1f %12.1f %12.2f %10llu %11.3f\n", r, rs.median_us, rs.p99_us,
                ns.median_us, ns.p99_us, ns.median_us / rs.median_us,
                static_cast<unsigned long long>(sim.braking_replies()), steps_per_encoder);
    all_raw.insert(all_raw.end(), raw.begin(), raw.end());
    all_node.insert(all_node.end(), node.begin(), node.end());
  }
  const Stats rs = Summarize(all_raw), ns = Summarize(all_node);
  std::printf("%-6s %14.1f %11.1f %15.1f %12.1f %12.2f\n", "all", rs.median_us, rs.p99_us, ns.median_us,
              ns.p99_us, ns.median_us / rs.median_us);
  std::printf("raw Cyclone ping-pong (WheelEncoders -> echo -> WheelCommand), %zu round trips: median %.1f us, "
              "p99 %.1f us\n",
              rs.count, rs.median_us, rs.p99_us);
  std::printf("encoders -> swarmcare-robot-node control step -> WheelCommand, %zu round trips: median %.1f us, "
              "p99 %.1f us\n",
              ns.count, ns.median_us, ns.p99_us);
  const double ratio = ns.median_us / rs.median_us;
  std::printf("median ratio node/raw = %.2f (target <= 1.50: %s); load average after %s\n", ratio,
              ratio <= 1.5 ? "met" : "MISSED", LoadAverage().c_str());
  children.StopAll();
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Latency of the robot node's control loop over DDS vs a raw Cyclone ping-pong"};
  std::uint32_t domain = 170;
  int round_trips = 10000, rounds = 3;
  bool echo = false;
  app.add_option("--domain", domain, "DDS domain id (bench/latency and bench/scale own 170-179)")
      ->check(CLI::Range(170, 179));
  app.add_option("--round-trips", round_trips, "Round trips per round and kind")->check(CLI::Range(1, 10'000'000));
  app.add_option("--rounds", rounds, "Alternating raw/node rounds")->check(CLI::Range(1, 100));
  app.add_flag("--echo", echo, "Run as the raw echo process (internal)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (echo) return RunEcho(domain);
    return RunBenchmark(domain, round_trips, rounds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_latency: %s\n", e.what());
    return 1;
  }
}
