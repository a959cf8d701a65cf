// The keystore's files as Fast DDS itself takes them: a participant made with an enclave's
// dds.sec.* properties exists, its role's endpoints can be created and others cannot, and
// the subject-order mistake that CheckEnclave names is one Fast DDS refuses.

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <memory>

#include "control_actionPubSubTypes.h"
#include "idl/participant.h"
#include "idl/security_files.h"
#include "idl/topics.h"
#include "measurement.h"
#include "measurementPubSubTypes.h"
#include "tests/keystore/keystore_fixture.h"
#include "tests/support/test_domain.h"
#include "tools/keystore/enclave_layout.h"
#include "tools/keystore/permissions_xml.h"
#include "tools/keystore/roles.h"

// GCC says ASan with __SANITIZE_ADDRESS__, Clang with __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KEYSTORE_TEST_ADDRESS_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(KEYSTORE_TEST_ADDRESS_SANITIZER)
#include <sanitizer/lsan_interface.h>
#define KEYSTORE_TEST_LEAK_SANITIZER 1
#endif

namespace neurodmc::keystore::testing {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct ParticipantDeleter {
  void operator()(fdds::DomainParticipant* participant) const {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};
using ParticipantPtr = std::unique_ptr<fdds::DomainParticipant, ParticipantDeleter>;

ParticipantPtr SecuredParticipant(const fs::path& enclave) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name("keystore-test");
  const EnclavePaths files = EnclavePathsIn(enclave);
  dds::UseSecurity(
      {files.identity_ca.string(), files.certificate.string(), files.private_key.string(),
       files.permissions_ca.string(), files.governance.string(), files.permissions.string()},
      &qos);
  return ParticipantPtr(fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(neurodmc::testing::TestDomain()), qos));
}

// A participant that Fast DDS is expected to refuse after authenticating it. Fast DDS 2.9
// then leaks the local identity handle (PKIDH::get_identity_handle's): the library's, not
// ours to free, so LeakSanitizer looks away during this one call.
ParticipantPtr RefusedParticipant(const fs::path& enclave) {
#if defined(KEYSTORE_TEST_LEAK_SANITIZER)
  const __lsan::ScopedDisabler leaks_of_fast_dds;
#endif
  return SecuredParticipant(enclave);
}

// Whether a writer (or a reader) of @p topic can be created on @p participant.
template <class PubSubType>
bool CanCreate(fdds::DomainParticipant* participant, const char* topic_name, bool writer) {
  fdds::TypeSupport type(new PubSubType());
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) return false;
  auto* topic = dynamic_cast<fdds::Topic*>(participant->lookup_topicdescription(topic_name));
  if (topic == nullptr) {
    topic = participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  if (topic == nullptr) return false;
  if (writer) {
    fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    return publisher != nullptr &&
           publisher->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT) != nullptr;
  }
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  return subscriber != nullptr &&
         subscriber->create_datareader(topic, fdds::DATAREADER_QOS_DEFAULT) != nullptr;
}

using KeystoreDdsTest = KeystoreTest;

TEST_F(KeystoreDdsTest, AMonitorMayReadControlActionsButNotWriteThem) {
  const fs::path enclave = Add("monitor1", "monitor");
  ASSERT_TRUE(CheckEnclave(enclave).empty()) << Describe(CheckEnclave(enclave));
  const ParticipantPtr participant = SecuredParticipant(enclave);
  ASSERT_NE(participant, nullptr) << "Fast DDS refused a good enclave";
  EXPECT_TRUE(CanCreate<neurodmc::ControlActionPubSubType>(participant.get(),
                                                           dds::kControlActionTopic, false));
  EXPECT_FALSE(CanCreate<neurodmc::ControlActionPubSubType>(participant.get(),
                                                            dds::kControlActionTopic, true));
}

TEST_F(KeystoreDdsTest, APlantMayWriteMeasurementsButNotControlActions) {
  const ParticipantPtr participant = SecuredParticipant(Add("plant1", "plant"));
  ASSERT_NE(participant, nullptr) << "Fast DDS refused a good enclave";
  EXPECT_TRUE(
      CanCreate<neurodmc::MeasurementPubSubType>(participant.get(), dds::kMeasurementTopic, true));
  EXPECT_FALSE(CanCreate<neurodmc::ControlActionPubSubType>(participant.get(),
                                                            dds::kControlActionTopic, true));
}

