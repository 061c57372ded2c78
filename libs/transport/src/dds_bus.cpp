// DdsBus: Bus over Cyclone DDS (dds_bus.h).
#include "swarmcare/transport/dds_bus.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dds_conversions.h"
#include "swarmcare/transport/cyclone_config.h"
#include "swarmcare/transport/dds/entity.h"

namespace swarmcare::transport {

namespace {

using dds::Check;
using dds::Entity;
using Clock = std::chrono::steady_clock;

// Cyclone lends at most this many samples per take/read call (also the most one Read returns).
constexpr std::int32_t kLoanBatch = 64;

// Releases the loaned samples of one dds_take/dds_read call, also when conversion throws.
class LoanGuard {
 public:
  LoanGuard(dds_entity_t reader, void** samples, std::int32_t count)
      : reader_(reader), samples_(samples), count_(count) {}
  ~LoanGuard() {
    if (count_ > 0) (void)dds_return_loan(reader_, samples_, count_);
  }
  LoanGuard(const LoanGuard&) = delete;
  LoanGuard& operator=(const LoanGuard&) = delete;
  // The checked return on the normal path.
  void Return() {
    const std::int32_t count = count_;
    count_ = 0;
    Check(dds_return_loan(reader_, samples_, count), "dds_return_loan");
  }

 private:
  dds_entity_t reader_;
  void** samples_;
  std::int32_t count_;
};

// Wakes WaitForReaders/WaitForWriters when the listener reports a match change. The count
// itself is always queried from Cyclone (thread-safe), so a listener call racing with the
// query can never leave a stale count behind; the wait is sliced as a second safety net.
struct MatchWaiter {
  std::mutex mutex;
  std::condition_variable changed;
  std::uint64_t generation = 0;

  void Notify() {
    {
      std::lock_guard lock(mutex);
      ++generation;
    }
    changed.notify_all();
  }

  template <class Query>
  bool WaitFor(std::uint32_t count, Duration timeout, Query current_count) {
    const bool forever = timeout >= std::chrono::hours(24);
    const auto end = Clock::now() + (forever ? Duration::zero() : timeout);
    std::unique_lock lock(mutex);
    while (true) {
      const std::uint64_t seen = generation;
      lock.unlock();
      if (current_count() >= count) return true;
      lock.lock();
      const auto now = Clock::now();
      if (!forever && now >= end) return false;
      const Duration slice = forever ? Duration(std::chrono::milliseconds(20))
                                     : std::min<Duration>(end - now, std::chrono::milliseconds(20));
      changed.wait_for(lock, slice, [&] { return generation != seen; });
    }
  }
};

template <class M>
class DdsWriter final : public Writer<M> {
 public:
  DdsWriter(TopicId id, dds_entity_t publisher, dds_entity_t topic, const QosPolicy& policy,
            std::int32_t strength)
      : id_(id) {
    const auto qos = dds::MakeQos(policy, strength);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_publication_matched(listener, &DdsWriter::OnPublicationMatched);
    const dds_entity_t writer = dds_create_writer(publisher, topic, qos->get(), listener);
    dds_delete_listener(listener);
    writer_ = Entity(Check(writer, "dds_create_writer"));
  }

  ~DdsWriter() override { writer_.Reset(); }  // waits for a running listener, then no more

  TopicId topic() const override { return id_; }

  using Writer<M>::Write;  // Write(M&&) keeps the base's copying default: DDS serializes anyway
  void Write(const M& sample) override {
    std::lock_guard lock(write_mutex_);
    dds::ToDds(sample, c_sample_, scratch_);
    Check(dds_write(writer_.get(), &c_sample_), "dds_write");
  }

  std::uint32_t MatchedReaders() const override {
    dds_publication_matched_status_t status;
    Check(dds_get_publication_matched_status(writer_.get(), &status),
          "dds_get_publication_matched_status");
    return status.current_count;
  }

  bool WaitForReaders(std::uint32_t count, Duration timeout) override {
    return match_.WaitFor(count, timeout, [this] { return MatchedReaders(); });
  }

