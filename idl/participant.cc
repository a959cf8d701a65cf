#include "idl/participant.h"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>

#include <climits>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantFactoryQos.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "idl/participant_id.h"

namespace neurodmc::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Loads the QoS file of a participant. Fast DDS keeps the first definition of a profile
// name and only logs an error for a later file that redefines it, so a process whose
// participants asked for two different files would silently run on the first: refuse that.
void UseQosFile(const std::string& path) {
  static std::mutex mutex;
  static std::string in_use;  // canonical path of the file loaded first
  char buffer[PATH_MAX];
  const std::string canonical = realpath(path.c_str(), buffer) != nullptr ? buffer : path;
  std::lock_guard<std::mutex> lock(mutex);
  if (!in_use.empty() && in_use != canonical) {
    throw std::runtime_error("this process already uses the QoS profiles of '" + in_use +
                             "'; it cannot switch to '" + path +
                             "' (Fast DDS keeps the first definition of each profile)");
  }
  LoadQosProfiles(path);
  in_use = canonical;
}

// "a.b.c.d:port" as the locator of a Discovery Server; throws for anything else. Only a
// numeric IPv4 address: a name would need a resolver and could mean several hosts.
eprosima::fastrtps::rtps::Locator_t ParseServerLocator(const std::string& text) {
  const auto error = [&](const std::string& why) {
    return std::runtime_error("malformed discovery server address '" + text + "': " + why +
                              " (expected IPV4ADDRESS:PORT, e.g. 127.0.0.1:11811)");
  };
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos) throw error("no ':PORT'");
  const std::string address = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  in_addr parsed{};
  if (address.empty() || inet_pton(AF_INET, address.c_str(), &parsed) != 1) {
    throw error("'" + address + "' is not a numeric IPv4 address");
  }
  if (port_text.empty() || port_text.size() > 5 ||
      port_text.find_first_not_of("0123456789") != std::string::npos) {
    throw error("'" + port_text + "' is not a port number");
  }
  const long port = std::stol(port_text);
  if (port < 1 || port > 65535) throw error("port " + port_text + " is outside 1..65535");
  eprosima::fastrtps::rtps::Locator_t locator;  // UDPv4 by default
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
  eprosima::fastrtps::rtps::IPLocator::setPhysicalPort(locator, static_cast<uint16_t>(port));
  return locator;
}

// Makes the participant a Discovery Server CLIENT of the server at @p address: it announces
// itself to that server only and learns its peers from it, with no multicast discovery.
// The server is the one `fastdds discovery -i 0 -l ADDRESS -p PORT` starts: the CLI gives
// server id N the GUID prefix 44.53.<N>.5f.45.50.52.4f.53.49.4d.41, and a client must name
// the server's prefix to be answered.
void UseDiscoveryServer(const std::string& address, fdds::DomainParticipantQos* qos) {
  namespace frtps = eprosima::fastrtps::rtps;
  eprosima::fastdds::rtps::RemoteServerAttributes server;
  server.metatrafficUnicastLocatorList.push_back(ParseServerLocator(address));
  if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix)) {
    throw std::runtime_error("Fast DDS has no default GUID prefix for discovery server id 0");
  }
  auto& discovery = qos->wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = frtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.clear();
  discovery.m_DiscoveryServers.push_back(server);
}

}  // namespace

namespace detail {

eprosima::fastrtps::Duration_t ToDdsDuration(std::chrono::nanoseconds d) {
  if (d.count() < 0) d = std::chrono::nanoseconds(0);
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(d);
  const auto nanoseconds = d - seconds;
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(seconds.count()),
                                        static_cast<uint32_t>(nanoseconds.count()));
}

void ParticipantCore::ParticipantDeleter::operator()(fdds::DomainParticipant* p) const {
  if (p == nullptr) return;
  // Readers and writers first (inside delete_contained_entities), then the participant:
  // delete_participant refuses a participant that still has entities.
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
}