// The whole handshake (authentication, permissions exchange, keys) with this governance:
// a plant's measurement reaches a monitor.
TEST_F(KeystoreDdsTest, APlantsMeasurementReachesAMonitor) {
  const ParticipantPtr plant = SecuredParticipant(Add("plant1", "plant"));
  const ParticipantPtr monitor = SecuredParticipant(Add("monitor1", "monitor"));
  ASSERT_NE(plant, nullptr);
  ASSERT_NE(monitor, nullptr);
  fdds::TypeSupport plant_type(new neurodmc::MeasurementPubSubType());
  fdds::TypeSupport monitor_type(new neurodmc::MeasurementPubSubType());
  ASSERT_EQ(plant_type.register_type(plant.get()), ReturnCode_t::RETCODE_OK);
  ASSERT_EQ(monitor_type.register_type(monitor.get()), ReturnCode_t::RETCODE_OK);
  fdds::Topic* plant_topic = plant->create_topic(dds::kMeasurementTopic, plant_type.get_type_name(),
                                                 fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* monitor_topic = monitor->create_topic(
      dds::kMeasurementTopic, monitor_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(plant_topic, nullptr);
  ASSERT_NE(monitor_topic, nullptr);
  fdds::DataWriter* writer = plant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)
                                 ->create_datawriter(plant_topic, fdds::DATAWRITER_QOS_DEFAULT);
  fdds::DataReader* reader = monitor->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)
                                 ->create_datareader(monitor_topic, fdds::DATAREADER_QOS_DEFAULT);
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);

  neurodmc::Measurement sent;
  sent.loop_id(neurodmc::testing::TestLoopId("keystore"));
  sent.sequence_number(7);
  // The reader is best-effort: write until one arrives, each wait bounded (20 s in all).
  // (ToDdsDuration also links idl/participant.cc, whose ASan options skip Fast DDS's own
  // new-delete mismatch when a writer is deleted.)
  bool received = false;
  for (int attempt = 0; attempt < 100 && !received; ++attempt) {
    ASSERT_TRUE(writer->write(&sent));
    received = reader->wait_for_unread_message(
        neurodmc::dds::detail::ToDdsDuration(std::chrono::milliseconds(200)));
  }
  ASSERT_TRUE(received) << "no measurement crossed the secured domain";
  neurodmc::Measurement taken;
  fdds::SampleInfo info;
  ASSERT_EQ(reader->take_next_sample(&taken, &info), ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(taken.loop_id().to_string(), sent.loop_id().to_string());
  EXPECT_EQ(taken.sequence_number(), 7u);
}

TEST_F(KeystoreDdsTest, ASubjectInAnotherOrderIsRefusedByFastDdsAndNamedByTheCheck) {
  const fs::path enclave = Add("plant1", "plant");
  const auto now = std::chrono::system_clock::now();
  const std::string permissions = PermissionsXml("plant1", "O=neurodmc,OU=plant,CN=plant1",
                                                 {now - kDay, now + kDay}, *FindRole("plant"));
  WritePublic(EnclavePathsIn(enclave).permissions_xml, permissions);
  WritePublic(EnclavePathsIn(enclave).permissions, SignWithKeystoreCa(keystore_, permissions));
  EXPECT_TRUE(HasProblem(CheckEnclave(enclave), kPermissionsFile, "another order"));
  EXPECT_EQ(RefusedParticipant(enclave), nullptr);
}

TEST_F(KeystoreDdsTest, ACertificateOfAnotherCaIsRefusedByFastDds) {
  const fs::path enclave = Add("plant1", "plant");
  IdentityOptions same;
  same.name = "plant1";
  same.role = "plant";
  const EnclavePaths foreign = EnclavePathsIn(AddIdentity(OtherKeystore(), same));
  fs::copy_file(foreign.certificate, EnclavePathsIn(enclave).certificate,
                fs::copy_options::overwrite_existing);
  fs::copy_file(foreign.private_key, EnclavePathsIn(enclave).private_key,
                fs::copy_options::overwrite_existing);
  EXPECT_TRUE(HasProblem(CheckEnclave(enclave), kCertificateFile, "another CA"));
  EXPECT_EQ(SecuredParticipant(enclave), nullptr);
}

}  // namespace
}  // namespace neurodmc::keystore::testing