 private:
  static void OnPublicationMatched(dds_entity_t, const dds_publication_matched_status_t status,
                                   void* self) {
    (void)status;
    static_cast<DdsWriter*>(self)->match_.Notify();
  }

  TopicId id_;
  MatchWaiter match_;
  std::mutex write_mutex_;
  typename dds::DdsType<M>::C c_sample_{};
  dds::WriteScratch scratch_;
  Entity writer_;
};

// What a DdsWaitSet needs from any typed reader.
class DdsReaderHandles {
 public:
  virtual ~DdsReaderHandles() = default;
  virtual dds_entity_t unread_condition() const = 0;
  virtual dds_entity_t participant() const = 0;
};

template <class M>
class DdsReader final : public Reader<M>, public DdsReaderHandles {
 public:
  DdsReader(TopicId id, dds_entity_t participant, dds_entity_t subscriber, dds_entity_t topic,
            const QosPolicy& policy, const ReaderOptions& options)
      : id_(id),
        on_liveliness_changed_(options.on_liveliness_changed),
        on_deadline_missed_(options.on_deadline_missed),
        participant_(participant),
        waitset_(participant) {
    const auto qos = dds::MakeQos(policy);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_liveliness_changed(listener, &DdsReader::OnLivelinessChanged);
    dds_lset_requested_deadline_missed(listener, &DdsReader::OnDeadlineMissed);
    dds_lset_subscription_matched(listener, &DdsReader::OnSubscriptionMatched);
    const dds_entity_t reader = dds_create_reader(subscriber, topic, qos->get(), listener);
    dds_delete_listener(listener);
    reader_ = Entity(Check(reader, "dds_create_reader"));
    // Triggers while samples not yet read or taken are held; deleted with the reader.
    const dds_entity_t unread = dds_create_readcondition(
        reader_.get(), DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE);
    unread_condition_ = Check(unread, "dds_create_readcondition");
    waitset_.Attach(unread_condition_);
  }

  dds_entity_t unread_condition() const override { return unread_condition_; }
  dds_entity_t participant() const override { return participant_; }

  ~DdsReader() override { reader_.Reset(); }  // waits for a running listener, then no more

  TopicId topic() const override { return id_; }

  std::vector<Sample<M>> Take(std::size_t max_samples) override {
    std::vector<Sample<M>> out;
    while (out.size() < max_samples) {
      const auto batch = static_cast<std::int32_t>(
          std::min<std::size_t>(kLoanBatch, max_samples - out.size()));
      if (Collect(&dds_take, "dds_take", batch, out) < batch) break;  // cache drained
    }
    return out;
  }

  std::vector<Sample<M>> Read(std::size_t max_samples) override {
    std::vector<Sample<M>> out;
    if (max_samples == 0) return out;
    const auto limit =
        static_cast<std::int32_t>(std::min<std::size_t>(kLoanBatch, max_samples));
    Collect(&dds_read, "dds_read", limit, out);
    return out;
  }

  bool WaitForData(Duration timeout) override { return waitset_.Wait(timeout) > 0; }

  bool WaitForWriters(std::uint32_t count, Duration timeout) override {
    return match_.WaitFor(count, timeout, [this] {
      dds_subscription_matched_status_t status;
      Check(dds_get_subscription_matched_status(reader_.get(), &status),
            "dds_get_subscription_matched_status");
      return status.current_count;
    });
  }

  ReaderStatus Status() const override {
    ReaderStatus status;
    dds_subscription_matched_status_t matched;
    Check(dds_get_subscription_matched_status(reader_.get(), &matched),
          "dds_get_subscription_matched_status");
    dds_liveliness_changed_status_t liveliness;
    Check(dds_get_liveliness_changed_status(reader_.get(), &liveliness),
          "dds_get_liveliness_changed_status");
    status.matched_writers = matched.current_count;
    status.alive_writers = static_cast<std::int32_t>(liveliness.alive_count);
    status.not_alive_writers = static_cast<std::int32_t>(liveliness.not_alive_count);
    status.liveliness_lost_events = liveliness_lost_events_.load();
    status.deadline_missed_total = deadline_missed_total_.load();
    return status;
  }

