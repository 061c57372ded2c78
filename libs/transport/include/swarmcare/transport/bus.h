// The publish/subscribe interface the service cores use: typed writers and readers per topic,
// created from a Bus. Two implementations with the same semantics:
//   DdsBus (dds_bus.h)             Cyclone DDS, one participant per process;
//   InProcessBus (in_process_bus.h) no DDS, deterministic, for unit tests and the batch runner.
// Topic names, types, keys, partitions and QoS come from the one table in topics.h.
//
// Semantics both buses give (tests/transport runs the same checks on both):
// - history per instance (key): keep-last-N drops the oldest sample of that instance, keep-all
//   keeps everything; instances never displace each other;
// - reliable delivery (in-process: always; DDS: for reliable profiles);
// - transient-local: a reader created after a writer wrote receives the writer's history;
// - exclusive ownership (RoleAssignment): per instance, only the strongest writer's samples are
//   accepted; when it is deleted (or, DDS only, loses liveliness) the next sample of another
//   writer is accepted;
// - QoS matching as DDS: a reader matches a writer only when the writer's offered deadline and
//   lease are <= the reader's requested ones.
// Not emulated in-process: deadline-missed events (the counter stays 0) and liveliness loss of a
// live writer; in-process a writer is alive from creation to destruction.
//
// Timeouts: Duration values; kInfinite (or anything of a day or more) waits forever, 0 polls.
//
// Threads: a Reader or Writer is used by one thread at a time; different endpoints may be used
// from different threads. Callbacks (ReaderOptions) run on a DDS listener thread for DdsBus and on
// the thread that created/destroyed the writer for InProcessBus: keep them short, thread-safe, and
// do not create or destroy endpoints in them. Endpoints must be destroyed before their Bus.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "swarmcare/transport/topics.h"

namespace swarmcare::transport {

inline constexpr std::size_t kAllSamples = std::numeric_limits<std::size_t>::max();

// What the bus knows about a sample besides its content.
struct SampleInfo {
  std::int64_t source_timestamp_ns = 0;  // DDS source timestamp (writer's clock, ns since epoch);
                                         // in-process: the bus clock at write
  std::uint64_t writer_id = 0;           // identifies the writer (DDS publication handle)
};

template <class T>
struct Sample {
  T data;
  SampleInfo info;
};

// DDS LIVELINESS_CHANGED status as passed to a callback.
struct LivelinessChange {
  std::int32_t alive_count = 0;
  std::int32_t not_alive_count = 0;
  std::int32_t alive_count_change = 0;
  std::int32_t not_alive_count_change = 0;
};

// DDS REQUESTED_DEADLINE_MISSED status as passed to a callback.
struct DeadlineMissed {
  std::uint32_t total_count = 0;
  std::int32_t total_count_change = 0;
};

// Cumulative reader counters.
struct ReaderStatus {
  std::uint32_t matched_writers = 0;         // currently matched
  std::int32_t alive_writers = 0;            // of those, alive
  std::int32_t not_alive_writers = 0;        // matched but not alive (DDS lease expired)
  std::uint64_t liveliness_lost_events = 0;  // writers that went from alive to not alive or gone
  std::uint64_t deadline_missed_total = 0;   // DDS only; 0 in-process
};

struct ReaderOptions {
  // Override the topic's requested deadline / liveliness lease (topics.h). A writer offering a
  // longer one does not match (DDS requested-vs-offered rule). In lockstep runs, pass kInfinite:
  // simulated time is not wall time, so wall-clock deadlines mean nothing there.
  std::optional<Duration> deadline;
  std::optional<Duration> liveliness_lease;
  // Override the profile's keep-last depth (>= 1).
  std::optional<std::int32_t> history_depth;
  // Override the profile's reliability (a reliable reader matches only reliable writers). Lockstep
  // runs ask for reliable depth frames: a lost frame would stall the tick it belongs to.
  std::optional<Reliability> reliability;
  std::function<void(const LivelinessChange&)> on_liveliness_changed;
  std::function<void(const DeadlineMissed&)> on_deadline_missed;
};

struct WriterOptions {
  // Override the topic's offered deadline / liveliness lease; a reader requesting a shorter one
  // does not match.
  std::optional<Duration> deadline;
  std::optional<Duration> liveliness_lease;
  // Ownership strength, for exclusive-ownership topics (RoleAssignment): the strongest wins.
  std::int32_t ownership_strength = 0;
  // Override the profile's reliability (see ReaderOptions::reliability).
  std::optional<Reliability> reliability;
};

class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  virtual TopicId topic() const = 0;
  // True as soon as the reader holds samples not yet read or taken; false after timeout.
  // (May return true for DDS instance-state notifications only, which Take/Read drop.)
  virtual bool WaitForData(Duration timeout) = 0;
  // True once at least `count` writers are matched; false after timeout.
  virtual bool WaitForWriters(std::uint32_t count, Duration timeout) = 0;
  virtual ReaderStatus Status() const = 0;
};

