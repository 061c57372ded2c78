// InProcessBus: DDS-like delivery in memory (see in_process_bus.h for the model).
#include "swarmcare/transport/in_process_bus.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace swarmcare::transport {
namespace detail {

namespace {

// Callbacks collected under the bus mutex and run after it is released, so a callback may call
// back into its reader without deadlocking.
using Pending = std::vector<std::function<void()>>;

void RunPending(Pending& pending) {
  for (auto& call : pending) call();
  pending.clear();
}

// Waits on `cv` until `ready()` or `timeout`; kInfinite (or anything beyond a day) waits forever.
template <class Ready>
bool WaitUntil(std::condition_variable& cv, std::unique_lock<std::mutex>& lock, Duration timeout,
               Ready ready) {
  if (timeout >= std::chrono::hours(24)) {
    cv.wait(lock, ready);
    return true;
  }
  return cv.wait_for(lock, std::max(timeout, Duration::zero()), ready);
}

}  // namespace

class ReaderNode;
class InProcessCore;

struct EndpointInfo {
  std::uint64_t id = 0;
  TopicId topic{};
  Partition partition = Partition::Simulation();
  QosPolicy qos;
  std::int32_t strength = 0;
};

// A writer as the core sees it (type-erased).
class WriterNode {
 public:
  virtual ~WriterNode() = default;
  virtual const EndpointInfo& info() const = 0;
  // Delivers the transient-local history to a reader that just matched.
  virtual void ReplayHistoryTo(ReaderNode& reader, Pending& pending) const = 0;
};

// A reader as the core sees it (type-erased).
class ReaderNode {
 public:
  virtual ~ReaderNode() = default;
  virtual const EndpointInfo& info() const = 0;
  virtual bool IsMatched(std::uint64_t writer_id) const = 0;
  virtual void MatchWriter(const EndpointInfo& writer, Pending& pending) = 0;
  virtual void UnmatchWriter(const EndpointInfo& writer, Pending& pending) = 0;
  virtual void Deliver(const void* sample, const SampleInfo& info, const EndpointInfo& writer,
                       Pending& pending) = 0;
  // The same, moving from *sample (a T the writer gave up).
  virtual void DeliverMoving(void* sample, const SampleInfo& info, const EndpointInfo& writer,
                             Pending& pending) = 0;
  // Called with the bus mutex held.
  virtual bool HasUnreadLocked() const = 0;
  virtual const InProcessCore* core() const = 0;
};

class InProcessCore {
 public:
  explicit InProcessCore(std::function<std::int64_t()> clock_ns) : clock_ns_(std::move(clock_ns)) {
    if (!clock_ns_) {
      clock_ns_ = [] {
        return std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::steady_clock::now().time_since_epoch())
            .count();
      };
    }
  }

  std::mutex mutex;
  std::condition_variable changed;

  std::uint64_t NextId() { return ++last_id_; }
  std::int64_t NowNs() const { return clock_ns_(); }

  // DDS matching: same topic, partitions match, requested-vs-offered QoS compatible.
  static bool Matches(const EndpointInfo& writer, const EndpointInfo& reader) {
    if (writer.topic != reader.topic) return false;
    if (!reader.partition.Covers(writer.partition)) return false;
    const QosPolicy& w = writer.qos;
    const QosPolicy& r = reader.qos;
    return w.reliability >= r.reliability && w.durability >= r.durability &&
           w.deadline <= r.deadline && w.liveliness_lease <= r.liveliness_lease &&
           w.ownership == r.ownership;
  }

  void AddWriter(WriterNode* writer, Pending& pending) {
    writers_.push_back(writer);
    for (ReaderNode* reader : readers_) {
      if (Matches(writer->info(), reader->info())) reader->MatchWriter(writer->info(), pending);
    }
  }

  void RemoveWriter(WriterNode* writer, Pending& pending) {
    std::erase(writers_, writer);
    for (ReaderNode* reader : readers_) {
      if (reader->IsMatched(writer->info().id)) reader->UnmatchWriter(writer->info(), pending);
    }
  }

