// The topic registry: the ONE table that names every swarmcare topic, its type, keys, partition
// scope and QoS, plus the QoS profiles by role. Both buses (DdsBus, InProcessBus) build their
// endpoints from this table only; libs/transport/TOPICS.md mirrors it for readers (keep in sync:
// tests/transport checks the Markdown against this table).
//
// No DDS header here: service cores and the in-process bus include it.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "swarmcare/msgs/messages.h"

namespace swarmcare::transport {

using Duration = std::chrono::nanoseconds;
// "No deadline" / "infinite lease" / "wait forever".
inline constexpr Duration kInfinite = Duration::max();

using namespace std::chrono_literals;

// ---- QoS profiles, by role --------------------------------------------------------------------

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
enum class History : std::uint8_t { kKeepLast, kKeepAll };
enum class Ownership : std::uint8_t { kShared, kExclusive };

// The QoS of one endpoint. Liveliness is always AUTOMATIC (asserted by the participant).
struct QosPolicy {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  std::int32_t history_depth = 1;  // keep-last depth (ignored for keep-all)
  Duration deadline = kInfinite;
  Duration liveliness_lease = kInfinite;
  Ownership ownership = Ownership::kShared;
};

enum class QosProfile : std::uint8_t {
  // Poses, fixes, encoders, commands, proximity, scans: the newest sample is all that matters,
  // so keep-last-1; reliable so a lost datagram is repaired (lockstep needs every reply) without
  // ever queueing stale data behind it. Deadline per topic (table below), lease 500 ms.
  kControl,
  // Depth frames: 300-600 kB at 30 Hz; a late frame is worthless, so best-effort keep-last-1.
  kDepthFrame,
  // RobotStatus, FormationHealth: state a late joiner (a restarted supervisor, a monitor) must
  // learn at once: reliable, transient-local, keep-last-1.
  kTeamState,
  // RoleAssignment: as kTeamState plus exclusive ownership, so a standby supervisor's writer
  // (lower strength) takes over when the active one's writer goes away or loses liveliness.
  kRoleAssignment,
  // SimTick: reliable, transient-local (a node that matches late still sees the current tick),
  // keep-last 64: the simulator waits for every reply before the next tick, so at most a couple
  // are ever outstanding; 64 never blocks the writer and never loses one.
  kTick,
};

// Liveliness lease of the profiles that set one. Why 500 ms, not shorter: in Cyclone 0.10 an
// AUTOMATIC writer's lease becomes its participant's lease at the readers, and when it expires
// the whole remote participant is dropped until its next SPDP announcement; on a loaded 2-core
// machine running ~35 processes a 150 ms lease would drop healthy peers. The protective stop
// does not rely on liveliness: nodes check sample ages (stamp_ns) and the control-topic deadline
// (100 ms) reports silence before 150 ms.
inline constexpr Duration kDefaultLivelinessLease = 500ms;

constexpr QosPolicy ProfilePolicy(QosProfile profile) {
  switch (profile) {
    case QosProfile::kControl:
      return {Reliability::kReliable, Durability::kVolatile, History::kKeepLast, 1, kInfinite,
              kDefaultLivelinessLease, Ownership::kShared};
    case QosProfile::kDepthFrame:
      return {Reliability::kBestEffort, Durability::kVolatile, History::kKeepLast, 1, kInfinite,
              kDefaultLivelinessLease, Ownership::kShared};
    case QosProfile::kTeamState:
      return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 1,
              kInfinite, kInfinite, Ownership::kShared};
    case QosProfile::kRoleAssignment:
      return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 1,
              kInfinite, kDefaultLivelinessLease, Ownership::kExclusive};
    case QosProfile::kTick:
      return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 64,
              kInfinite, kInfinite, Ownership::kShared};
  }
  return {};
}

constexpr std::string_view ProfileName(QosProfile profile) {
  switch (profile) {
    case QosProfile::kControl: return "control";
    case QosProfile::kDepthFrame: return "depth-frame";
    case QosProfile::kTeamState: return "team-state";
    case QosProfile::kRoleAssignment: return "role-assignment";
    case QosProfile::kTick: return "tick";
  }
  return "?";
}

// ---- partitions -------------------------------------------------------------------------------

// Where a topic's samples live. Team-scoped topics are published in the team's own partition
// "swarmcare.team.<id>": DDS then never delivers one team's 100 Hz data to another team's
// processes (8 teams on one domain would otherwise cost every node 8x the traffic), and team_id
// stays in every key so readers of all teams ("swarmcare.team.*") keep robots apart.
// Robot-scoped topics (one robot's own sensors and its scans: encoders, proximity, depth frames,
// obstacle scans) live in "swarmcare.team.<id>.robot.<id>", so a robot's node and perception
// service never receive their teammates' 100 Hz encoders or 150-600 kB depth frames (bench/scale);
// "swarmcare.team.*" still matches them, and "swarmcare.team.<id>.robot.*" reads a whole team.
// Simulation-scoped topics (SimTick) live in "swarmcare.sim".
enum class PartitionScope : std::uint8_t { kTeam, kRobot, kSimulation };