 private:
  using CollectFn = dds_return_t (*)(dds_entity_t, void**, dds_sample_info_t*, size_t, uint32_t);

  // One loaned take/read of up to `limit` samples; appends the valid ones; returns the count
  // Cyclone handed out (valid or not).
  std::int32_t Collect(CollectFn fn, const char* call, std::int32_t limit,
                       std::vector<Sample<M>>& out) {
    // Reused buffers (a reader is used by one thread at a time); samples[0] = nullptr asks
    // Cyclone for a loan.
    loan_samples_.fill(nullptr);
    const std::int32_t count =
        Check(fn(reader_.get(), loan_samples_.data(), loan_infos_.data(),
                 static_cast<size_t>(limit), static_cast<uint32_t>(limit)),
              call);
    LoanGuard loan(reader_.get(), loan_samples_.data(), count);
    for (std::int32_t i = 0; i < count; ++i) {
      const dds_sample_info_t& info = loan_infos_[static_cast<std::size_t>(i)];
      if (!info.valid_data) continue;  // instance-state notification (disposed / no writers)
      Sample<M> sample;
      dds::FromDds(*static_cast<const typename dds::DdsType<M>::C*>(
                       loan_samples_[static_cast<std::size_t>(i)]),
                   sample.data);
      sample.info.source_timestamp_ns = info.source_timestamp;
      sample.info.writer_id = info.publication_handle;
      out.push_back(std::move(sample));
    }
    loan.Return();
    return count;
  }

  static void OnLivelinessChanged(dds_entity_t, const dds_liveliness_changed_status_t status,
                                  void* arg) {
    auto* self = static_cast<DdsReader*>(arg);
    if (status.alive_count_change < 0) {
      self->liveliness_lost_events_ += static_cast<std::uint64_t>(-status.alive_count_change);
    }
    if (self->on_liveliness_changed_) {
      self->on_liveliness_changed_(LivelinessChange{
          static_cast<std::int32_t>(status.alive_count),
          static_cast<std::int32_t>(status.not_alive_count), status.alive_count_change,
          status.not_alive_count_change});
    }
  }

  static void OnDeadlineMissed(dds_entity_t, const dds_requested_deadline_missed_status_t status,
                               void* arg) {
    auto* self = static_cast<DdsReader*>(arg);
    self->deadline_missed_total_.store(status.total_count);
    if (self->on_deadline_missed_) {
      self->on_deadline_missed_(DeadlineMissed{status.total_count, status.total_count_change});
    }
  }

  static void OnSubscriptionMatched(dds_entity_t, const dds_subscription_matched_status_t status,
                                    void* arg) {
    (void)status;
    static_cast<DdsReader*>(arg)->match_.Notify();
  }

  TopicId id_;
  std::function<void(const LivelinessChange&)> on_liveliness_changed_;
  std::function<void(const DeadlineMissed&)> on_deadline_missed_;
  std::atomic<std::uint64_t> liveliness_lost_events_{0};
  std::atomic<std::uint64_t> deadline_missed_total_{0};
  MatchWaiter match_;
  dds_entity_t participant_;
  dds::WaitSet waitset_;
  Entity reader_;
  dds_entity_t unread_condition_ = 0;  // child of reader_
  std::array<void*, kLoanBatch> loan_samples_{};
  std::array<dds_sample_info_t, kLoanBatch> loan_infos_{};
};

class DdsWaitSet final : public ReaderWaitSet {
 public:
  explicit DdsWaitSet(dds_entity_t participant) : participant_(participant), waitset_(participant) {}

  void Attach(ReaderBase& reader) override {
    const auto* handles = dynamic_cast<const DdsReaderHandles*>(&reader);
    if (handles == nullptr || handles->participant() != participant_) {
      throw std::invalid_argument("ReaderWaitSet::Attach: reader of another bus");
    }
    waitset_.Attach(handles->unread_condition());
  }

