// Tests of libs/transport: the topic table, Cyclone config selection, the Bus semantics on both
// implementations (the same typed tests run on InProcessBus and DdsBus), and DDS-only facts:
// every topic type round-trips through a second process field by field, a 640x480 depth frame
// survives, liveliness loss is reported when a writer's participant goes (cleanly or killed),
// deadline misses are counted, and a failing C call throws with dds_strretcode text.
//
// DDS domain ids used by this suite: 100-129 (other suites: pick another range).
//   100-115  typed Bus semantics tests (DdsBus instantiation), one id per test (0-12 used)
//   116-129  DDS-only tests, one id per test (116-125 used; 123-124 inside network namespaces)
// Every participant uses deploy/cyclonedds/loopback.xml (127.0.0.1 only, no multicast).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "swarmcare.h"  // idlc-generated: a raw descriptor for the error-path test
#include "swarmcare/transport/cyclone_config.h"
#include "swarmcare/transport/dds/entity.h"
#include "swarmcare/transport/dds_bus.h"
#include "swarmcare/transport/in_process_bus.h"

extern char** environ;

namespace swarmcare::transport {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::string kLoopbackConfigUri = std::string("file://") + SWARMCARE_TEST_LOOPBACK_CONFIG;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---- topic table ------------------------------------------------------------------------------

TEST(TopicTable, NamesAreUniqueAndTypesMatchTheIdl) {
  std::set<std::string_view> names;
  std::set<std::string_view> types;
  for (const TopicInfo& info : kTopics) {
    EXPECT_TRUE(names.insert(info.topic_name).second) << info.topic_name;
    EXPECT_TRUE(types.insert(info.type_name).second) << info.type_name;
    EXPECT_TRUE(info.type_name.starts_with("swarmcare::")) << info.type_name;
  }
  // Every type name is a struct of idl/swarmcare.idl.
  const std::string idl = ReadFile(SWARMCARE_TEST_IDL_FILE);
  for (const TopicInfo& info : kTopics) {
    const std::string struct_decl =
        "struct " + std::string(info.type_name.substr(std::string_view("swarmcare::").size())) +
        " {";
    EXPECT_NE(idl.find(struct_decl), std::string::npos) << struct_decl;
  }
  EXPECT_EQ(TopicOf<msgs::RobotPose>().id, TopicId::kRobotPose);
  EXPECT_EQ(TopicOf<msgs::SimTick>().scope, PartitionScope::kSimulation);
}

// The IDL text without // comments.
std::string IdlWithoutComments() {
  return std::regex_replace(ReadFile(SWARMCARE_TEST_IDL_FILE), std::regex("//[^\n]*"), "");
}

TEST(TopicTable, IdlDeclaresNoExtensibleTypes) {
  const std::string idl = IdlWithoutComments();
  ASSERT_NE(idl.find("module swarmcare"), std::string::npos);
  for (const char* forbidden : {"@appendable", "@mutable", "@optional"}) {
    EXPECT_EQ(idl.find(forbidden), std::string::npos) << forbidden;
  }
  // Every struct is explicitly @final.
  const std::regex struct_re(R"(\n\s*(@\w+\s+)*struct\s+\w+)");
  for (auto it = std::sregex_iterator(idl.begin(), idl.end(), struct_re);
       it != std::sregex_iterator(); ++it) {
    EXPECT_NE(it->str().find("@final"), std::string::npos) << it->str();
  }
}

TEST(TopicTable, TopicsMarkdownMirrorsTheTable) {
  const std::string markdown = ReadFile(SWARMCARE_TEST_TOPICS_MD);
  ASSERT_FALSE(markdown.empty());
  for (const TopicInfo& info : kTopics) {
    // One table row per topic: | `name` | `type` | keys | partition | profile | deadline | rate |
    const std::string row_start = "| `" + std::string(info.topic_name) + "` | `" +
                                  std::string(info.type_name) + "` | " + std::string(info.keys) +
                                  " | ";
    const auto row = markdown.find(row_start);
    ASSERT_NE(row, std::string::npos) << "missing row for " << info.topic_name;
    const std::string line = markdown.substr(row, markdown.find('\n', row) - row);
    EXPECT_NE(line.find(std::string(ProfileName(info.profile))), std::string::npos) << line;
    const char* scope = info.scope == PartitionScope::kTeam    ? " | team | "
                        : info.scope == PartitionScope::kRobot ? " | robot | "
                                                               : " | simulation | ";
    EXPECT_NE(line.find(scope), std::string::npos) << line;
    const std::string deadline =
        info.deadline == kInfinite
            ? std::string("none")
            : std::to_string(
                  std::chrono::duration_cast<std::chrono::milliseconds>(info.deadline).count()) +
                  " ms";
    EXPECT_NE(line.find(deadline), std::string::npos) << line;
  }
}

TEST(TopicTable, ProfilesFollowTheirRoles) {
  const QosPolicy control = ProfilePolicy(QosProfile::kControl);
  EXPECT_EQ(control.history, History::kKeepLast);
  EXPECT_EQ(control.history_depth, 1);
  for (const TopicInfo& info : kTopics) {
    if (info.profile == QosProfile::kControl && info.rate != "10 Hz") {
      // Silence is reported before the 150 ms protective stop.
      EXPECT_LT(info.deadline, 150ms) << info.topic_name;
    }
  }
  const QosPolicy roles = ProfilePolicy(QosProfile::kRoleAssignment);
  EXPECT_EQ(roles.reliability, Reliability::kReliable);
  EXPECT_EQ(roles.durability, Durability::kTransientLocal);
  EXPECT_EQ(roles.ownership, Ownership::kExclusive);
  EXPECT_EQ(ProfilePolicy(QosProfile::kDepthFrame).reliability, Reliability::kBestEffort);
  EXPECT_EQ(ProfilePolicy(QosProfile::kTeamState).durability, Durability::kTransientLocal);
  EXPECT_GE(ProfilePolicy(QosProfile::kTick).history_depth, 16);
}

// ---- Cyclone configuration ----------------------------------------------------------------

TEST(CycloneConfig, ExplicitBeatsEnvironmentBeatsDefault) {
  const std::vector<std::string> candidates = {"/nonexistent/loopback.xml",
                                               SWARMCARE_TEST_LOOPBACK_CONFIG};
  auto choice = SelectCycloneConfig(std::string("/etc/a.xml"), std::string("file:///b.xml"),
                                    candidates);
  EXPECT_EQ(choice.source, CycloneConfigChoice::Source::kExplicit);
  EXPECT_EQ(choice.config, "file:///etc/a.xml");

  choice = SelectCycloneConfig(std::nullopt, std::string("file:///b.xml"), candidates);
  EXPECT_EQ(choice.source, CycloneConfigChoice::Source::kEnvironment);
  EXPECT_EQ(choice.config, "file:///b.xml");

  // Empty values count as unset; the first existing candidate wins.
  choice = SelectCycloneConfig(std::string(""), std::string(""), candidates);
  EXPECT_EQ(choice.source, CycloneConfigChoice::Source::kDefaultLoopback);
  EXPECT_EQ(choice.config, kLoopbackConfigUri);

  // XML fragments pass unchanged.
  choice = SelectCycloneConfig(std::string("<Tracing/>"), std::nullopt, candidates);
  EXPECT_EQ(choice.config, "<Tracing/>");

  EXPECT_THROW(SelectCycloneConfig(std::nullopt, std::nullopt, {"/nonexistent/a.xml"}),
               ConfigError);
}

TEST(CycloneConfig, ProcessDefaultFindsTheShippedLoopbackFile) {
  const auto candidates = DefaultLoopbackConfigCandidates();
  ASSERT_FALSE(candidates.empty());
  const auto choice = SelectCycloneConfig(std::nullopt, std::nullopt, candidates);
  EXPECT_TRUE(choice.config.ends_with("deploy/cyclonedds/loopback.xml")) << choice.config;
}

TEST(CycloneConfig, LoopbackFileStaysOnLoopback) {
  const std::string xml = ReadFile(SWARMCARE_TEST_LOOPBACK_CONFIG);
  EXPECT_NE(xml.find(R"(<NetworkInterface address="127.0.0.1")"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Peer address="127.0.0.1"/>)"), std::string::npos);
  const std::regex max_index(R"(<MaxAutoParticipantIndex>(\d+)</MaxAutoParticipantIndex>)");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(xml, match, max_index));
  EXPECT_GE(std::stoi(match[1].str()), 63);  // indices 0..N: at least 64 processes
}

TEST(CycloneConfig, NoConfigNamesARealInterface) {
  const std::regex real_interface(R"(name\s*=\s*"(eth|en|wl)[^"]*")");
  for (const char* file : {"loopback.xml", "lan-multicast.xml", "lan-unicast.xml"}) {
    const std::string xml = ReadFile(std::string(SWARMCARE_TEST_CONFIG_DIR) + "/" + file);
    ASSERT_FALSE(xml.empty()) << file;
    EXPECT_FALSE(std::regex_search(xml, real_interface)) << file;
  }
}

// ---- Bus semantics, on both implementations -------------------------------------------------

struct InProcessBusMaker {
  static constexpr bool kIsDds = false;
  static std::unique_ptr<Bus> Make(std::uint32_t) { return std::make_unique<InProcessBus>(); }
  // In-process delivery is synchronous: no waiting needed, so waits are short.
  static constexpr Duration kDeliveryWait = 0ms;
};

struct DdsBusMaker {
  static constexpr bool kIsDds = true;
  static std::unique_ptr<Bus> Make(std::uint32_t domain_id) {
    DdsBusOptions options;
    options.domain_id = domain_id;
    options.cyclone_config = kLoopbackConfigUri;
    options.participant_name = "transport_test";
    return std::make_unique<DdsBus>(options);
  }
  static constexpr Duration kDeliveryWait = 2s;
};

template <class Maker>
class BusSemantics : public ::testing::Test {
 protected:
  // Each test passes its own index 0..15 -> DDS domain 100 + index.
  std::unique_ptr<Bus> MakeBus(std::uint32_t test_index) { return Maker::Make(100 + test_index); }
  static constexpr Duration kWait = Maker::kDeliveryWait;

  // Waits until the reader holds `count` samples (DDS delivers asynchronously), then takes them.
  template <class T>
  static std::vector<Sample<T>> TakeAtLeast(Reader<T>& reader, std::size_t count) {
    std::vector<Sample<T>> all;
    const auto end = Clock::now() + kWait + 10ms;
    while (all.size() < count && Clock::now() < end) {
      reader.WaitForData(10ms);
      for (auto& s : reader.Take()) all.push_back(std::move(s));
    }
    return all;
  }
};

using BusMakers = ::testing::Types<InProcessBusMaker, DdsBusMaker>;
class BusMakerNames {
 public:
  template <class T>
  static std::string GetName(int) {
    return T::kIsDds ? "Dds" : "InProcess";
  }
};
TYPED_TEST_SUITE(BusSemantics, BusMakers, BusMakerNames);

ReaderOptions ReaderWithDepth(std::int32_t depth) {
  ReaderOptions options;
  options.history_depth = depth;
  return options;
}

ReaderOptions ReaderWithDeadline(Duration deadline) {
  ReaderOptions options;
  options.deadline = deadline;
  return options;
}

WriterOptions WriterWithStrength(std::int32_t strength) {
  WriterOptions options;
  options.ownership_strength = strength;
  return options;
}

msgs::RobotPose Pose(std::uint32_t robot_id, double x_m) {
  msgs::RobotPose pose;
  pose.team_id = 1;
  pose.robot_id = robot_id;
  pose.x_m = x_m;
  return pose;
}

TYPED_TEST(BusSemantics, KeepLastOneHoldsTheNewestSamplePerKey) {
  auto bus = this->MakeBus(0);
  auto writer = bus->template CreateWriter<msgs::RobotPose>(Partition::Team(1));
  auto reader = bus->template CreateReader<msgs::RobotPose>(Partition::Team(1));
  ASSERT_TRUE(writer->WaitForReaders(1, this->kWait));
  // All writes land before the first take: the reliable writer's last-1 history per instance
  // may drop older samples, the reader's last-1 cache certainly does.
  for (double x = 1.0; x <= 3.0; x += 1.0) writer->Write(Pose(1, x));
  writer->Write(Pose(2, 10.0));
  std::this_thread::sleep_for(TypeParam::kIsDds ? 200ms : 0ms);
  auto samples = reader->Take();
  ASSERT_EQ(samples.size(), 2u);  // one per robot, never one robot displacing the other
  std::map<std::uint32_t, double> x_by_robot;
  for (const auto& s : samples) x_by_robot[s.data.robot_id] = s.data.x_m;
  EXPECT_EQ(x_by_robot.at(1), 3.0);
  EXPECT_EQ(x_by_robot.at(2), 10.0);
  EXPECT_TRUE(reader->Take().empty());
}

TYPED_TEST(BusSemantics, KeepLastNHoldsTheLastNInOrder) {
  auto bus = this->MakeBus(1);
  auto reader = bus->template CreateReader<msgs::SimTick>(Partition::Simulation(),
                                                          ReaderWithDepth(3));
  auto writer = bus->template CreateWriter<msgs::SimTick>(Partition::Simulation());
  ASSERT_TRUE(writer->WaitForReaders(1, this->kWait));
  for (std::uint64_t tick = 1; tick <= 5; ++tick) {
    msgs::SimTick sample;
    sample.sim_tick = tick;
    writer->Write(sample);
  }
  std::this_thread::sleep_for(TypeParam::kIsDds ? 200ms : 0ms);
  const auto samples = reader->Take();
  ASSERT_EQ(samples.size(), 3u);
  EXPECT_EQ(samples[0].data.sim_tick, 3u);
  EXPECT_EQ(samples[1].data.sim_tick, 4u);
  EXPECT_EQ(samples[2].data.sim_tick, 5u);
}

TYPED_TEST(BusSemantics, LateJoinerGetsTransientLocalSampleButNotVolatileOne) {
  auto bus = this->MakeBus(2);
  auto health_writer = bus->template CreateWriter<msgs::FormationHealth>(Partition::Team(4));
  auto pose_writer = bus->template CreateWriter<msgs::RobotPose>(Partition::Team(4));
  msgs::FormationHealth health;
  health.team_id = 4;
  health.team_status = msgs::TeamStatus::kDegraded;
  health.reason = "robot 2 stale";
  health_writer->Write(health);
  pose_writer->Write(Pose(1, 1.0));

  auto health_reader = bus->template CreateReader<msgs::FormationHealth>(Partition::Team(4));
  auto pose_reader = bus->template CreateReader<msgs::RobotPose>(Partition::Team(4));
  const auto samples = this->TakeAtLeast(*health_reader, 1);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].data, health);
  ASSERT_TRUE(pose_reader->WaitForWriters(1, this->kWait));
  EXPECT_FALSE(pose_reader->WaitForData(TypeParam::kIsDds ? 300ms : 0ms));
}