class Partition {
 public:
  enum class Kind : std::uint8_t { kTeam, kRobot, kAllTeams, kTeamRobots, kSimulation };

  // One team's partition (team-scoped topics).
  static Partition Team(std::uint32_t team_id) {
    return Partition(Kind::kTeam, "swarmcare.team." + std::to_string(team_id));
  }
  // One robot's partition (robot-scoped topics).
  static Partition Robot(std::uint32_t team_id, std::uint32_t robot_id) {
    return Partition(Kind::kRobot, "swarmcare.team." + std::to_string(team_id) + ".robot." +
                                       std::to_string(robot_id));
  }
  // Wildcards, for readers only (simulator, supervisors of several teams, tools); creating a
  // writer with one throws std::invalid_argument. AllTeams: every team's and every robot's
  // partition. TeamRobots: every robot partition of one team (robot-scoped topics).
  static Partition AllTeams() { return Partition(Kind::kAllTeams, "swarmcare.team.*"); }
  static Partition TeamRobots(std::uint32_t team_id) {
    return Partition(Kind::kTeamRobots, "swarmcare.team." + std::to_string(team_id) + ".robot.*");
  }
  // The simulation-wide partition, for PartitionScope::kSimulation topics.
  static Partition Simulation() { return Partition(Kind::kSimulation, "swarmcare.sim"); }

  Kind kind() const { return kind_; }
  const std::string& name() const { return name_; }
  bool wildcard() const { return kind_ == Kind::kAllTeams || kind_ == Kind::kTeamRobots; }
  // DDS partition matching as Cyclone does it for these names: equal, or this wildcard ("...*")
  // covers the other's name.
  bool Covers(const Partition& writer) const {
    if (!wildcard()) return name_ == writer.name_;
    const std::string_view prefix(name_.data(), name_.size() - 1);
    return !writer.wildcard() && writer.name_.starts_with(prefix);
  }
  bool operator==(const Partition&) const = default;

 private:
  Partition(Kind kind, std::string name) : kind_(kind), name_(std::move(name)) {}
  Kind kind_;
  std::string name_;
};

// ---- the topic table --------------------------------------------------------------------------

enum class TopicId : std::uint8_t {
  kPersonPose,
  kRobotPose,
  kRfidFix,
  kWheelEncoders,
  kWheelCommand,
  kProximityRanges,
  kDepthFrame,
  kObstacleScan,
  kRobotStatus,
  kRoleAssignment,
  kFormationHealth,
  kSimTick,
  kSupervisorHeartbeat,
};

struct TopicInfo {
  TopicId id;
  std::string_view topic_name;  // DDS topic name
  std::string_view type_name;   // DDS type name (from idl/swarmcare.idl)
  std::string_view keys;        // @key fields, documentation only (msgs::KeyOf implements them)
  PartitionScope scope;
  QosProfile profile;
  Duration deadline;            // offered/requested deadline default (kInfinite: none)
  std::string_view rate;        // nominal publication rate, documentation only
};

// THE table. Entry i has id i and carries the type at index i of MessageTypes below.
// Control deadlines: 100 ms for the >= 30 Hz topics (3+ periods; under the 150 ms protective
// stop), 250 ms for the 10 Hz RFID-driven topics (2.5 periods).
inline constexpr std::array kTopics = {
    TopicInfo{TopicId::kPersonPose, "swarmcare/person_pose", "swarmcare::PersonPose", "team_id",
              PartitionScope::kTeam, QosProfile::kControl, 250ms, "10 Hz"},
    TopicInfo{TopicId::kRobotPose, "swarmcare/robot_pose", "swarmcare::RobotPose",
              "team_id, robot_id", PartitionScope::kTeam, QosProfile::kControl, 100ms, "100 Hz"},
    TopicInfo{TopicId::kRfidFix, "swarmcare/rfid_fix", "swarmcare::RfidFix",
              "team_id, robot_id, kind", PartitionScope::kTeam, QosProfile::kControl, 250ms,
              "10 Hz"},
    TopicInfo{TopicId::kWheelEncoders, "swarmcare/wheel_encoders", "swarmcare::WheelEncoders",
              "team_id, robot_id", PartitionScope::kRobot, QosProfile::kControl, 100ms, "100 Hz"},
    TopicInfo{TopicId::kWheelCommand, "swarmcare/wheel_command", "swarmcare::WheelCommand",
              "team_id, robot_id", PartitionScope::kTeam, QosProfile::kControl, 100ms, "100 Hz"},
    TopicInfo{TopicId::kProximityRanges, "swarmcare/proximity_ranges",
              "swarmcare::ProximityRanges", "team_id, robot_id", PartitionScope::kRobot,
              QosProfile::kControl, 100ms, "50 Hz"},
    TopicInfo{TopicId::kDepthFrame, "swarmcare/depth_frame", "swarmcare::DepthFrame",
              "team_id, robot_id", PartitionScope::kRobot, QosProfile::kDepthFrame, 100ms,
              "30 Hz"},
    TopicInfo{TopicId::kObstacleScan, "swarmcare/obstacle_scan", "swarmcare::ObstacleScan",
              "team_id, robot_id", PartitionScope::kRobot, QosProfile::kControl, 100ms, "30 Hz"},
    TopicInfo{TopicId::kRobotStatus, "swarmcare/robot_status", "swarmcare::RobotStatus",
              "team_id, robot_id", PartitionScope::kTeam, QosProfile::kTeamState, kInfinite,
              "10 Hz"},
    TopicInfo{TopicId::kRoleAssignment, "swarmcare/role_assignment", "swarmcare::RoleAssignment",
              "team_id", PartitionScope::kTeam, QosProfile::kRoleAssignment, kInfinite,
              "on change + 1 Hz"},
    TopicInfo{TopicId::kFormationHealth, "swarmcare/formation_health",
              "swarmcare::FormationHealth", "team_id", PartitionScope::kTeam,
              QosProfile::kTeamState, kInfinite, "10 Hz"},
    TopicInfo{TopicId::kSimTick, "swarmcare/sim_tick", "swarmcare::SimTick", "simulation_id",
              PartitionScope::kSimulation, QosProfile::kTick, kInfinite, "per lockstep tick"},
    TopicInfo{TopicId::kSupervisorHeartbeat, "swarmcare/supervisor_heartbeat",
              "swarmcare::SupervisorHeartbeat", "team_id, supervisor_id", PartitionScope::kTeam,
              QosProfile::kControl, 250ms, "10 Hz"},
};

