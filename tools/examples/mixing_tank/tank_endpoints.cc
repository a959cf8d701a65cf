#include "tank_endpoints.h"

#include <fastcdr/exceptions/Exception.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <stdexcept>

#include "control_actionPubSubTypes.h"
#include "disturbancePubSubTypes.h"
#include "measurementPubSubTypes.h"
#include "set_pointPubSubTypes.h"

namespace mixing_tank {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// DDS Security as the contract's table gives it (neurodmc idl/README.md, "Security"): the
// builtin plugins and the enclave's six files, as file:// URIs with absolute paths.
void UseSecurity(const std::string& enclave, fdds::DomainParticipantQos* qos) {
  const std::string folder = std::filesystem::absolute(enclave).lexically_normal().string();
  const auto file = [&](const char* name) { return "file://" + folder + "/" + name; };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  auto& properties = qos->properties().properties();
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back(auth + "identity_ca", file("identity_ca.cert.pem"));
  properties.emplace_back(auth + "identity_certificate", file("cert.pem"));
  properties.emplace_back(auth + "private_key", file("key.pem"));
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back(access + "permissions_ca", file("permissions_ca.cert.pem"));
  properties.emplace_back(access + "governance", file("governance.p7s"));
  properties.emplace_back(access + "permissions", file("permissions.p7s"));
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// The contract's names (neurodmc idl/README.md). The type names are those fastddsgen
// registers: "neurodmc::Measurement" and so on.
constexpr char kMeasurementTopic[] = "neurodmc/measurement";
constexpr char kDisturbanceTopic[] = "neurodmc/disturbance";
constexpr char kControlActionTopic[] = "neurodmc/control_action";
constexpr char kSetPointTopic[] = "neurodmc/set_point";
constexpr char kControlPathWriter[] = "neurodmc_control_path_writer";
constexpr char kControlPathReader[] = "neurodmc_control_path_reader";

// The control this plant reads, decoded without letting a malformed payload throw: the
// deserialize fastddsgen 2.3 generates lets Fast CDR's BadParamException (an encapsulation
// header of no CDR kind) escape on Fast DDS's receive thread (idl/README.md, "Malformed
// samples").
class GuardedControlActionType final : public neurodmc::ControlActionPubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return neurodmc::ControlActionPubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};
constexpr char kSetPointWriter[] = "neurodmc_set_point_writer";

eprosima::fastrtps::Duration_t ToDuration(std::chrono::nanoseconds d) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(d);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(seconds.count()),
                                        static_cast<std::uint32_t>((d - seconds).count()));
}

fdds::Topic* MakeTopic(fdds::DomainParticipant* participant, const std::string& name,
                       fdds::TypeSupport type) {
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot register the type " + type.get_type_name());
  }
  fdds::Topic* topic =
      participant->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!topic) throw std::runtime_error("cannot create the topic " + name);
  return topic;
}

}  // namespace

void MatchCount::Set(int count) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    count_ = count;
  }
  changed_.notify_all();
}

bool MatchCount::WaitFor(int at_least, std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_until(lock, deadline, [&] { return count_ >= at_least; });
}

void ControlListener::on_data_available(fdds::DataReader* reader) {
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
    // Every loop of the domain shares the topic (keyed by loop_id): keep ours.
    if (info.valid_data && sample_.loop_id().to_string() == loop_id_) on_control_(sample_);
  }
}

TankEndpoints::TankEndpoints(int domain, const std::string& qos_file,
                             const std::string& participant_profile,
                             const std::string& security_enclave, const std::string& loop_id,
                             std::function<void(const neurodmc::ControlAction&)> on_control)
    : control_listener_(loop_id, std::move(on_control)) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load the QoS profiles of " + qos_file);
  }
  try {
    fdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(participant_profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("no participant profile " + participant_profile + " in " + qos_file);
    }
    if (!security_enclave.empty()) UseSecurity(security_enclave, &qos);
    participant_ = factory->create_participant(domain, qos);
    if (!participant_) {
      throw std::runtime_error("cannot create a participant on domain " + std::to_string(domain) +
                               " with the profile " + participant_profile +
                               (security_enclave.empty()
                                    ? std::string()
                                    : " and the security enclave " + security_enclave));
    }
    fdds::Topic* measurement = MakeTopic(participant_, kMeasurementTopic,
                                         fdds::TypeSupport(new neurodmc::MeasurementPubSubType()));
    fdds::Topic* disturbance = MakeTopic(participant_, kDisturbanceTopic,
                                         fdds::TypeSupport(new neurodmc::DisturbancePubSubType()));
    fdds::Topic* setpoint = MakeTopic(participant_, kSetPointTopic,
                                      fdds::TypeSupport(new neurodmc::SetPointPubSubType()));
    fdds::Topic* control = MakeTopic(participant_, kControlActionTopic,
                                     fdds::TypeSupport(new GuardedControlActionType()));
    fdds::Publisher* publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    fdds::Subscriber* subscriber = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher || !subscriber)
      throw std::runtime_error("cannot create a publisher or subscriber");
    measurement_writer_ = publisher->create_datawriter_with_profile(measurement, kControlPathWriter,
                                                                    &measurement_matches_);
    disturbance_writer_ = publisher->create_datawriter_with_profile(disturbance, kControlPathWriter,
                                                                    &disturbance_matches_);
    setpoint_writer_ =
        publisher->create_datawriter_with_profile(setpoint, kSetPointWriter, &setpoint_matches_);
    control_reader_ =
        subscriber->create_datareader_with_profile(control, kControlPathReader, &control_listener_);
    if (!measurement_writer_ || !disturbance_writer_ || !setpoint_writer_ || !control_reader_) {
      throw std::runtime_error("cannot create the writers and the reader (are the profiles in " +
                               qos_file + "?)");
    }
  } catch (...) {
    DeleteAll();
    throw;
  }
}

TankEndpoints::~TankEndpoints() { DeleteAll(); }

void TankEndpoints::DeleteAll() {
  if (!participant_) return;
  // Entities first: no listener of ours may run after this object is gone.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

bool TankEndpoints::WaitForController(int readers, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  return measurement_matches_.count.WaitFor(readers, deadline) &&
         disturbance_matches_.count.WaitFor(readers, deadline) &&
         setpoint_matches_.count.WaitFor(readers, deadline) &&
         control_listener_.count.WaitFor(1, deadline);
}

bool TankEndpoints::AnnounceEnd(neurodmc::Disturbance& d, neurodmc::Measurement& m) {
  const eprosima::fastrtps::rtps::InstanceHandle_t any;  // found from the key
  const bool disturbance = disturbance_writer_->dispose(&d, any) == ReturnCode_t::RETCODE_OK;
  return measurement_writer_->dispose(&m, any) == ReturnCode_t::RETCODE_OK && disturbance;
}

bool TankEndpoints::SetPointAcknowledged(std::chrono::nanoseconds timeout) {
  return setpoint_writer_->wait_for_acknowledgments(ToDuration(timeout)) ==
         ReturnCode_t::RETCODE_OK;
}

bool TankEndpoints::MeasurementsAcknowledged(std::chrono::nanoseconds timeout) {
  return measurement_writer_->wait_for_acknowledgments(ToDuration(timeout)) ==
         ReturnCode_t::RETCODE_OK;
}

}  // namespace mixing_tank