TYPED_TEST(BusSemantics, ExclusiveOwnershipStrongestWinsAndWeakerTakesOver) {
  auto bus = this->MakeBus(3);
  auto reader = bus->template CreateReader<msgs::RoleAssignment>(Partition::Team(1));
  auto weak = bus->template CreateWriter<msgs::RoleAssignment>(
      Partition::Team(1), WriterWithStrength(1));
  auto strong = bus->template CreateWriter<msgs::RoleAssignment>(
      Partition::Team(1), WriterWithStrength(10));
  ASSERT_TRUE(reader->WaitForWriters(2, this->kWait));
  msgs::RoleAssignment roles;
  roles.team_id = 1;

  roles.epoch = 2;
  roles.supervisor_id = 10;
  strong->Write(roles);
  auto samples = this->TakeAtLeast(*reader, 1);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].data.epoch, 2u);

  roles.epoch = 3;
  roles.supervisor_id = 1;
  weak->Write(roles);  // the strong writer owns the instance: dropped
  EXPECT_FALSE(reader->WaitForData(TypeParam::kIsDds ? 300ms : 0ms));
  EXPECT_TRUE(reader->Take().empty());

  strong.reset();  // the active supervisor goes away
  const auto end = Clock::now() + this->kWait;
  while (reader->Status().matched_writers > 1 && Clock::now() < end) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(reader->Status().matched_writers, 1u);
  roles.epoch = 4;
  weak->Write(roles);  // the standby takes over
  samples = this->TakeAtLeast(*reader, 1);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].data.epoch, 4u);
  EXPECT_EQ(samples[0].data.supervisor_id, 1u);
}

