// Finding and loading idl/neurodmc_qos.xml, and the settings of its profiles.
#include "idl/qos.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "tests/idl/test_support.h"
#include "tests/support/test_domain.h"

namespace neurodmc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

std::string RealPath(const std::string& path) {
  char buffer[PATH_MAX];
  return realpath(path.c_str(), buffer) != nullptr ? std::string(buffer) : std::string();
}

// Sets an environment variable for one test and restores it afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_.empty()) {
      unsetenv(name_);
    } else {
      setenv(name_, old_.c_str(), 1);
    }
  }

 private:
  const char* name_;
  std::string old_;
};

// A file in /tmp with the given content, removed at the end of the test.
class TempFile {
 public:
  explicit TempFile(const std::string& content) {
    char name[] = "/tmp/neurodmc_qos_test_XXXXXX";
    const int fd = mkstemp(name);
    if (fd < 0) throw std::runtime_error("mkstemp failed");
    close(fd);
    path_ = name;
    std::ofstream(path_) << content;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string SourceQosFile() { return std::string(NEURODMC_SOURCE_DIR) + "/idl/neurodmc_qos.xml"; }
std::string BuildQosFile() { return std::string(NEURODMC_BINARY_DIR) + "/idl/neurodmc_qos.xml"; }

TEST(FindQosProfileFile, PrefersTheExplicitPath) {
  ScopedEnv env(kQosFileEnvVar, BuildQosFile().c_str());
  EXPECT_EQ(FindQosProfileFile(SourceQosFile()), SourceQosFile());
}

TEST(FindQosProfileFile, RefusesAMissingExplicitPath) {
  try {
    FindQosProfileFile("/nonexistent/qos.xml");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/qos.xml"), std::string::npos) << e.what();
  }
}

TEST(FindQosProfileFile, UsesTheEnvironmentVariableNext) {
  ScopedEnv env(kQosFileEnvVar, SourceQosFile().c_str());
  EXPECT_EQ(FindQosProfileFile(), SourceQosFile());
}

TEST(FindQosProfileFile, RefusesAnEnvironmentVariableNamingNothing) {
  ScopedEnv env(kQosFileEnvVar, "/nonexistent/env.xml");
  try {
    FindQosProfileFile();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/env.xml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(kQosFileEnvVar), std::string::npos) << e.what();
  }
}

TEST(FindQosProfileFile, FindsTheBuildTreeCopyNextToTheBinary) {
  ScopedEnv env(kQosFileEnvVar, nullptr);
  // This binary runs from build/tests/, so the copy is ../idl/neurodmc_qos.xml from it.
  EXPECT_EQ(RealPath(FindQosProfileFile()), RealPath(BuildQosFile()));
}

TEST(LoadQosProfiles, RefusesAFileThatIsNotProfiles) {
  TempFile broken("<dds><profiles><participant profile_name=\"x\"><rtps>");
  EXPECT_THROW(LoadQosProfiles(broken.path()), std::runtime_error);
}

// After a load the file's profiles are in the factory, and loading it again succeeds.
TEST(LoadQosProfiles, LoadsTheShippedProfilesAndLoadsTheFileAgainWithoutError) {
  ASSERT_NO_THROW(LoadQosProfiles(BuildQosFile()));
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  for (const char* profile : {kParticipantProfile, kParticipantUdpProfile}) {
    EXPECT_EQ(factory->get_participant_qos_from_profile(profile, qos),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        << profile;
  }
  EXPECT_NE(factory->get_participant_qos_from_profile("neurodmc_no_such_profile", qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_NO_THROW(LoadQosProfiles(BuildQosFile()));
}

// The default participant: shared memory sized for a burst of 1000 loops (idl/README.md,
// "Fast DDS only"), then UDPv4; the UDP profile has no shared memory at all.
TEST(LoadQosProfiles, TheDefaultParticipantHasRoomForABurstOfAThousandLoops) {
  ASSERT_NO_THROW(LoadQosProfiles(BuildQosFile()));
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(factory->get_participant_qos_from_profile(kParticipantProfile, qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  const auto& transports = qos.transport().user_transports;
  ASSERT_EQ(transports.size(), 2u);
  const auto* shm = dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
      transports[0].get());
  ASSERT_NE(shm, nullptr);
  EXPECT_EQ(shm->segment_size(), 2u << 20);
  EXPECT_EQ(shm->port_queue_capacity(), 4096u);
  EXPECT_NE(
      dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(transports[1].get()),
      nullptr);
  ASSERT_EQ(factory->get_participant_qos_from_profile(kParticipantUdpProfile, qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  for (const auto& transport : qos.transport().user_transports) {
    EXPECT_EQ(
        dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(transport.get()),
        nullptr);
  }
}

// Each file is read once per process: a file that no longer parses after its first load is
// not handed to Fast DDS again (which would refuse it), and its profiles stay.
TEST(LoadQosProfiles, ReadsEachFileOnlyOnce) {
  const std::string profile = neurodmc::testing::TestLoopId("neurodmc_qos_test_once");
  TempFile extra(
      "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
      "<participant profile_name=\"" +
      profile +
      "\"><rtps/></participant>"
      "</profiles></dds>");
  ASSERT_NO_THROW(LoadQosProfiles(extra.path()));
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                profile, qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  std::ofstream(extra.path()) << "<dds><profiles><participant profile_name=\"x\"><rtps>";
  EXPECT_NO_THROW(LoadQosProfiles(extra.path()));
  TempFile broken("<dds><profiles><participant profile_name=\"x\"><rtps>");
  EXPECT_THROW(LoadQosProfiles(broken.path()), std::runtime_error);  // a new file is read
}

// Every endpoint profile, as the XML header documents it.
struct EndpointProfile {
  const char* writer;
  const char* reader;
  fdds::DurabilityQosPolicyKind durability;
  int depth;
};

// Names the test instance (and the value gtest prints) after the writer profile.
void PrintTo(const EndpointProfile& e, std::ostream* os) { *os << e.writer; }

class ShippedProfiles : public ::testing::TestWithParam<EndpointProfile> {
 protected:
  void SetUp() override { LoadQosProfiles(FindQosProfileFile()); }
};

TEST_P(ShippedProfiles, HaveTheDocumentedSettings) {
  const EndpointProfile& e = GetParam();
  Participant participant(neurodmc::testing::TestDomain());
  fdds::DataWriterQos w;
  fdds::Publisher* publisher = participant.core()->publisher();
  fdds::Subscriber* subscriber = participant.core()->subscriber();
  ASSERT_EQ(publisher->get_datawriter_qos_from_profile(e.writer, w),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::DataReaderQos r;
  ASSERT_EQ(subscriber->get_datareader_qos_from_profile(e.reader, r),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);

  for (const auto* reliability : {&w.reliability(), &r.reliability()}) {
    EXPECT_EQ(reliability->kind, fdds::RELIABLE_RELIABILITY_QOS);
  }
  EXPECT_EQ(w.durability().kind, e.durability);
  EXPECT_EQ(r.durability().kind, e.durability);
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(r.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, e.depth);
  EXPECT_EQ(r.history().depth, e.depth);
  EXPECT_EQ(w.resource_limits().max_instances, 1024);
  EXPECT_EQ(r.resource_limits().max_instances, 1024);
  // No endpoint sets a deadline (idl/README.md, "Why no endpoint sets a deadline"): a
  // requested one reschedules a timer per sample received, an offered one looks through
  // every instance per write. Writers offer the lease, readers request none.
  EXPECT_EQ(w.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(r.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(w.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(r.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(w.liveliness().lease_duration, Duration_t(2, 0));
  EXPECT_EQ(r.liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(w.liveliness().announcement_period, Duration_t(0, 500000000));
  // XCDR1: Fast DDS's default, and the only one the @final types use with other vendors.
  EXPECT_TRUE(w.representation().m_value.empty() ||
              w.representation().m_value.front() == fdds::XCDR_DATA_REPRESENTATION);
}

INSTANTIATE_TEST_SUITE_P(
    AllEndpoints, ShippedProfiles,
    ::testing::Values(EndpointProfile{kControlPathWriterProfile, kControlPathReaderProfile,
                                      fdds::VOLATILE_DURABILITY_QOS, 1024},
                      EndpointProfile{kStatusWriterProfile, kStatusReaderProfile,
                                      fdds::VOLATILE_DURABILITY_QOS, 1024},
                      EndpointProfile{kSetPointWriterProfile, kSetPointReaderProfile,
                                      fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1},
                      EndpointProfile{kCommandWriterProfile, kCommandReaderProfile,
                                      fdds::VOLATILE_DURABILITY_QOS, 16}),
    [](const ::testing::TestParamInfo<EndpointProfile>& profile) {
      return std::string(profile.param.writer);
    });

// The profiles reach the entities: the QoS of a created writer and reader.
TEST(ShippedProfilesApplied, CreatedEndpointsCarryTheProfile) {
  Participant participant(neurodmc::testing::TestDomain());
  TypedWriter<SetPoint> writer(participant);
  TypedReader<SetPoint> reader(participant);
  const fdds::DataWriterQos w = writer.native()->get_qos();
  const fdds::DataReaderQos r = reader.native()->get_qos();
  EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(w.history().depth, 1);
  EXPECT_EQ(r.history().depth, 1);
  EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);

  TypedWriter<Measurement> measurement_writer(participant);
  EXPECT_EQ(measurement_writer.native()->get_qos().deadline().period,
            eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(measurement_writer.native()->get_qos().history().depth, 1024);
}

}  // namespace
}  // namespace neurodmc::dds