  bool Wait(Duration timeout) override { return waitset_.Wait(timeout) > 0; }

 private:
  dds_entity_t participant_;
  dds::WaitSet waitset_;
};

}  // namespace

struct DdsBus::Impl {
  explicit Impl(const DdsBusOptions& options)
      : participant(options.domain_id,
                    options.cyclone_config.empty() ? SelectCycloneConfig().config
                                                   : options.cyclone_config,
                    options.participant_name) {}

  dds_entity_t Topic(TopicId id) {
    std::lock_guard lock(mutex);
    Entity& topic = topics[static_cast<std::size_t>(id)];
    if (!topic) {
      const TopicInfo& info = TopicOf(id);
      const auto qos = dds::MakeQos(TopicQos(id));
      const std::string name(info.topic_name);
      const dds_entity_t created = VisitTopicType(id, [&]<class M>() {
        return dds_create_topic(participant.get(), dds::DdsType<M>::Descriptor(), name.c_str(),
                                qos->get(), nullptr);
      });
      topic = Entity(Check(created, "dds_create_topic"));
    }
    return topic.get();
  }

  // One publisher / subscriber per partition name.
  dds_entity_t PartitionEntity(std::map<std::string, Entity>& cache, const Partition& partition,
                               bool publisher) {
    std::lock_guard lock(mutex);
    Entity& entity = cache[partition.name()];
    if (!entity) {
      dds::Qos qos;
      const char* names[] = {partition.name().c_str()};
      dds_qset_partition(qos.get(), 1, names);
      entity = publisher
                   ? Entity(Check(dds_create_publisher(participant.get(), qos.get(), nullptr),
                                  "dds_create_publisher"))
                   : Entity(Check(dds_create_subscriber(participant.get(), qos.get(), nullptr),
                                  "dds_create_subscriber"));
    }
    return entity.get();
  }

  // Declared first, destroyed last: deleting the participant deletes what is left below it.
  dds::Participant participant;
  std::mutex mutex;
  std::array<Entity, kTopicCount> topics;
  std::map<std::string, Entity> publishers;
  std::map<std::string, Entity> subscribers;
};

DdsBus::DdsBus(DdsBusOptions options) : impl_(std::make_unique<Impl>(options)) {}

DdsBus::~DdsBus() = default;

std::uint32_t DdsBus::domain_id() const { return impl_->participant.domain_id(); }

std::int32_t DdsBus::participant_handle() const { return impl_->participant.get(); }

std::unique_ptr<ReaderWaitSet> DdsBus::CreateWaitSet() {
  return std::make_unique<DdsWaitSet>(impl_->participant.get());
}

std::unique_ptr<WriterBase> DdsBus::CreateWriterFor(TopicId id, const Partition& partition,
                                                    const WriterOptions& options) {
  const QosPolicy policy = WriterQos(id, options);
  const dds_entity_t topic = impl_->Topic(id);
  const dds_entity_t publisher = impl_->PartitionEntity(impl_->publishers, partition, true);
  return VisitTopicType(id, [&]<class M>() -> std::unique_ptr<WriterBase> {
    return std::make_unique<DdsWriter<M>>(id, publisher, topic, policy,
                                          options.ownership_strength);
  });
}

std::unique_ptr<ReaderBase> DdsBus::CreateReaderFor(TopicId id, const Partition& partition,
                                                    const ReaderOptions& options) {
  const QosPolicy policy = ReaderQos(id, options);
  const dds_entity_t topic = impl_->Topic(id);
  const dds_entity_t subscriber = impl_->PartitionEntity(impl_->subscribers, partition, false);
  return VisitTopicType(id, [&]<class M>() -> std::unique_ptr<ReaderBase> {
    return std::make_unique<DdsReader<M>>(id, impl_->participant.get(), subscriber, topic,
                                          policy, options);
  });
}

}  // namespace swarmcare::transport