TYPED_TEST(BusSemantics, LateJoinerSeesOnlyTheStrongestOwnersAssignment) {
  auto bus = this->MakeBus(4);
  auto weak = bus->template CreateWriter<msgs::RoleAssignment>(
      Partition::Team(1), WriterWithStrength(1));
  auto strong = bus->template CreateWriter<msgs::RoleAssignment>(
      Partition::Team(1), WriterWithStrength(10));
  msgs::RoleAssignment roles;
  roles.team_id = 1;
  roles.epoch = 7;
  roles.supervisor_id = 10;
  strong->Write(roles);
  roles.epoch = 5;
  roles.supervisor_id = 1;
  weak->Write(roles);

  auto reader = bus->template CreateReader<msgs::RoleAssignment>(Partition::Team(1));
  ASSERT_TRUE(reader->WaitForWriters(2, this->kWait));
  // DDS: both writers' histories arrive in either order; give both time to land.
  std::this_thread::sleep_for(TypeParam::kIsDds ? 300ms : 0ms);
  const auto samples = reader->Take();
  ASSERT_GE(samples.size(), 1u);
  EXPECT_EQ(samples.back().data.supervisor_id, 10u);
  EXPECT_EQ(samples.back().data.epoch, 7u);
}

TYPED_TEST(BusSemantics, PartitionsIsolateTeamsAndAllTeamsSeesEvery) {
  auto bus = this->MakeBus(5);
  auto team1_writer = bus->template CreateWriter<msgs::RobotPose>(Partition::Team(1));
  auto team2_reader = bus->template CreateReader<msgs::RobotPose>(Partition::Team(2));
  auto all_reader = bus->template CreateReader<msgs::RobotPose>(Partition::AllTeams());
  ASSERT_TRUE(team1_writer->WaitForReaders(1, this->kWait));
  team1_writer->Write(Pose(3, 1.5));
  const auto samples = this->TakeAtLeast(*all_reader, 1);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].data.robot_id, 3u);
  EXPECT_EQ(team2_reader->Status().matched_writers, 0u);
  EXPECT_FALSE(team2_reader->WaitForData(TypeParam::kIsDds ? 200ms : 0ms));
}

TYPED_TEST(BusSemantics, SameRobotIdInTwoTeamsStaysTwoInstances) {
  auto bus = this->MakeBus(11);
  auto team1 = bus->template CreateWriter<msgs::RobotPose>(Partition::Team(1));
  auto team2 = bus->template CreateWriter<msgs::RobotPose>(Partition::Team(2));
  auto all = bus->template CreateReader<msgs::RobotPose>(Partition::AllTeams());
  ASSERT_TRUE(all->WaitForWriters(2, this->kWait));
  msgs::RobotPose pose = Pose(1, 1.0);
  team1->Write(pose);
  pose.team_id = 2;
  pose.x_m = 2.0;
  team2->Write(pose);
  const auto samples = this->TakeAtLeast(*all, 2);
  ASSERT_EQ(samples.size(), 2u);  // keep-last-1 per (team_id, robot_id), not per robot_id
  EXPECT_NE(samples[0].data.team_id, samples[1].data.team_id);
}

TYPED_TEST(BusSemantics, WaitSetWakesOnAnyAttachedReader) {
  auto bus = this->MakeBus(12);
  auto poses = bus->template CreateReader<msgs::RobotPose>(Partition::Team(1));
  auto scans = bus->template CreateReader<msgs::ObstacleScan>(Partition::Robot(1, 1));
  auto waitset = bus->CreateWaitSet();
  waitset->Attach(*poses);
  waitset->Attach(*scans);
  const auto start = Clock::now();
  EXPECT_FALSE(waitset->Wait(50ms));
  EXPECT_GE(Clock::now() - start, 45ms);

  auto scan_writer = bus->template CreateWriter<msgs::ObstacleScan>(Partition::Robot(1, 1));
  ASSERT_TRUE(scan_writer->WaitForReaders(1, this->kWait));
  msgs::ObstacleScan scan;
  scan.team_id = 1;
  scan_writer->Write(scan);
  EXPECT_TRUE(waitset->Wait(this->kWait + 10ms));
  EXPECT_TRUE(poses->Take().empty());
  EXPECT_EQ(scans->Take().size(), 1u);
  EXPECT_FALSE(waitset->Wait(0ms));  // nothing unread any more

  // A reader of another bus (another InProcessBus, or another implementation) is refused.
  InProcessBus other_bus;
  auto foreign = other_bus.CreateReader<msgs::RobotPose>(Partition::Team(1));
  EXPECT_THROW(waitset->Attach(*foreign), std::invalid_argument);
}

