// Thin RAII over the Cyclone DDS 0.10 C API: the one error path, owned entity handles, QoS
// objects, the participant (with its domain) and waitsets.
//
// This header includes <dds/dds.h>: only transport sources, benchmarks and tests that need the
// raw C API include it. Service code uses bus.h / dds_bus.h instead.
//
// Rules: every C call's result goes through Check(), which throws DdsError carrying the call's
// name and dds_strretcode(); destructors never throw (a failing dds_delete during teardown is
// ignored: the handle is gone either way); deleting a participant deletes its children, so
// child Entities may be destroyed after it (their dds_delete then fails harmlessly).
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

#include "swarmcare/transport/errors.h"
#include "swarmcare/transport/topics.h"

namespace swarmcare::transport::dds {

// Throws DdsError(call, rc, dds_strretcode(rc)).
[[noreturn]] void ThrowDdsError(dds_return_t return_code, const char* call);

// The one check: returns `result` when >= 0 (entity handles are positive), throws otherwise.
inline dds_return_t Check(dds_return_t result, const char* call) {
  if (result < 0) ThrowDdsError(result, call);
  return result;
}

// kInfinite (and anything that does not fit) -> DDS_INFINITY.
dds_duration_t ToDdsDuration(Duration duration);

// Owns one dds_entity_t; move-only; deletes it on destruction (never throws).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { Reset(); }
  Entity(Entity&& other) noexcept : handle_(other.Release()) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      Reset();
      handle_ = other.Release();
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  dds_entity_t Release() {
    const dds_entity_t handle = handle_;
    handle_ = 0;
    return handle;
  }
  void Reset() noexcept {
    if (handle_ > 0) (void)dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

// Owns a dds_qos_t.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// The QoS of an endpoint (or topic) with `policy`, XCDR1 data representation (interoperable with
// every vendor's final types), and, for a writer of an exclusive topic, the ownership strength.
std::unique_ptr<Qos> MakeQos(const QosPolicy& policy, std::int32_t ownership_strength = 0);

// A participant and, through a per-process reference count, the Cyclone domain it lives in:
// the first participant of a domain id creates the domain with `cyclone_config` (XML or
// "file://..." list, see cyclone_config.h); later ones share it (their config is not applied
// again: one process, one configuration per domain); the last one deletes it.
class Participant {
 public:
  Participant(std::uint32_t domain_id, const std::string& cyclone_config,
              const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t get() const { return participant_.get(); }
  std::uint32_t domain_id() const { return domain_id_; }

  struct DomainRef;

 private:
  std::uint32_t domain_id_;
  std::shared_ptr<DomainRef> domain_;
  Entity participant_;
};

// A waitset with a timeout: attach conditions or entities, wait until one triggers.
class WaitSet {
 public:
  explicit WaitSet(dds_entity_t participant);
  void Attach(dds_entity_t entity_or_condition, dds_attach_t token = 0);
  // Number of attached entities that triggered; 0 when the timeout passed first.
  int Wait(Duration timeout);
  dds_entity_t get() const { return waitset_.get(); }

 private:
  Entity waitset_;
};

}  // namespace swarmcare::transport::dds
