// InProcessBus: the publish/subscribe semantics of bus.h without DDS, inside one process.
//
// Models a DDS domain in memory: writers deliver synchronously, within Write(), to every matched
// reader's per-instance history (so a single-threaded program is fully deterministic: the same
// calls give the same samples in the same order); transient-local writers keep their last
// samples per instance for readers that join later; exclusive ownership picks the strongest
// writer per instance. Thread-safe (one mutex per bus), so a multi-threaded test may use it too;
// WaitFor* then block on a condition variable until data arrives or the timeout passes.
// Endpoints share the bus state, so they may outlive the InProcessBus object.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "swarmcare/transport/bus.h"

namespace swarmcare::transport {

namespace detail {
class InProcessCore;
}

class InProcessBus final : public Bus {
 public:
  struct Options {
    // Source timestamps (SampleInfo::source_timestamp_ns). Default: the steady clock. A batch
    // runner passes its simulated clock so that even SampleInfo is reproducible.
    std::function<std::int64_t()> clock_ns;
  };

  InProcessBus();
  explicit InProcessBus(Options options);
  ~InProcessBus() override;

  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;

  std::unique_ptr<ReaderWaitSet> CreateWaitSet() override;

 protected:
  std::unique_ptr<WriterBase> CreateWriterFor(TopicId id, const Partition& partition,
                                              const WriterOptions& options) override;
  std::unique_ptr<ReaderBase> CreateReaderFor(TopicId id, const Partition& partition,
                                              const ReaderOptions& options) override;

 private:
  std::shared_ptr<detail::InProcessCore> core_;
};

}  // namespace swarmcare::transport