TYPED_TEST(BusSemantics, WaitForDataTimesOut) {
  auto bus = this->MakeBus(6);
  auto reader = bus->template CreateReader<msgs::WheelCommand>(Partition::Team(1));
  const auto start = Clock::now();
  EXPECT_FALSE(reader->WaitForData(50ms));
  const auto waited = Clock::now() - start;
  EXPECT_GE(waited, 45ms);
  EXPECT_LT(waited, 1s);
  EXPECT_FALSE(reader->WaitForWriters(1, 20ms));
}

TYPED_TEST(BusSemantics, ReadLeavesSamplesTakeRemovesThem) {
  auto bus = this->MakeBus(7);
  auto writer = bus->template CreateWriter<msgs::RobotStatus>(Partition::Team(1));
  auto reader = bus->template CreateReader<msgs::RobotStatus>(Partition::Team(1));
  ASSERT_TRUE(writer->WaitForReaders(1, this->kWait));
  msgs::RobotStatus status;
  status.team_id = 1;
  status.robot_id = 2;
  status.mode = msgs::RobotMode::kProtectiveStop;
  writer->Write(status);
  ASSERT_TRUE(reader->WaitForData(this->kWait + 10ms));
  EXPECT_EQ(reader->Read().size(), 1u);
  EXPECT_FALSE(reader->WaitForData(0ms));  // nothing unread any more
  const auto again = reader->Read();
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].data, status);
  EXPECT_EQ(reader->Take().size(), 1u);
  EXPECT_TRUE(reader->Read().empty());
}

TYPED_TEST(BusSemantics, ReaderAskingForShorterDeadlineThanOfferedDoesNotMatch) {
  auto bus = this->MakeBus(8);
  auto writer = bus->template CreateWriter<msgs::RobotPose>(Partition::Team(1));  // 100 ms
  auto strict = bus->template CreateReader<msgs::RobotPose>(Partition::Team(1),
                                                            ReaderWithDeadline(50ms));
  auto lenient = bus->template CreateReader<msgs::RobotPose>(Partition::Team(1),
                                                             ReaderWithDeadline(200ms));
  EXPECT_TRUE(lenient->WaitForWriters(1, this->kWait));
  EXPECT_FALSE(strict->WaitForWriters(1, TypeParam::kIsDds ? 300ms : 0ms));
}

TYPED_TEST(BusSemantics, LivelinessCallbackSeesAWriterLeave) {
  auto bus = this->MakeBus(9);
  std::atomic<int> lost{0};
  std::atomic<int> gained{0};
  ReaderOptions options;
  options.on_liveliness_changed = [&](const LivelinessChange& change) {
    if (change.alive_count_change > 0) gained += change.alive_count_change;
    if (change.alive_count_change < 0) lost -= change.alive_count_change;
  };
  auto reader = bus->template CreateReader<msgs::ObstacleScan>(Partition::Robot(1, 1), options);
  auto writer = bus->template CreateWriter<msgs::ObstacleScan>(Partition::Robot(1, 1));
  msgs::ObstacleScan scan;
  scan.team_id = 1;
  writer->Write(scan);  // DDS: liveliness is learnt from the writer's first message
  ASSERT_TRUE(reader->WaitForData(this->kWait + 10ms));
  const auto end = Clock::now() + this->kWait;
  while (gained.load() < 1 && Clock::now() < end) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(gained.load(), 1);
  writer.reset();
  const auto end2 = Clock::now() + this->kWait;
  while (lost.load() < 1 && Clock::now() < end2) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(lost.load(), 1);
  EXPECT_EQ(reader->Status().liveliness_lost_events, 1u);
}

TYPED_TEST(BusSemantics, PartitionMisuseIsRejected) {
  auto bus = this->MakeBus(10);
  EXPECT_THROW(bus->template CreateWriter<msgs::RobotPose>(Partition::AllTeams()),
               std::invalid_argument);
  EXPECT_THROW(bus->template CreateReader<msgs::RobotPose>(Partition::Simulation()),
               std::invalid_argument);
  EXPECT_THROW(bus->template CreateWriter<msgs::SimTick>(Partition::Team(1)),
               std::invalid_argument);
  EXPECT_THROW(bus->template CreateWriter<msgs::RobotPose>(
                   Partition::Team(1), WriterWithStrength(3)),
               std::invalid_argument);
  EXPECT_THROW(bus->template CreateReader<msgs::RobotPose>(Partition::Team(1),
                                                           ReaderWithDepth(0)),
               std::invalid_argument);
  // Robot-scoped topics live in robot partitions, team-scoped ones in team partitions.
  EXPECT_THROW(bus->template CreateReader<msgs::WheelEncoders>(Partition::Team(1)), std::invalid_argument);
  EXPECT_THROW(bus->template CreateWriter<msgs::DepthFrame>(Partition::Team(1)), std::invalid_argument);
  EXPECT_THROW(bus->template CreateWriter<msgs::RobotPose>(Partition::Robot(1, 1)), std::invalid_argument);
  EXPECT_THROW(bus->template CreateReader<msgs::RobotStatus>(Partition::TeamRobots(1)), std::invalid_argument);
  EXPECT_THROW(bus->template CreateWriter<msgs::ObstacleScan>(Partition::TeamRobots(1)), std::invalid_argument);
}

// A robot's own partition carries only its samples; TeamRobots(t) reads every robot of team t,
// AllTeams every robot of every team. (Team 1 and team 11 share a prefix: no cross-match.)
TYPED_TEST(BusSemantics, RobotPartitionsCarryOneRobotAndWildcardsReadMany) {
  auto bus = this->MakeBus(13);
  auto robot_1 = bus->template CreateWriter<msgs::WheelEncoders>(Partition::Robot(1, 1));
  auto robot_2 = bus->template CreateWriter<msgs::WheelEncoders>(Partition::Robot(1, 2));
  auto team_11 = bus->template CreateWriter<msgs::WheelEncoders>(Partition::Robot(11, 1));
  auto own = bus->template CreateReader<msgs::WheelEncoders>(Partition::Robot(1, 2));
  auto team = bus->template CreateReader<msgs::WheelEncoders>(Partition::TeamRobots(1));
  auto all = bus->template CreateReader<msgs::WheelEncoders>(Partition::AllTeams());
  ASSERT_TRUE(all->WaitForWriters(3, this->kWait));
  ASSERT_TRUE(team->WaitForWriters(2, this->kWait));
  ASSERT_TRUE(own->WaitForWriters(1, this->kWait));
  robot_1->Write({1, 1, 10, 1, 0.1, 0.1, 0, 0});
  robot_2->Write({1, 2, 10, 1, 0.2, 0.2, 0, 0});
  team_11->Write({11, 1, 10, 1, 0.3, 0.3, 0, 0});
  const auto everything = this->TakeAtLeast(*all, 3);
  EXPECT_EQ(everything.size(), 3u);
  const auto of_team = this->TakeAtLeast(*team, 2);
  ASSERT_EQ(of_team.size(), 2u);
  for (const auto& sample : of_team) EXPECT_EQ(sample.data.team_id, 1u);
  const auto mine = this->TakeAtLeast(*own, 1);
  ASSERT_EQ(mine.size(), 1u);
  EXPECT_EQ(mine[0].data.robot_id, 2u);
  EXPECT_EQ(own->Status().matched_writers, 1u);
  EXPECT_FALSE(own->WaitForData(TypeParam::kIsDds ? 200ms : 0ms));  // nothing else arrives
}


