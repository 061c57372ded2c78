// Partition and QoS rules shared by both bus implementations.
#include "swarmcare/transport/bus.h"

#include <stdexcept>
#include <string>

namespace swarmcare::transport {

void Bus::ValidatePartition(const TopicInfo& info, const Partition& partition, bool for_writer) {
  const std::string topic(info.topic_name);
  if (info.scope == PartitionScope::kSimulation) {
    if (partition.kind() != Partition::Kind::kSimulation) {
      throw std::invalid_argument("topic " + topic +
                                  " is simulation-wide: use Partition::Simulation()");
    }
    return;
  }
  if (partition.kind() == Partition::Kind::kSimulation) {
    throw std::invalid_argument("topic " + topic + " is per " +
                                (info.scope == PartitionScope::kRobot ? "robot: use Partition::Robot(team, robot)"
                                                                      : "team: use Partition::Team(id)") +
                                " or a wildcard");
  }
  if (for_writer && partition.wildcard()) {
    throw std::invalid_argument("a writer of " + topic + " needs one " +
                                (info.scope == PartitionScope::kRobot ? "robot's" : "team's") +
                                " partition, not the wildcard " + partition.name());
  }
  // A reader may use a wildcard; otherwise the partition must be of the topic's scope (a team
  // partition never matches a robot-scoped topic's writers, and the reverse).
  const bool robot_partition = partition.kind() == Partition::Kind::kRobot;
  const bool team_partition = partition.kind() == Partition::Kind::kTeam;
  if ((info.scope == PartitionScope::kRobot && team_partition) ||
      (info.scope == PartitionScope::kTeam && robot_partition)) {
    throw std::invalid_argument("topic " + topic + " is per " +
                                (info.scope == PartitionScope::kRobot ? "robot: use Partition::Robot(team, robot)"
                                                                      : "team: use Partition::Team(id)") +
                                ", not " + partition.name());
  }
  if (info.scope == PartitionScope::kTeam && partition.kind() == Partition::Kind::kTeamRobots) {
    throw std::invalid_argument("topic " + topic + " is per team: " + partition.name() +
                                " matches robot partitions only");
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