  void AddReader(ReaderNode* reader, Pending& pending) {
    readers_.push_back(reader);
    std::vector<WriterNode*> matched;
    for (WriterNode* writer : writers_) {
      if (Matches(writer->info(), reader->info())) {
        reader->MatchWriter(writer->info(), pending);
        matched.push_back(writer);
      }
    }
    if (reader->info().qos.durability != Durability::kTransientLocal) return;
    // Strongest history first, so exclusive ownership settles as it would on a live stream;
    // ties by creation order for determinism.
    std::stable_sort(matched.begin(), matched.end(), [](const WriterNode* a, const WriterNode* b) {
      if (a->info().strength != b->info().strength) return a->info().strength > b->info().strength;
      return a->info().id < b->info().id;
    });
    for (WriterNode* writer : matched) writer->ReplayHistoryTo(*reader, pending);
  }

  void RemoveReader(ReaderNode* reader) { std::erase(readers_, reader); }

  void Publish(const WriterNode& writer, const void* sample, const SampleInfo& info,
               Pending& pending) {
    for (ReaderNode* reader : readers_) {
      if (reader->IsMatched(writer.info().id)) {
        reader->Deliver(sample, info, writer.info(), pending);
      }
    }
  }

  // Publish of a sample the writer gave up: copies to every matched reader but the last, which
  // gets it moved (a depth frame is 614 KB; its one reader is the robot's perception service).
  void PublishMoving(const WriterNode& writer, void* sample, const SampleInfo& info,
                     Pending& pending) {
    ReaderNode* last = nullptr;
    for (ReaderNode* reader : readers_) {
      if (!reader->IsMatched(writer.info().id)) continue;
      if (last != nullptr) last->Deliver(sample, info, writer.info(), pending);
      last = reader;
    }
    if (last != nullptr) last->DeliverMoving(sample, info, writer.info(), pending);
  }

  std::uint32_t MatchedReaders(std::uint64_t writer_id) const {
    std::uint32_t count = 0;
    for (const ReaderNode* reader : readers_) {
      if (reader->IsMatched(writer_id)) ++count;
    }
    return count;
  }

 private:
  std::function<std::int64_t()> clock_ns_;
  std::uint64_t last_id_ = 0;
  std::vector<WriterNode*> writers_;
  std::vector<ReaderNode*> readers_;
};

namespace {

template <class T>
class InProcessWriter final : public Writer<T>, public WriterNode {
 public:
  InProcessWriter(std::shared_ptr<InProcessCore> core, EndpointInfo info)
      : core_(std::move(core)), info_(std::move(info)) {
    Pending pending;
    {
      std::lock_guard lock(core_->mutex);
      info_.id = core_->NextId();
      core_->AddWriter(this, pending);
    }
    core_->changed.notify_all();
    RunPending(pending);
  }

  ~InProcessWriter() override {
    Pending pending;
    {
      std::lock_guard lock(core_->mutex);
      core_->RemoveWriter(this, pending);
    }
    core_->changed.notify_all();
    RunPending(pending);
  }

  TopicId topic() const override { return info_.topic; }
  const EndpointInfo& info() const override { return info_; }

  void Write(const T& sample) override {
    Pending pending;
    {
      std::lock_guard lock(core_->mutex);
      const SampleInfo sample_info = Keep(sample);
      core_->Publish(*this, &sample, sample_info, pending);
    }
    core_->changed.notify_all();
    RunPending(pending);
  }

  void Write(T&& sample) override {
    Pending pending;
    {
      std::lock_guard lock(core_->mutex);
      const SampleInfo sample_info = Keep(sample);
      core_->PublishMoving(*this, &sample, sample_info, pending);
    }
    core_->changed.notify_all();
    RunPending(pending);
  }

  std::uint32_t MatchedReaders() const override {
    std::lock_guard lock(core_->mutex);
    return core_->MatchedReaders(info_.id);
  }

  bool WaitForReaders(std::uint32_t count, Duration timeout) override {
    std::unique_lock lock(core_->mutex);
    return WaitUntil(core_->changed, lock, timeout,
                     [&] { return core_->MatchedReaders(info_.id) >= count; });
  }

  // The sample's SampleInfo; a transient-local writer also keeps a copy for late readers. Called
  // with the bus mutex held.
  SampleInfo Keep(const T& sample) {
    const SampleInfo sample_info{core_->NowNs(), info_.id};
    if (info_.qos.durability == Durability::kTransientLocal) {
      auto& kept = history_[msgs::KeyOf(sample)];
      kept.push_back({sample, sample_info});
      if (info_.qos.history == History::kKeepLast &&
          kept.size() > static_cast<std::size_t>(info_.qos.history_depth)) {
        kept.pop_front();
      }
    }
    return sample_info;
  }