// Write(T&&) (the simulator gives its depth frames up): the last matched reader gets the sample
// moved in, every other one a copy, all equal to what was written; without readers it is a no-op.
TEST(InProcessBus, MovingWriteDeliversTheSameSampleToEveryReader) {
  InProcessBus bus;
  auto writer = bus.CreateWriter<msgs::DepthFrame>(Partition::Robot(1, 2));
  msgs::DepthFrame frame;
  frame.team_id = 1;
  frame.robot_id = 2;
  frame.width = 640;
  frame.height = 480;
  frame.data.assign(640 * 480, 0);
  for (std::size_t i = 0; i < frame.data.size(); ++i) frame.data[i] = static_cast<std::uint16_t>(i * 7);
  const msgs::DepthFrame written = frame;
  msgs::DepthFrame unread = frame;
  writer->Write(std::move(unread));  // nobody matched yet

  auto first = bus.CreateReader<msgs::DepthFrame>(Partition::Robot(1, 2));
  msgs::DepthFrame to_one = frame;
  writer->Write(std::move(to_one));
  auto got = first->Take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data, written);

  auto second = bus.CreateReader<msgs::DepthFrame>(Partition::Robot(1, 2));
  msgs::DepthFrame to_two = frame;
  writer->Write(std::move(to_two));
  got = first->Take();
  auto got_second = second->Take();
  ASSERT_EQ(got.size(), 1u);
  ASSERT_EQ(got_second.size(), 1u);
  EXPECT_EQ(got[0].data, written);
  EXPECT_EQ(got_second[0].data, written);
  // The copying overload leaves the caller's sample alone.
  writer->Write(frame);
  EXPECT_EQ(frame, written);
  EXPECT_EQ(first->Take().at(0).data, written);
}

TEST(InProcessBus, SameCallsGiveTheSameSamplesAndInfos) {
  // The batch runner's guarantee: with a simulated clock, two runs are identical, SampleInfo
  // included.
  auto run = [] {
    std::int64_t sim_time_ns = 0;
    InProcessBus bus(InProcessBus::Options{[&] { return sim_time_ns; }});
    auto reader = bus.CreateReader<msgs::RobotPose>(Partition::AllTeams(), ReaderWithDepth(4));
    auto writer_a = bus.CreateWriter<msgs::RobotPose>(Partition::Team(1));
    auto writer_b = bus.CreateWriter<msgs::RobotPose>(Partition::Team(2));
    std::vector<std::tuple<std::uint32_t, std::uint32_t, double, std::int64_t, std::uint64_t>> log;
    for (int step = 0; step < 50; ++step) {
      sim_time_ns += 10'000'000;
      msgs::RobotPose pose = Pose(static_cast<std::uint32_t>(step % 3), 0.1 * step);
      pose.team_id = step % 2 == 0 ? 1 : 2;
      (step % 2 == 0 ? writer_a : writer_b)->Write(pose);
      if (step % 5 == 4) {
        for (const auto& s : reader->Take()) {
          log.emplace_back(s.data.team_id, s.data.robot_id, s.data.x_m,
                           s.info.source_timestamp_ns, s.info.writer_id);
        }
      }
    }
    return log;
  };
  const auto first = run();
  EXPECT_EQ(first.size(), 50u);
  EXPECT_EQ(first, run());
}

// ---- DDS only --------------------------------------------------------------------------------