inline constexpr std::size_t kTopicCount = kTopics.size();

// The msgs type of every topic, in table order.
using MessageTypes =
    std::tuple<msgs::PersonPose, msgs::RobotPose, msgs::RfidFix, msgs::WheelEncoders,
               msgs::WheelCommand, msgs::ProximityRanges, msgs::DepthFrame, msgs::ObstacleScan,
               msgs::RobotStatus, msgs::RoleAssignment, msgs::FormationHealth, msgs::SimTick,
               msgs::SupervisorHeartbeat>;
static_assert(std::tuple_size_v<MessageTypes> == kTopicCount);

constexpr bool TableIsConsistent() {
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    if (static_cast<std::size_t>(kTopics[i].id) != i) return false;
  }
  return true;
}
static_assert(TableIsConsistent(), "kTopics entry i must have TopicId i");

namespace detail {
template <class T, class Tuple>
struct IndexOf;
template <class T, class... Ts>
struct IndexOf<T, std::tuple<Ts...>> {
  static constexpr std::size_t value = [] {
    constexpr bool matches[] = {std::is_same_v<T, Ts>...};
    for (std::size_t i = 0; i < sizeof...(Ts); ++i) {
      if (matches[i]) return i;
    }
    return sizeof...(Ts);
  }();
};
}  // namespace detail

// True for the msgs types that are topic types.
template <class T>
inline constexpr bool kIsTopicType = detail::IndexOf<T, MessageTypes>::value < kTopicCount;

template <class T>
  requires kIsTopicType<T>
constexpr const TopicInfo& TopicOf() {
  return kTopics[detail::IndexOf<T, MessageTypes>::value];
}

constexpr const TopicInfo& TopicOf(TopicId id) { return kTopics[static_cast<std::size_t>(id)]; }

// The topic's QoS: its profile with the topic's deadline.
constexpr QosPolicy TopicQos(TopicId id) {
  QosPolicy qos = ProfilePolicy(TopicOf(id).profile);
  qos.deadline = TopicOf(id).deadline;
  return qos;
}

// The partition in which (team_id, robot_id) publishes topic id, by the topic's scope (robot_id
// is ignored for team-scoped topics, both for SimTick).
inline Partition PartitionFor(TopicId id, std::uint32_t team_id, std::uint32_t robot_id) {
  switch (TopicOf(id).scope) {
    case PartitionScope::kTeam: return Partition::Team(team_id);
    case PartitionScope::kRobot: return Partition::Robot(team_id, robot_id);
    case PartitionScope::kSimulation: return Partition::Simulation();
  }
  return Partition::Simulation();
}
template <class T>
Partition PartitionFor(std::uint32_t team_id, std::uint32_t robot_id) {
  return PartitionFor(TopicOf<T>().id, team_id, robot_id);
}

// Calls f.template operator()<T>() with the msgs type of topic id (for implementations that
// instantiate typed endpoints from a TopicId).
template <class F>
decltype(auto) VisitTopicType(TopicId id, F&& f) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) -> decltype(auto) {
    using R = decltype(f.template operator()<std::tuple_element_t<0, MessageTypes>>());
    if constexpr (std::is_void_v<R>) {
      ((static_cast<std::size_t>(id) == I
            ? (f.template operator()<std::tuple_element_t<I, MessageTypes>>(), true)
            : false) ||
       ...);
    } else {
      R result{};
      ((static_cast<std::size_t>(id) == I
            ? (result = f.template operator()<std::tuple_element_t<I, MessageTypes>>(), true)
            : false) ||
       ...);
      return result;
    }
  }(std::make_index_sequence<kTopicCount>{});
}

}  // namespace swarmcare::transport