ParticipantCore::ParticipantCore(int domain_id, const ParticipantOptions& options)
    : domain_id_(domain_id), permissions_(options.security.permissions) {
  if (domain_id < 0 || domain_id > kMaxDomainId) {
    throw std::runtime_error("DDS domain id " + std::to_string(domain_id) +
                             " is out of range: it must be in 0.." + std::to_string(kMaxDomainId));
  }
  qos_file_ = FindQosProfileFile(options.qos_file);
  UseQosFile(qos_file_);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no participant QoS profile '" + options.profile + "' in " +
                             qos_file_);
  }
  if (!options.name.empty()) qos.name(options.name);
  // Not the lowest free id, which a process restarted after kill -9 shares with its dead
  // predecessor, whose ports its peers still write into (participant_id.h).
  if (qos.wire_protocol().participant_id < 0) {
    qos.wire_protocol().participant_id = FreshParticipantId(domain_id);
  }
  if (!options.discovery_server.empty()) UseDiscoveryServer(options.discovery_server, &qos);
  if (!options.security.empty()) UseSecurity(options.security, &qos);

  {
    // Whether a new participant starts enabled is the factory's (process-wide) setting:
    // switched for this creation only, under a lock, so that no other thread's participant
    // is made disabled by accident.
    static std::mutex factory_mutex;
    const std::lock_guard<std::mutex> lock(factory_mutex);
    fdds::DomainParticipantFactoryQos factory_qos;
    factory->get_qos(factory_qos);
    factory_qos.entity_factory().autoenable_created_entities = !options.enable_later;
    factory->set_qos(factory_qos);
    participant_.reset(factory->create_participant(static_cast<fdds::DomainId_t>(domain_id), qos));
    factory_qos.entity_factory().autoenable_created_entities = true;
    factory->set_qos(factory_qos);
  }
  if (!participant_) {
    throw std::runtime_error(
        "Fast DDS could not create a participant on domain " + std::to_string(domain_id) +
        " with profile '" + options.profile + "' from " + qos_file_ +
        (options.security.empty()
             ? std::string()
             : " with the DDS Security identity " + options.security.certificate) +
        " (see the Fast DDS log above)");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) {
    throw std::runtime_error("Fast DDS could not create a publisher on domain " +
                             std::to_string(domain_id));
  }
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) {
    throw std::runtime_error("Fast DDS could not create a subscriber on domain " +
                             std::to_string(domain_id));
  }
}

ParticipantCore::~ParticipantCore() = default;

void ParticipantCore::Enable() {
  if (participant_->is_enabled()) return;
  // The participant's own QoS keeps autoenable_created_entities, so enabling it enables the
  // publisher, the subscriber and their writers and readers, before discovery starts.
  if (participant_->enable() != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS could not enable the participant on domain " +
                             std::to_string(domain_id_));
  }
  // Enabling the participant does not report an endpoint that failed to enable: the one
  // DDS Security's access control refused stays disabled, and each of its writes would
  // fail. Refuse the start instead, naming the topic.
  std::vector<fdds::DataWriter*> writers;
  publisher_->get_datawriters(writers);
  for (const fdds::DataWriter* writer : writers) {
    if (!writer->is_enabled()) {
      throw std::runtime_error("Fast DDS could not enable the writer of topic '" +
                               writer->get_topic()->get_name() + "'" + SecurityHint(true) +
                               " (see the Fast DDS log above)");
    }
  }
  std::vector<fdds::DataReader*> readers;
  subscriber_->get_datareaders(readers);
  for (const fdds::DataReader* reader : readers) {
    if (!reader->is_enabled()) {
      throw std::runtime_error("Fast DDS could not enable the reader of topic '" +
                               reader->get_topicdescription()->get_name() + "'" +
                               SecurityHint(false) + " (see the Fast DDS log above)");
    }
  }
}

std::string ParticipantCore::SecurityHint(bool writer) const {
  if (permissions_.empty()) return {};
  return std::string(": a secured participant, whose permissions (") + permissions_ +
         ") may not allow it to " + (writer ? "publish" : "read") + " that topic";
}

fdds::Topic* ParticipantCore::AcquireTopic(const std::string& topic_name,
                                           const fdds::TypeSupport& type) {
  const std::string& type_name = type.get_type_name();
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(topic_name);
  if (it != topics_.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      throw std::runtime_error("topic '" + topic_name + "' already has type '" +
                               it->second.topic->get_type_name() + "', not '" + type_name + "'");
    }
    ++it->second.users;
    return it->second.topic;
  }
  if (participant_->find_type(type_name).empty()) {
    // The participant keeps its own reference to the type support.
    if (type.register_type(participant_.get()) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS could not register type '" + type_name + "'");
    }
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("Fast DDS could not create topic '" + topic_name + "' of type '" +
                             type_name + "'");
  }
  topics_.emplace(topic_name, TopicEntry{topic, 1});
  return topic;
}

void ParticipantCore::ReleaseTopic(fdds::Topic* topic) {
  if (topic == nullptr) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.topic != topic) continue;
    if (--it->second.users == 0) {
      participant_->delete_topic(topic);
      topics_.erase(it);
    }
    return;
  }
}

}  // namespace detail

Participant::Participant(int domain_id, const ParticipantOptions& options)
    : core_(std::make_shared<detail::ParticipantCore>(domain_id, options)) {}

}  // namespace neurodmc::dds

// GCC says ASan with __SANITIZE_ADDRESS__, Clang with __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NEURODMC_ADDRESS_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(NEURODMC_ADDRESS_SANITIZER)
// Fast DDS 2.9 deletes its statistics writer through a base pointer of another size
// (StatisticsWriterImpl, inside delete_datawriter), which AddressSanitizer reports as a
// new-delete-type-mismatch and aborts on. It is in the library, not in our code, and every
// process that deletes a writer hits it, so ASan builds of anything that links neurodmc_idl
// skip that one check. Not weak: Clang links its ASan runtime statically, and that
// runtime's own weak default would otherwise be the one kept.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif
