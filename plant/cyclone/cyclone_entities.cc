#include "plant/cyclone/cyclone_entities.h"

#include <algorithm>

#include "plant/cyclone/cyclone_security.h"

namespace neurodmc::cyclone {
namespace {

using Clock = std::chrono::steady_clock;

dds_entity_t Check(dds_entity_t entity, const std::string& what) {
  if (entity < 0) {
    throw std::runtime_error("Cyclone DDS: cannot create " + what + ": " + dds_strretcode(entity));
  }
  return entity;
}

dds_duration_t ToDuration(std::chrono::nanoseconds duration) {
  return std::max<dds_duration_t>(0, duration.count());
}

dds_entity_t CreateParticipant(int domain, const std::string& enclave) {
  const auto id = static_cast<dds_domainid_t>(domain);
  const std::string where = "on domain " + std::to_string(domain);
  if (enclave.empty()) {
    return Check(dds_create_participant(id, nullptr, nullptr), "a participant " + where);
  }
  const Qos qos = SecureParticipantQos(enclave);
  const dds_entity_t participant = dds_create_participant(id, qos.get(), nullptr);
  if (participant < 0) {
    // Cyclone's return code says only "error"; its security plugins log the reason first.
    throw std::runtime_error(
        "Cyclone DDS: cannot create a secured participant " + where +
        " from the security enclave " + enclave + " (" + dds_strretcode(participant) +
        "): DDS Security refused its files (the reason is in the line logged above): a "
        "certificate not of its identity CA, permissions not signed by its permissions CA or "
        "not for the certificate's subject, or a governance or permissions that Cyclone cannot "
        "parse (it refuses domain ids above 230) or that do not cover this domain");
  }
  return participant;
}

}  // namespace

Participant::Participant(int domain, const std::string& enclave)
    : participant_(CreateParticipant(domain, enclave)) {}

Participant::~Participant() { dds_delete(participant_); }

Endpoint::Endpoint(const Participant& participant, const dds_topic_descriptor_t* descriptor,
                   const char* topic_name, const Qos& qos, Kind kind)
    : kind_(kind) {
  const std::string name(topic_name);
  const dds_entity_t pp = participant.handle();
  try {
    topic_ =
        Check(dds_create_topic(pp, descriptor, topic_name, qos.get(), nullptr), "topic " + name);
    endpoint_ = Check(kind == Kind::kWriter ? dds_create_writer(pp, topic_, qos.get(), nullptr)
                                            : dds_create_reader(pp, topic_, qos.get(), nullptr),
                      (kind == Kind::kWriter ? "a writer of " : "a reader of ") + name);
    // The endpoint itself wakes its waitset only when the match count changes; data wakes
    // the other one through a read condition, which the status mask does not affect.
    Check(dds_set_status_mask(endpoint_, kind == Kind::kWriter ? DDS_PUBLICATION_MATCHED_STATUS
                                                               : DDS_SUBSCRIPTION_MATCHED_STATUS),
          "the status mask of " + name);
    match_waitset_ = Check(dds_create_waitset(pp), "a waitset for " + name);
    Check(dds_waitset_attach(match_waitset_, endpoint_, endpoint_), "a waitset for " + name);
    if (kind == Kind::kReader) {
      data_condition_ =
          Check(dds_create_readcondition(endpoint_, DDS_ANY_STATE), "a read condition on " + name);
      data_waitset_ = Check(dds_create_waitset(pp), "a waitset for " + name);
      Check(dds_waitset_attach(data_waitset_, data_condition_, data_condition_),
            "a waitset for " + name);
    }
  } catch (...) {
    DeleteAll();
    throw;
  }
}

Endpoint::~Endpoint() { DeleteAll(); }

void Endpoint::DeleteAll() {
  // Children first. A participant deleted before us made these handles stale; deleting a
  // stale handle only returns an error.
  for (dds_entity_t entity : {data_waitset_, match_waitset_, data_condition_, endpoint_, topic_}) {
    if (entity > 0) dds_delete(entity);
  }
}

int Endpoint::matched() const {
  if (kind_ == Kind::kWriter) {
    dds_publication_matched_status_t status;
    return dds_get_publication_matched_status(endpoint_, &status) == DDS_RETCODE_OK
               ? static_cast<int>(status.current_count)
               : 0;
  }
  dds_subscription_matched_status_t status;
  return dds_get_subscription_matched_status(endpoint_, &status) == DDS_RETCODE_OK
             ? static_cast<int>(status.current_count)
             : 0;
}

bool Endpoint::WaitForMatch(std::chrono::nanoseconds timeout, int count) const {
  const Clock::time_point deadline = Clock::now() + timeout;
  // Reading the status resets its trigger, so each wait sleeps until the next change.
  while (matched() < count) {
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) return false;
    if (dds_waitset_wait(match_waitset_, nullptr, 0, ToDuration(left)) < 0) return false;
  }
  return true;
}

bool Endpoint::WaitForAcknowledgments(std::chrono::nanoseconds timeout) const {
  return kind_ == Kind::kWriter &&
         dds_wait_for_acks(endpoint_, ToDuration(timeout)) == DDS_RETCODE_OK;
}

bool Endpoint::WaitForData(std::chrono::nanoseconds timeout) const {
  return kind_ == Kind::kReader &&
         dds_waitset_wait(data_waitset_, nullptr, 0, ToDuration(timeout)) > 0;
}

bool Endpoint::WriteUntyped(const void* sample, std::string* error) const {
  const dds_return_t rc = dds_write(endpoint_, sample);
  if (rc == DDS_RETCODE_OK) return true;
  if (error) *error = dds_strretcode(rc);
  return false;
}

bool Endpoint::DisposeUntyped(const void* sample, std::string* error) const {
  const dds_return_t rc = dds_dispose(endpoint_, sample);
  if (rc == DDS_RETCODE_OK) return true;
  if (error) *error = dds_strretcode(rc);
  return false;
}

}  // namespace neurodmc::cyclone
