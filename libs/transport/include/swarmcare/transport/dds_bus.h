// DdsBus: the Bus of bus.h over Cyclone DDS 0.10 — one participant (create one DdsBus per
// process), topics, publishers/subscribers per partition, and typed readers/writers built from
// the table in topics.h, with the generated C types hidden behind msgs conversions.
//
// No DDS header here; the C API layer is in dds/entity.h.
//
// In a service main (one DdsBus per process; the core only sees Bus&):
//   const transport::CycloneConfigChoice dds_config =
//       transport::SelectCycloneConfig(flag_dds_config);   // flag > CYCLONEDDS_URI > loopback.xml
//   spdlog::info("{}", dds_config.Describe());
//   transport::DdsBusOptions options;
//   options.domain_id = flag_domain_id;
//   options.cyclone_config = dds_config.config;
//   options.participant_name = "robot_node";
//   transport::DdsBus bus(options);
//   auto pose_writer = bus.CreateWriter<msgs::RobotPose>(transport::Partition::Team(team_id));
//   auto scan_reader = bus.CreateReader<msgs::ObstacleScan>(transport::Partition::Team(team_id));
//
// Per reader: a DDS listener counts liveliness changes, deadline misses and matches (and calls
// the ReaderOptions callbacks on Cyclone's listener thread); WaitForData waits on a waitset with
// a read condition for not-yet-read samples. Take/Read use loans, converted and returned at once.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "swarmcare/transport/bus.h"

namespace swarmcare::transport {

struct DdsBusOptions {
  // Domain ids 0..230. Test suites each use their own range (tests/transport: 100-129).
  std::uint32_t domain_id = 0;
  // What dds_create_domain receives (cyclone_config.h); empty: SelectCycloneConfig() is used.
  std::string cyclone_config;
  // The participant's entity name, shown by DDS tools.
  std::string participant_name = "swarmcare";
};

class DdsBus final : public Bus {
 public:
  // Throws DdsError when the domain or participant cannot be created (e.g. a bad config), and
  // ConfigError when no configuration is given and none is found.
  explicit DdsBus(DdsBusOptions options);
  ~DdsBus() override;

  DdsBus(const DdsBus&) = delete;
  DdsBus& operator=(const DdsBus&) = delete;

  std::uint32_t domain_id() const;
  // The raw participant handle (dds_entity_t), for code that needs the C API directly.
  std::int32_t participant_handle() const;

  std::unique_ptr<ReaderWaitSet> CreateWaitSet() override;

 protected:
  std::unique_ptr<WriterBase> CreateWriterFor(TopicId id, const Partition& partition,
                                              const WriterOptions& options) override;
  std::unique_ptr<ReaderBase> CreateReaderFor(TopicId id, const Partition& partition,
                                              const ReaderOptions& options) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmcare::transport