// A child process, killed (SIGKILL) and reaped by the destructor if still running, so no test
// leaves a process behind even when it fails.
class ChildProcess {
 public:
  // args[0] is a path, or a name looked up in PATH.
  explicit ChildProcess(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    if (posix_spawnp(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~ChildProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  bool started() const { return pid_ > 0; }
  // Sends a signal without waiting (the destructor reaps).
  void Signal(int signal_number) {
    if (pid_ > 0) kill(pid_, signal_number);
  }
  void Kill() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  // Exit status once it ended by itself (-1 on failure).
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
};

ChildProcess StartPeer(const std::string& mode, std::uint32_t domain_id, double seconds) {
  return ChildProcess({SWARMCARE_TEST_PEER, mode, std::to_string(domain_id), kLoopbackConfigUri,
                       std::to_string(seconds)});
}

std::unique_ptr<DdsBus> MakeDdsBus(std::uint32_t domain_id) {
  DdsBusOptions options;
  options.domain_id = domain_id;
  options.cyclone_config = kLoopbackConfigUri;
  options.participant_name = "transport_test";
  return std::make_unique<DdsBus>(options);
}

// One sample per topic type with every field set to a distinct, non-default value.
template <class T>
T Filled();

template <>
msgs::PersonPose Filled() {
  msgs::PersonPose m{1, 123456789012, 42, 1.25, -2.5, 0.75, 0.3, -0.4, {}};
  for (int i = 0; i < 9; ++i) m.covariance[static_cast<std::size_t>(i)] = 0.01 * (i + 1);
  return m;
}
template <>
msgs::RobotPose Filled() {
  msgs::RobotPose m{1, 3, -5, 43, 4.5, 5.5, -3.0, 0.6, -0.2, {}};
  for (int i = 0; i < 9; ++i) m.covariance[static_cast<std::size_t>(i)] = -0.5 * (i + 1);
  m.passage_width_m = 1.25;
  return m;
}
template <>
msgs::RfidFix Filled() {
  return {1, 2, msgs::RfidFixKind::kPersonTag, 77, 44, 0.125, 9.75, 0.05, true};
}
template <>
msgs::WheelEncoders Filled() {
  return {1, 4, 88, 45, 100.5, -99.25, 3.5, -2.75};
}
template <>
msgs::WheelCommand Filled() {
  return {1, 5, 99, 46, 11.5, -12.0, true};
}
template <>
msgs::ProximityRanges Filled() {
  return {1, 6, 111, 47, {0.1, 0.2, 0.3, 0.4}, {true, false, true, false}, 0.8};
}
template <>
msgs::DepthFrame Filled() {
  msgs::DepthFrame m{1, 7, 222, 48, 4, 2, 525.0, 526.0, 319.5, 239.5, 0.0002, {}};
  m.data = {0, 1, 65535, 1234, 4321, 7, 8, 9};
  return m;
}
template <>
msgs::ObstacleScan Filled() {
  using S = msgs::SectorStatus;
  return {1,
          8,
          333,
          49,
          {S::kOutsideFieldOfView, S::kObstacle, S::kClear, S::kNoData},
          {0.0, 1.25, 0.0, 0.0},
          {0.0, -0.5, 0.0, 0.0},
          {0.0, -0.25, 0.0, 0.0},
          -0.9,
          0.3,
          4.0,
          {1.0, 2.0, 3.5, 4.0, 0.5, 0.25},
          {-0.1, 0.0, 0.2, -1.5, 0.0, 0.05},
          {-0.2, 0.1, 0.0, -1.0, 0.3, 0.0},
          {S::kObstacle, S::kObstacle, S::kNoData, S::kObstacle, S::kClear, S::kObstacle}};
}
template <>
msgs::RobotStatus Filled() {
  msgs::RobotStatus m{1,
                      9,
                      444,
                      50,
                      msgs::RobotMode::kProtectiveStop,
                      msgs::RobotHealth::kDegraded,
                      msgs::RobotRole::kFollower,
                      12,
                      msgs::StopReason::kObstacleDataStale,
                      msgs::StopCause::kSideBeam,  // (a round trip: no node sends it with this reason)
                      {1, 2, 3, 4, 5},
                      1000,
                      3};
  m.role_supervisor_id = 7;
  m.leader_robot_id = 2;
  m.slot_offset_x_m = -0.9;
  m.slot_offset_y_m = 0.45;
  m.clearance_m = 0.62;
  m.encoder_age_s = 0.01;
  m.obstacle_age_s = 0.2;
  m.target_age_s = -1.0;
  return m;
}
template <>
msgs::RoleAssignment Filled() {
  return {1,
          555,
          51,
          6,
          2,
          17,
          {{2, msgs::RobotRole::kLeader, 0.0, 0.0},
           {3, msgs::RobotRole::kFollower, -1.0, 0.5},
           {4, msgs::RobotRole::kFollower, -1.0, -0.5}}};
}
template <>
msgs::FormationHealth Filled() {
  msgs::FormationHealth m;
  m.team_id = 1;
  m.stamp_ns = 666;
  m.sim_tick = 52;
  m.team_status = msgs::TeamStatus::kDegraded;
  m.reason = "robot 3 protective stop: obstacle data stale";
  m.epoch = 6;
  m.leader_robot_id = 2;
  m.supervisor_id = 17;
  m.leader_to_person_m = 0.93;
  msgs::RobotHealthEntry a;
  a.robot_id = 2;
  a.role = msgs::RobotRole::kLeader;
  a.mode = msgs::RobotMode::kFollowing;
  a.alive = true;
  a.role_epoch = 6;
  a.slot_error_m = 0.12;
  a.clearance_m = 0.8;
  a.pose_age_s = 0.01;
  a.status_age_s = 0.05;
  a.input_age_s = 0.02;
  msgs::RobotHealthEntry b = a;
  b.robot_id = 3;
  b.role = msgs::RobotRole::kFollower;
  b.mode = msgs::RobotMode::kProtectiveStop;
  b.health = msgs::RobotHealth::kFault;
  b.stop_reason = msgs::StopReason::kObstacleDataStale;
  b.stop_cause = msgs::StopCause::kFrontSector;  // (a round trip: no node sends it with this reason)
  b.alive = false;
  b.slot_error_m = 1.5;
  b.dropped = {5, 4, 3, 2, 1};
  m.robots = {a, b};
  return m;
}
template <>
msgs::SimTick Filled() {
  return {1, 10000000, 53, 10000000, 1000000};
}
template <>
msgs::SupervisorHeartbeat Filled() {
  return {1, 17, 777, 54, 100, true, 6};
}

// Writes Filled<T>() in the "in" partition/key and waits for the peer's echo.
template <class T>
void ExpectEchoRoundTrip(Bus& bus) {
  SCOPED_TRACE(std::string(TopicOf<T>().topic_name));
  const bool sim = std::is_same_v<T, msgs::SimTick>;
  auto writer = bus.CreateWriter<T>(PartitionFor<T>(1, 1));
  auto reader = bus.CreateReader<T>(PartitionFor<T>(2, 1));
  // The peer's reader, plus our own reader for SimTick (same partition).
  ASSERT_TRUE(writer->WaitForReaders(sim ? 2 : 1, 10s));
  ASSERT_TRUE(reader->WaitForWriters(sim ? 2 : 1, 10s));
  const T sent = Filled<T>();
  T expected = sent;
  if constexpr (sim) expected.simulation_id = 2;
  std::optional<T> received;
  // Best-effort topics (depth frames) may lose a datagram: write again, up to 5 times.
  for (int attempt = 0; attempt < 5 && !received; ++attempt) {
    writer->Write(sent);
    const auto end = Clock::now() + 2s;
    while (!received && Clock::now() < end) {
      reader->WaitForData(50ms);
      for (auto& sample : reader->Take()) {
        if (KeyOf(sample.data) == KeyOf(expected)) received = sample.data;
      }
    }
  }
  ASSERT_TRUE(received.has_value());
  EXPECT_EQ(*received, expected);  // field by field (defaulted ==)
}

TEST(DdsBus, EveryTopicTypeRoundTripsThroughAnotherProcess) {
  constexpr std::uint32_t kDomain = 116;
  auto peer = StartPeer("echo", kDomain, 60);
  ASSERT_TRUE(peer.started());
  auto bus = MakeDdsBus(kDomain);
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (ExpectEchoRoundTrip<std::tuple_element_t<I, MessageTypes>>(*bus), ...);
  }(std::make_index_sequence<kTopicCount>{});
}

TEST(DdsBus, VgaDepthFrameRoundTripsThroughAnotherProcess) {
  constexpr std::uint32_t kDomain = 117;
  auto peer = StartPeer("echo", kDomain, 60);
  ASSERT_TRUE(peer.started());
  auto bus = MakeDdsBus(kDomain);
  auto writer = bus->CreateWriter<msgs::DepthFrame>(Partition::Robot(1, 1));
  auto reader = bus->CreateReader<msgs::DepthFrame>(Partition::Robot(2, 1));
  ASSERT_TRUE(writer->WaitForReaders(1, 10s));
  ASSERT_TRUE(reader->WaitForWriters(1, 10s));
  msgs::DepthFrame frame;
  frame.team_id = 1;
  frame.robot_id = 2;
  frame.width = 640;
  frame.height = 480;
  frame.fx_px = 525.0;
  frame.fy_px = 525.0;
  frame.cx_px = 319.5;
  frame.cy_px = 239.5;
  frame.data.resize(640 * 480);
  for (std::size_t i = 0; i < frame.data.size(); ++i) {
    frame.data[i] = static_cast<std::uint16_t>((i * 7919u) % 65536u);
  }
  std::optional<msgs::DepthFrame> received;
  for (int attempt = 0; attempt < 5 && !received; ++attempt) {
    frame.sim_tick = static_cast<std::uint64_t>(attempt + 1);
    writer->Write(frame);
    const auto end = Clock::now() + 2s;
    while (!received && Clock::now() < end) {
      reader->WaitForData(50ms);
      for (auto& sample : reader->Take()) received = std::move(sample.data);
    }
  }
  ASSERT_TRUE(received.has_value());
  EXPECT_EQ(received->data.size(), 640u * 480u);
  frame.sim_tick = received->sim_tick;
  EXPECT_EQ(*received, frame);
}

// Waits until the reader reports a lost writer; returns how long that took from `since`.
std::optional<Duration> WaitForLoss(const std::atomic<int>& lost, Clock::time_point since,
                                    Duration limit) {
  while (lost.load() == 0 && Clock::now() - since < limit) std::this_thread::sleep_for(2ms);
  if (lost.load() == 0) return std::nullopt;
  return Clock::now() - since;
}

TEST(DdsBus, LivelinessLossWhenWritersParticipantIsDeleted) {
  constexpr std::uint32_t kDomain = 118;
  auto bus = MakeDdsBus(kDomain);
  std::atomic<int> lost{0};
  ReaderOptions options;
  options.on_liveliness_changed = [&](const LivelinessChange& change) {
    if (change.alive_count_change < 0) lost += 1;
  };
  auto reader = bus->CreateReader<msgs::RobotPose>(Partition::Team(1), options);
  auto peer = StartPeer("pose-writer", kDomain, 1.5);  // writes 1.5 s, deletes, exits
  ASSERT_TRUE(peer.started());
  ASSERT_TRUE(reader->WaitForData(10s));
  EXPECT_EQ(reader->Status().alive_writers, 1);
  EXPECT_EQ(lost.load(), 0);
  EXPECT_EQ(peer.Wait(), 0);
  const auto exited = Clock::now();
  const auto detected = WaitForLoss(lost, exited, 3s);
  ASSERT_TRUE(detected.has_value()) << "no liveliness loss reported";
  EXPECT_LT(*detected, 1s);  // an orderly departure is announced, not timed out
  EXPECT_EQ(reader->Status().liveliness_lost_events, 1u);
  EXPECT_EQ(reader->Status().alive_writers, 0);
}

TEST(DdsBus, LivelinessLossWhenWritersProcessIsKilled) {
  constexpr std::uint32_t kDomain = 119;
  auto bus = MakeDdsBus(kDomain);
  std::atomic<int> lost{0};
  ReaderOptions options;
  options.on_liveliness_changed = [&](const LivelinessChange& change) {
    if (change.alive_count_change < 0) lost += 1;
  };
  auto reader = bus->CreateReader<msgs::RobotPose>(Partition::Team(1), options);
  auto peer = StartPeer("pose-writer", kDomain, 60);
  ASSERT_TRUE(peer.started());
  ASSERT_TRUE(reader->WaitForData(10s));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(lost.load(), 0);
  peer.Kill();  // a crash: nothing is announced, the lease has to expire
  const auto killed = Clock::now();
  const auto detected = WaitForLoss(lost, killed, 5s);
  ASSERT_TRUE(detected.has_value()) << "no liveliness loss reported";
  // The control profile's lease (500 ms) plus Cyclone's lease-check granularity.
  EXPECT_GE(*detected, 300ms);
  EXPECT_LT(*detected, kDefaultLivelinessLease + 500ms);
  std::printf("kill -> liveliness lost after %lld ms\n",
              static_cast<long long>(
                  std::chrono::duration_cast<std::chrono::milliseconds>(*detected).count()));
  RecordProperty("kill_to_liveliness_lost_ms",
                 static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                      *detected).count()));
}

