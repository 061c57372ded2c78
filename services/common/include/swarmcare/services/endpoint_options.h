// Endpoint options by timing mode, the same for every service: in lockstep simulated time is not
// wall time, so readers and writers ask for no wall-clock deadline or liveliness lease (bus.h);
// in real time the topic table's QoS applies unchanged.
#pragma once

#include "swarmcare/transport/bus.h"

namespace swarmcare::services {

inline transport::ReaderOptions ReaderOptionsFor(bool lockstep) {
  transport::ReaderOptions options;
  if (lockstep) options.deadline = options.liveliness_lease = transport::kInfinite;
  return options;
}

inline transport::WriterOptions WriterOptionsFor(bool lockstep) {
  transport::WriterOptions options;
  if (lockstep) options.deadline = options.liveliness_lease = transport::kInfinite;
  return options;
}

}  // namespace swarmcare::services