  void ReplayHistoryTo(ReaderNode& reader, Pending& pending) const override {
    for (const auto& [key, kept] : history_) {
      for (const Sample<T>& s : kept) reader.Deliver(&s.data, s.info, info_, pending);
    }
  }

 private:
  std::shared_ptr<InProcessCore> core_;
  EndpointInfo info_;
  std::map<msgs::InstanceKey, std::deque<Sample<T>>> history_;  // transient-local only
};

template <class T>
class InProcessReader final : public Reader<T>, public ReaderNode {
 public:
  InProcessReader(std::shared_ptr<InProcessCore> core, EndpointInfo info, ReaderOptions options)
      : core_(std::move(core)),
        info_(std::move(info)),
        on_liveliness_changed_(std::move(options.on_liveliness_changed)) {
    Pending pending;
    {
      std::lock_guard lock(core_->mutex);
      info_.id = core_->NextId();
      core_->AddReader(this, pending);
    }
    RunPending(pending);
  }

  ~InProcessReader() override {
    std::lock_guard lock(core_->mutex);
    core_->RemoveReader(this);
  }

  TopicId topic() const override { return info_.topic; }
  const EndpointInfo& info() const override { return info_; }

  std::vector<Sample<T>> Take(std::size_t max_samples) override {
    std::lock_guard lock(core_->mutex);
    std::vector<Sample<T>> out;
    for (auto& [key, instance] : instances_) {
      while (!instance.samples.empty() && out.size() < max_samples) {
        Entry& entry = instance.samples.front();
        if (!entry.read) --unread_;
        out.push_back(std::move(entry.sample));
        instance.samples.pop_front();
      }
    }
    return out;
  }

  std::vector<Sample<T>> Read(std::size_t max_samples) override {
    std::lock_guard lock(core_->mutex);
    std::vector<Sample<T>> out;
    for (auto& [key, instance] : instances_) {
      for (Entry& entry : instance.samples) {
        if (out.size() >= max_samples) return out;
        if (!entry.read) {
          entry.read = true;
          --unread_;
        }
        out.push_back(entry.sample);
      }
    }
    return out;
  }

  bool WaitForData(Duration timeout) override {
    std::unique_lock lock(core_->mutex);
    return WaitUntil(core_->changed, lock, timeout, [&] { return unread_ > 0; });
  }

  bool WaitForWriters(std::uint32_t count, Duration timeout) override {
    std::unique_lock lock(core_->mutex);
    return WaitUntil(core_->changed, lock, timeout,
                     [&] { return matched_writers_.size() >= count; });
  }

  ReaderStatus Status() const override {
    std::lock_guard lock(core_->mutex);
    ReaderStatus status = status_;
    status.matched_writers = static_cast<std::uint32_t>(matched_writers_.size());
    status.alive_writers = static_cast<std::int32_t>(matched_writers_.size());
    return status;
  }

  bool IsMatched(std::uint64_t writer_id) const override {
    return matched_writers_.contains(writer_id);
  }

  bool HasUnreadLocked() const override { return unread_ > 0; }
  const InProcessCore* core() const override { return core_.get(); }

  void MatchWriter(const EndpointInfo& writer, Pending& pending) override {
    matched_writers_.insert(writer.id);
    NotifyLiveliness(+1, pending);
  }

  void UnmatchWriter(const EndpointInfo& writer, Pending& pending) override {
    matched_writers_.erase(writer.id);
    ++status_.liveliness_lost_events;
    // Ownership of every instance the writer owned is free again (DDS: the owner is gone).
    for (auto& [key, instance] : instances_) {
      if (instance.owner_id == writer.id) instance.owner_id = 0;
    }
    NotifyLiveliness(-1, pending);
  }

  void Deliver(const void* sample, const SampleInfo& sample_info, const EndpointInfo& writer,
               Pending&) override {
    Accept(*static_cast<const T*>(sample), sample_info, writer);
  }

  void DeliverMoving(void* sample, const SampleInfo& sample_info, const EndpointInfo& writer,
                     Pending&) override {
    Accept(std::move(*static_cast<T*>(sample)), sample_info, writer);
  }

