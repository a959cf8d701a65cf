#pragma once

#include <fastrtps/rtps/common/Time_t.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "idl/qos.h"
#include "idl/security_files.h"

namespace neurodmc::dds {

/// The largest DDS domain id: with the standard RTPS port mapping (7400 + 250 * domain + ...)
/// a larger id gives ports beyond 65535.
inline constexpr int kMaxDomainId = 232;

/// How a Participant is made.
struct ParticipantOptions {
  /// The QoS profile file; empty: FindQosProfileFile() decides.
  std::string qos_file;
  /// The participant profile in that file.
  std::string profile = kParticipantProfile;
  /// The participant name that discovery tools show; empty: the profile's ("neurodmc").
  std::string name;
  /// "address:port" of a Fast DDS Discovery Server to discover peers through, as a client
  /// (no multicast); empty: the profile's discovery (multicast on the loopback/LAN).
  std::string discovery_server;
  /// Create the participant disabled: the readers and writers made from it wait, invisible
  /// to discovery, until Participant::Enable(). A process that creates its endpoints while
  /// discovery already pairs them with a peer's can deadlock inside Fast DDS 2.9 (two
  /// endpoint locks taken in opposite orders, eProsima/Fast-DDS#3496); creating them all
  /// first and then enabling closes that window.
  bool enable_later = false;
  /// DDS Security: this participant's identity and permissions; empty: unsecured. The files
  /// are the caller's to check first (tools/keystore), since Fast DDS reports any fault in
  /// them only as "could not create a participant".
  SecurityFiles security = {};
};

namespace detail {

/// Converts a (non-negative) std::chrono duration to a Fast DDS duration.
eprosima::fastrtps::Duration_t ToDdsDuration(std::chrono::nanoseconds d);

/// The DDS entities one Participant owns: the DomainParticipant, one Publisher, one
/// Subscriber, the registered types and the topics. Shared by the Participant and every
/// TypedWriter/TypedReader made from it, so the entities are deleted (all of them,
/// delete_contained_entities then delete_participant) only when the last of those is gone,
/// whatever order they are destroyed in.
class ParticipantCore {
 public:
  /// @throws std::runtime_error, see Participant.
  ParticipantCore(int domain_id, const ParticipantOptions& options);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  /// See Participant::Enable().
  void Enable();

  /// Registers @p type (once per type name) and returns the topic @p topic_name, creating it
  /// on first use. Each call must be paired with ReleaseTopic. Thread-safe.
  /// @throws std::runtime_error if the topic exists with another type, or Fast DDS refuses.
  eprosima::fastdds::dds::Topic* AcquireTopic(const std::string& topic_name,
                                              const eprosima::fastdds::dds::TypeSupport& type);
  /// Deletes the topic when its last user releases it. Thread-safe.
  void ReleaseTopic(eprosima::fastdds::dds::Topic* topic);

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_.get(); }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  const std::string& qos_file() const { return qos_file_; }
  /// The signed permissions of a secured participant; empty: unsecured.
  const std::string& permissions() const { return permissions_; }
  /// For the error of an endpoint Fast DDS refused: on a secured participant, that its
  /// permissions may not allow it (DDS Security's access control is the likely cause);
  /// empty on an unsecured one.
  std::string SecurityHint(bool writer) const;

 private:
  struct ParticipantDeleter {
    void operator()(eprosima::fastdds::dds::DomainParticipant* p) const;
  };
  struct TopicEntry {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    int users = 0;
  };

  int domain_id_;
  std::string qos_file_;
  std::string permissions_;
  // Owns everything: the deleter removes the contained entities, then the participant, so
  // a constructor that throws half-way leaves nothing behind.
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipant, ParticipantDeleter> participant_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;    // owned by participant_
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;  // owned by participant_
  std::mutex mutex_;                                          // guards topics_
  std::map<std::string, TopicEntry> topics_;
};

}  // namespace detail

/// A DDS domain participant made from the neurodmc QoS profiles, with one publisher and one
/// subscriber for the TypedWriter and TypedReader objects made from it.
///
/// RAII: every DDS entity is deleted when the Participant and all the readers and writers
/// made from it are destroyed (they share ownership, so any destruction order is safe).
/// Not real-time safe (construction and destruction only).
class Participant {
 public:
  /// Loads the QoS profile file (ParticipantOptions::qos_file, else FindQosProfileFile())
  /// and creates the participant on @p domain_id from the profile.
  /// @throws std::runtime_error with the reason when the domain id is outside
  ///         0..kMaxDomainId, the profile file cannot be found or loaded, another profile
  ///         file was loaded by an earlier Participant of this process (Fast DDS would keep
  ///         the first file's profiles), the profile does not exist, or Fast DDS cannot
  ///         create the participant, publisher or subscriber. Nothing is left behind.
  explicit Participant(int domain_id, const ParticipantOptions& options = {});
  ~Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// Made with ParticipantOptions::enable_later: enables the participant and every reader
  /// and writer made from it so far, and starts discovery. Does nothing on an enabled one.
  /// @throws std::runtime_error when Fast DDS refuses.
  void Enable() { core_->Enable(); }

  int domain_id() const { return core_->domain_id(); }
  /// The QoS profile file that was loaded.
  const std::string& qos_file() const { return core_->qos_file(); }
  /// The Fast DDS participant, for what the typed layer does not cover.
  eprosima::fastdds::dds::DomainParticipant* native() const { return core_->participant(); }
  /// The shared entities, for TypedWriter and TypedReader.
  const std::shared_ptr<detail::ParticipantCore>& core() const { return core_; }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace neurodmc::dds