template <class T>
class Reader : public ReaderBase {
 public:
  // Removes and returns the samples held (oldest first within an instance; instance order
  // unspecified, so cores must not depend on it).
  virtual std::vector<Sample<T>> Take(std::size_t max_samples = kAllSamples) = 0;
  // Returns the samples held, read before or not, leaving them in place (marked read).
  // DdsBus returns at most 64 per call (the loan size it uses).
  virtual std::vector<Sample<T>> Read(std::size_t max_samples = kAllSamples) = 0;
};

class WriterBase {
 public:
  virtual ~WriterBase() = default;
  virtual TopicId topic() const = 0;
  virtual std::uint32_t MatchedReaders() const = 0;
  // True once at least `count` readers are matched; false after timeout.
  virtual bool WaitForReaders(std::uint32_t count, Duration timeout) = 0;
};

template <class T>
class Writer : public WriterBase {
 public:
  // Publishes one sample. Throws DdsError (DdsBus) if the middleware refuses it.
  virtual void Write(const T& sample) = 0;
  // The same for a sample the caller gives up: a bus may move it to a reader instead of copying
  // (InProcessBus does, for the last matched reader), so `sample` is left valid but unspecified.
  // Default: Write(const T&) (DdsBus serializes either way).
  virtual void Write(T&& sample) { Write(static_cast<const T&>(sample)); }
};

// Waits on several readers at once (e.g. a lockstep node waiting until every input of tick k
// arrived, or a service core waiting for whichever input comes first). Attached readers must
// outlive the waitset and come from the same bus.
class ReaderWaitSet {
 public:
  virtual ~ReaderWaitSet() = default;
  // Throws std::invalid_argument for a reader of another bus implementation.
  virtual void Attach(ReaderBase& reader) = 0;
  // True as soon as any attached reader holds samples not yet read or taken; false after timeout.
  virtual bool Wait(Duration timeout) = 0;
};

class Bus {
 public:
  virtual ~Bus() = default;

  virtual std::unique_ptr<ReaderWaitSet> CreateWaitSet() = 0;

  // A writer of topic T in `partition`. Throws std::invalid_argument if the partition does not
  // fit the topic's scope (team topics: Partition::Team; SimTick: Partition::Simulation) or is
  // AllTeams; DdsError on a middleware failure.
  template <class T>
  std::unique_ptr<Writer<T>> CreateWriter(const Partition& partition,
                                          const WriterOptions& options = {}) {
    ValidatePartition(TopicOf<T>(), partition, /*for_writer=*/true);
    std::unique_ptr<WriterBase> base = CreateWriterFor(TopicOf<T>().id, partition, options);
    return std::unique_ptr<Writer<T>>(static_cast<Writer<T>*>(base.release()));
  }

  // A reader of topic T in `partition` (team topics also accept Partition::AllTeams()).
  template <class T>
  std::unique_ptr<Reader<T>> CreateReader(const Partition& partition,
                                          const ReaderOptions& options = {}) {
    ValidatePartition(TopicOf<T>(), partition, /*for_writer=*/false);
    std::unique_ptr<ReaderBase> base = CreateReaderFor(TopicOf<T>().id, partition, options);
    return std::unique_ptr<Reader<T>>(static_cast<Reader<T>*>(base.release()));
  }

  // Throws std::invalid_argument when `partition` cannot hold topic `info` for this endpoint.
  static void ValidatePartition(const TopicInfo& info, const Partition& partition,
                                bool for_writer);

  // The QoS an endpoint of `id` gets with these overrides. Throws std::invalid_argument on a
  // non-positive duration or depth.
  static QosPolicy ReaderQos(TopicId id, const ReaderOptions& options);
  static QosPolicy WriterQos(TopicId id, const WriterOptions& options);

 protected:
  // Implementations return a Writer<T> / Reader<T> for the msgs type T of topic id.
  virtual std::unique_ptr<WriterBase> CreateWriterFor(TopicId id, const Partition& partition,
                                                      const WriterOptions& options) = 0;
  virtual std::unique_ptr<ReaderBase> CreateReaderFor(TopicId id, const Partition& partition,
                                                      const ReaderOptions& options) = 0;
};

}  // namespace swarmcare::transport
