// Partition and QoS rules shared by both bus implementations.
#include "swarmcare/transport/bus.h"

#include <stdexcept>
#include <string>

namespace swarmcare::transport {

void Bus::ValidatePartition(const TopicInfo& info, const Partition& partition, bool for_writer) {
  using Kind = Partition::Kind;
  const Kind kind = partition.kind();
  // The partitions each scope's topics live in; AllTeams and TeamRobots are readers' wildcards.
  bool fits = false;
  const char* use = "";
  switch (info.scope) {
    case PartitionScope::kSimulation:
      fits = kind == Kind::kSimulation;
      use = "simulation-wide: use Partition::Simulation()";
      break;
    case PartitionScope::kTeam:
      fits = kind == Kind::kTeam || kind == Kind::kAllTeams;
      use = "per team: use Partition::Team(id) or, to read, AllTeams()";
      break;
    case PartitionScope::kRobot:
      fits = kind == Kind::kRobot || kind == Kind::kTeamRobots || kind == Kind::kAllTeams;
      use = "per robot: use Partition::Robot(team, robot) or, to read, TeamRobots(team) or AllTeams()";
      break;
  }
  const std::string topic(info.topic_name);
  if (!fits) throw std::invalid_argument("topic " + topic + " is " + use + ", not " + partition.name());
  if (for_writer && partition.wildcard()) {
    throw std::invalid_argument("a writer of " + topic + " needs one partition, not the wildcard " +
                                partition.name());
  }
}

namespace {

void CheckPositive(Duration d, const char* what) {
  if (d <= Duration::zero()) {
    throw std::invalid_argument(std::string(what) + " must be positive");
  }
}

}  // namespace

QosPolicy Bus::ReaderQos(TopicId id, const ReaderOptions& options) {
  QosPolicy qos = TopicQos(id);
  if (options.deadline) {
    CheckPositive(*options.deadline, "ReaderOptions::deadline");
    qos.deadline = *options.deadline;
  }
  if (options.liveliness_lease) {
    CheckPositive(*options.liveliness_lease, "ReaderOptions::liveliness_lease");
    qos.liveliness_lease = *options.liveliness_lease;
  }
  if (options.history_depth) {
    if (*options.history_depth < 1) {
      throw std::invalid_argument("ReaderOptions::history_depth must be >= 1");
    }
    qos.history = History::kKeepLast;
    qos.history_depth = *options.history_depth;
  }
  if (options.reliability) qos.reliability = *options.reliability;
  return qos;
}

QosPolicy Bus::WriterQos(TopicId id, const WriterOptions& options) {
  QosPolicy qos = TopicQos(id);
  if (options.deadline) {
    CheckPositive(*options.deadline, "WriterOptions::deadline");
    qos.deadline = *options.deadline;
  }
  if (options.liveliness_lease) {
    CheckPositive(*options.liveliness_lease, "WriterOptions::liveliness_lease");
    qos.liveliness_lease = *options.liveliness_lease;
  }
  if (options.ownership_strength != 0 && qos.ownership != Ownership::kExclusive) {
    throw std::invalid_argument("ownership_strength set for " +
                                std::string(TopicOf(id).topic_name) +
                                ", which has shared ownership");
  }
  if (options.reliability) qos.reliability = *options.reliability;
  return qos;
}

}  // namespace swarmcare::transport
