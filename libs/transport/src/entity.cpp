// RAII over the Cyclone C API (dds/entity.h).
#include "swarmcare/transport/dds/entity.h"

#include <limits>
#include <map>
#include <mutex>

namespace swarmcare::transport::dds {

void ThrowDdsError(dds_return_t return_code, const char* call) {
  throw DdsError(call, return_code, dds_strretcode(return_code));
}

dds_duration_t ToDdsDuration(Duration duration) {
  if (duration == kInfinite || duration.count() >= std::numeric_limits<dds_duration_t>::max()) {
    return DDS_INFINITY;
  }
  return static_cast<dds_duration_t>(duration.count());
}

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) ThrowDdsError(DDS_RETCODE_OUT_OF_RESOURCES, "dds_create_qos");
}

Qos::~Qos() { dds_delete_qos(qos_); }

std::unique_ptr<Qos> MakeQos(const QosPolicy& policy, std::int32_t ownership_strength) {
  auto qos = std::make_unique<Qos>();
  dds_qos_t* q = qos->get();
  // max_blocking_time only matters for keep-all writers; 100 ms bounds a stalled reliable write.
  dds_qset_reliability(q,
                       policy.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                    : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(q, policy.durability == Durability::kTransientLocal
                             ? DDS_DURABILITY_TRANSIENT_LOCAL
                             : DDS_DURABILITY_VOLATILE);
  if (policy.history == History::kKeepAll) {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, policy.history_depth);
  }
  if (policy.durability == Durability::kTransientLocal) {
    // What a transient-local writer replays to late joiners: its keep-last history.
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST,
                                policy.history == History::kKeepAll ? 1 : policy.history_depth,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  dds_qset_deadline(q, ToDdsDuration(policy.deadline));
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, ToDdsDuration(policy.liveliness_lease));
  dds_qset_ownership(q, policy.ownership == Ownership::kExclusive ? DDS_OWNERSHIP_EXCLUSIVE
                                                                  : DDS_OWNERSHIP_SHARED);
  if (policy.ownership == Ownership::kExclusive) {
    dds_qset_ownership_strength(q, ownership_strength);
  }
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return qos;
}

// ---- participant and domain -------------------------------------------------------------------

struct Participant::DomainRef {
  Entity domain;  // empty when the domain existed before (created by other code in the process)
};

namespace {

std::mutex& DomainMutex() {
  static std::mutex mutex;
  return mutex;
}

std::map<std::uint32_t, std::weak_ptr<Participant::DomainRef>>& Domains() {
  static std::map<std::uint32_t, std::weak_ptr<Participant::DomainRef>> domains;
  return domains;
}

}  // namespace

Participant::Participant(std::uint32_t domain_id, const std::string& cyclone_config,
                         const std::string& name)
    : domain_id_(domain_id) {
  {
    std::lock_guard lock(DomainMutex());
    domain_ = Domains()[domain_id].lock();
    if (!domain_) {
      domain_ = std::make_shared<DomainRef>();
      const dds_entity_t domain = dds_create_domain(domain_id, cyclone_config.c_str());
      if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
        // Already created in this process by someone else: use it as configured.
      } else {
        domain_->domain = Entity(Check(domain, "dds_create_domain"));
      }
      Domains()[domain_id] = domain_;
    }
  }
  auto qos = std::make_unique<Qos>();
  dds_qset_entity_name(qos->get(), name.c_str());
  participant_ = Entity(Check(dds_create_participant(domain_id, qos->get(), nullptr),
                              "dds_create_participant"));
}

Participant::~Participant() {
  participant_.Reset();
  std::lock_guard lock(DomainMutex());
  domain_.reset();  // deletes the domain when this was its last participant
}

// ---- waitset ----------------------------------------------------------------------------------

WaitSet::WaitSet(dds_entity_t participant)
    : waitset_(Check(dds_create_waitset(participant), "dds_create_waitset")) {}

void WaitSet::Attach(dds_entity_t entity_or_condition, dds_attach_t token) {
  Check(dds_waitset_attach(waitset_.get(), entity_or_condition, token), "dds_waitset_attach");
}

int WaitSet::Wait(Duration timeout) {
  return Check(dds_waitset_wait(waitset_.get(), nullptr, 0, ToDdsDuration(timeout)),
               "dds_waitset_wait");
}

}  // namespace swarmcare::transport::dds