 private:
  // Stores a delivered sample (copied or moved in) in its instance's history, unless exclusive
  // ownership rejects the writer.
  template <class Typed>
  void Accept(Typed&& typed, const SampleInfo& sample_info, const EndpointInfo& writer) {
    Instance& instance = instances_[msgs::KeyOf(typed)];
    if (info_.qos.ownership == Ownership::kExclusive) {
      // Accept the owner, or a writer that beats it (higher strength; equal strength: the
      // older writer, a consistent tie-break as DDS requires).
      const bool accept = instance.owner_id == 0 || instance.owner_id == writer.id ||
                          writer.strength > instance.owner_strength ||
                          (writer.strength == instance.owner_strength &&
                           writer.id < instance.owner_id);
      if (!accept) return;
      instance.owner_id = writer.id;
      instance.owner_strength = writer.strength;
    }
    instance.samples.push_back({{std::forward<Typed>(typed), sample_info}, false});
    ++unread_;
    if (info_.qos.history == History::kKeepLast &&
        instance.samples.size() > static_cast<std::size_t>(info_.qos.history_depth)) {
      if (!instance.samples.front().read) --unread_;
      instance.samples.pop_front();
    }
  }

  struct Entry {
    Sample<T> sample;
    bool read = false;
  };
  struct Instance {
    std::deque<Entry> samples;
    std::uint64_t owner_id = 0;
    std::int32_t owner_strength = 0;
  };

  void NotifyLiveliness(std::int32_t alive_change, Pending& pending) {
    if (!on_liveliness_changed_) return;
    LivelinessChange change;
    change.alive_count = static_cast<std::int32_t>(matched_writers_.size());
    change.alive_count_change = alive_change;
    pending.push_back([callback = on_liveliness_changed_, change] { callback(change); });
  }

  std::shared_ptr<InProcessCore> core_;
  EndpointInfo info_;
  std::function<void(const LivelinessChange&)> on_liveliness_changed_;
  std::map<msgs::InstanceKey, Instance> instances_;
  std::set<std::uint64_t> matched_writers_;
  std::size_t unread_ = 0;
  ReaderStatus status_;
};

class InProcessWaitSet final : public ReaderWaitSet {
 public:
  explicit InProcessWaitSet(std::shared_ptr<InProcessCore> core) : core_(std::move(core)) {}

  void Attach(ReaderBase& reader) override {
    auto* node = dynamic_cast<ReaderNode*>(&reader);
    if (node == nullptr || node->core() != core_.get()) {
      throw std::invalid_argument("ReaderWaitSet::Attach: reader of another bus");
    }
    std::lock_guard lock(core_->mutex);
    readers_.push_back(node);
  }

  bool Wait(Duration timeout) override {
    std::unique_lock lock(core_->mutex);
    return WaitUntil(core_->changed, lock, timeout, [&] {
      for (const ReaderNode* reader : readers_) {
        if (reader->HasUnreadLocked()) return true;
      }
      return false;
    });
  }

 private:
  std::shared_ptr<InProcessCore> core_;
  std::vector<ReaderNode*> readers_;
};

}  // namespace
}  // namespace detail

std::unique_ptr<ReaderWaitSet> InProcessBus::CreateWaitSet() {
  return std::make_unique<detail::InProcessWaitSet>(core_);
}

InProcessBus::InProcessBus() : InProcessBus(Options{}) {}

InProcessBus::InProcessBus(Options options)
    : core_(std::make_shared<detail::InProcessCore>(std::move(options.clock_ns))) {}

InProcessBus::~InProcessBus() = default;

std::unique_ptr<WriterBase> InProcessBus::CreateWriterFor(TopicId id, const Partition& partition,
                                                          const WriterOptions& options) {
  detail::EndpointInfo info;
  info.topic = id;
  info.partition = partition;
  info.qos = WriterQos(id, options);
  info.strength = options.ownership_strength;
  return VisitTopicType(id, [&]<class T>() -> std::unique_ptr<WriterBase> {
    return std::make_unique<detail::InProcessWriter<T>>(core_, info);
  });
}

std::unique_ptr<ReaderBase> InProcessBus::CreateReaderFor(TopicId id, const Partition& partition,
                                                          const ReaderOptions& options) {
  detail::EndpointInfo info;
  info.topic = id;
  info.partition = partition;
  info.qos = ReaderQos(id, options);
  return VisitTopicType(id, [&]<class T>() -> std::unique_ptr<ReaderBase> {
    return std::make_unique<detail::InProcessReader<T>>(core_, info, options);
  });
}

}  // namespace swarmcare::transport