TEST(DdsBus, SixtyFourProcessesDiscoverEachOtherOnLoopback) {
  // The loopback config's participant-index range must fit a full simulation: 63 writer
  // processes plus this one on one domain, all found by unicast discovery on 127.0.0.1.
  constexpr std::uint32_t kDomain = 125;
  constexpr std::uint32_t kWriters = 63;
  auto bus = MakeDdsBus(kDomain);
  auto reader = bus->CreateReader<msgs::RobotPose>(Partition::Team(1), ReaderWithDeadline(kInfinite));
  std::vector<std::unique_ptr<ChildProcess>> writers;
  for (std::uint32_t robot = 1; robot <= kWriters; ++robot) {
    writers.push_back(std::make_unique<ChildProcess>(std::vector<std::string>{
        SWARMCARE_TEST_PEER, "pose-writer", std::to_string(kDomain), kLoopbackConfigUri, "40",
        std::to_string(robot), "100"}));
    ASSERT_TRUE(writers.back()->started());
  }
  std::set<std::uint32_t> seen;
  const auto start = Clock::now();
  while (seen.size() < kWriters && Clock::now() - start < 40s) {
    reader->WaitForData(100ms);
    for (const auto& sample : reader->Take()) seen.insert(sample.data.robot_id);
  }
  EXPECT_EQ(seen.size(), kWriters);
  EXPECT_EQ(reader->Status().matched_writers, kWriters);
  std::printf("%zu writer processes discovered in %lld ms\n", seen.size(),
              static_cast<long long>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                         Clock::now() - start)
                                         .count()));
  for (auto& writer : writers) writer->Signal(SIGKILL);  // all at once, then reap
  writers.clear();
}

TEST(DdsBus, RequestedDeadlineMissedIsCounted) {
  constexpr std::uint32_t kDomain = 120;
  auto bus = MakeDdsBus(kDomain);
  std::atomic<std::uint32_t> reported{0};
  ReaderOptions options;
  options.on_deadline_missed = [&](const DeadlineMissed& missed) {
    reported.store(missed.total_count);
  };
  auto reader = bus->CreateReader<msgs::WheelCommand>(Partition::Team(1), options);  // 100 ms
  auto writer = bus->CreateWriter<msgs::WheelCommand>(Partition::Team(1));
  ASSERT_TRUE(writer->WaitForReaders(1, 5s));
  msgs::WheelCommand command;
  command.team_id = 1;
  const auto written = Clock::now();
  writer->Write(command);
  ASSERT_TRUE(reader->WaitForData(2s));
  // Within the deadline, nothing missed (checked only if this thread was not delayed).
  std::this_thread::sleep_for(50ms);
  const auto status_early = reader->Status();
  if (Clock::now() - written < 90ms) {
    EXPECT_EQ(status_early.deadline_missed_total, 0u);
  }
  // Silent: the 100 ms deadline expires about every 100 ms. Wait until three are counted and
  // reported (a loaded machine delays Cyclone's event thread: in a CI run with 64 DDS processes
  // starting beside it, one was counted after 500 ms), then check the count against the silence.
  const auto give_up = written + 10s;
  while (Clock::now() < give_up &&
         (reader->Status().deadline_missed_total < 3u || reported.load() < 3u))
    std::this_thread::sleep_for(20ms);
  const auto missed = reader->Status().deadline_missed_total;
  const auto silent_ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - written).count();
  EXPECT_GE(missed, 3u) << "after " << silent_ms << " ms";
  EXPECT_LE(static_cast<long long>(missed), silent_ms / 100 + 1) << "after " << silent_ms << " ms";
  EXPECT_GE(reported.load(), 3u) << "after " << silent_ms << " ms";
}

TEST(DdsBus, FailingCallThrowsWithStrretcode) {
  constexpr std::uint32_t kDomain = 121;
  auto bus = MakeDdsBus(kDomain);
  // A topic on a handle that is not a participant.
  const dds_entity_t not_a_participant = 12345;
  const dds_return_t expected_rc = dds_create_topic(
      not_a_participant, &swarmcare_RobotPose_desc, "swarmcare/x", nullptr, nullptr);
  ASSERT_LT(expected_rc, 0);
  try {
    dds::Check(dds_create_topic(not_a_participant, &swarmcare_RobotPose_desc, "swarmcare/x",
                                nullptr, nullptr),
               "dds_create_topic");
    FAIL() << "no exception";
  } catch (const DdsError& error) {
    EXPECT_EQ(error.call(), "dds_create_topic");
    EXPECT_EQ(error.return_code(), expected_rc);
    EXPECT_EQ(error.return_code_text(), dds_strretcode(expected_rc));
    EXPECT_NE(std::string(error.what()).find(dds_strretcode(expected_rc)), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("dds_create_topic"), std::string::npos);
  }
}

TEST(DdsBus, UnparsableConfigThrowsFromCreateDomain) {
  DdsBusOptions options;
  options.domain_id = 122;
  options.cyclone_config = "<CycloneDDS><Domain><General><NoSuchElement>1</NoSuchElement>"
                           "</General></Domain></CycloneDDS>";
  try {
    DdsBus bus(options);
    FAIL() << "no exception";
  } catch (const DdsError& error) {
    EXPECT_EQ(error.call(), "dds_create_domain");
    EXPECT_EQ(error.return_code_text(), dds_strretcode(error.return_code()));
  }
}


// ---- LAN configurations between two network namespaces --------------------------------------

// Two network namespaces joined by a veth pair, addresses from 198.18.0.0/15 (RFC 2544, set
// aside for network tests), with a multicast route each. Nothing is attached to a real interface.
// The destructor always deletes both namespaces, which deletes the veth pair with them.
class NamespacePair {
 public:
  static constexpr const char* kAddressA = "198.18.13.1";
  static constexpr const char* kAddressB = "198.18.13.2";

  NamespacePair() {
    const std::string id = std::to_string(getpid() % 100000);
    a_ = "scA" + id;
    b_ = "scB" + id;
    const std::string veth_a = "scva" + id, veth_b = "scvb" + id;
    ok_ = Run("ip netns add " + a_) && Run("ip netns add " + b_) &&
          Run("ip link add " + veth_a + " type veth peer name " + veth_b) &&
          Run("ip link set " + veth_a + " netns " + a_) &&
          Run("ip link set " + veth_b + " netns " + b_) &&
          Run("ip -n " + a_ + " addr add " + kAddressA + "/24 dev " + veth_a) &&
          Run("ip -n " + b_ + " addr add " + kAddressB + "/24 dev " + veth_b) &&
          Run("ip -n " + a_ + " link set " + veth_a + " up") &&
          Run("ip -n " + b_ + " link set " + veth_b + " up") &&
          Run("ip -n " + a_ + " link set lo up") && Run("ip -n " + b_ + " link set lo up") &&
          Run("ip -n " + a_ + " route add 224.0.0.0/4 dev " + veth_a) &&
          Run("ip -n " + b_ + " route add 224.0.0.0/4 dev " + veth_b);
  }
  ~NamespacePair() {
    Run("ip netns del " + a_);
    Run("ip netns del " + b_);
  }
  NamespacePair(const NamespacePair&) = delete;
  NamespacePair& operator=(const NamespacePair&) = delete;

  bool ok() const { return ok_; }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }

  // Why the test cannot run here, or empty when it can.
  static std::string Unavailable() {
    if (geteuid() != 0) return "needs root to create network namespaces";
    if (!Run("ip netns list")) return "`ip netns` is unavailable (install iproute2)";
    return "";
  }

 private:
  static bool Run(const std::string& command) {
    return std::system((command + " >/dev/null 2>&1").c_str()) == 0;
  }
  std::string a_, b_;
  bool ok_ = false;
};

// The echo peer in namespace A, the probe in namespace B: the probe exits 0 once its sample came
// back across the veth pair.
void ExpectEchoAcrossNamespaces(const NamespacePair& pair, std::uint32_t domain_id,
                                const std::string& config) {
  ChildProcess echo({"ip", "netns", "exec", pair.a(), SWARMCARE_TEST_PEER, "echo",
                     std::to_string(domain_id), config, "30"});
  ASSERT_TRUE(echo.started());
  ChildProcess probe({"ip", "netns", "exec", pair.b(), SWARMCARE_TEST_PEER, "probe",
                      std::to_string(domain_id), config, "20"});
  ASSERT_TRUE(probe.started());
  EXPECT_EQ(probe.Wait(), 0) << "no echo between the namespaces with " << config;
}

TEST(LanConfig, MulticastDiscoveryAcrossTwoNamespaces) {
  if (const std::string why = NamespacePair::Unavailable(); !why.empty()) GTEST_SKIP() << why;
  NamespacePair pair;
  ASSERT_TRUE(pair.ok()) << "could not set up the namespaces";
  ExpectEchoAcrossNamespaces(pair, 123,
                             std::string("file://") + SWARMCARE_TEST_CONFIG_DIR +
                                 "/lan-multicast.xml");
}

TEST(LanConfig, UnicastPeerListAcrossTwoNamespaces) {
  if (const std::string why = NamespacePair::Unavailable(); !why.empty()) GTEST_SKIP() << why;
  // The shipped file with its placeholder peers replaced, as a user would edit it.
  std::string xml = ReadFile(std::string(SWARMCARE_TEST_CONFIG_DIR) + "/lan-unicast.xml");
  const std::regex placeholder(R"(<Peer address="203\.0\.113\.\d+"/>)");
  ASSERT_EQ(std::distance(std::sregex_iterator(xml.begin(), xml.end(), placeholder),
                          std::sregex_iterator()),
            3)
      << "lan-unicast.xml placeholders changed: update this test";
  xml = std::regex_replace(xml, placeholder, "", std::regex_constants::format_first_only);
  xml = std::regex_replace(xml, placeholder,
                           std::string(R"(<Peer address=")") + NamespacePair::kAddressA + "\"/>",
                           std::regex_constants::format_first_only);
  xml = std::regex_replace(xml, placeholder,
                           std::string(R"(<Peer address=")") + NamespacePair::kAddressB + "\"/>",
                           std::regex_constants::format_first_only);
  ASSERT_FALSE(std::regex_search(xml, placeholder));
  const std::string edited = ::testing::TempDir() + "lan-unicast-netns.xml";
  std::ofstream(edited) << xml;

  NamespacePair pair;
  ASSERT_TRUE(pair.ok()) << "could not set up the namespaces";
  ExpectEchoAcrossNamespaces(pair, 124, "file://" + edited);
  std::remove(edited.c_str());
}

}  // namespace
}  // namespace swarmcare::transport
