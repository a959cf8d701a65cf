// Participant: clear errors, and no DDS entity left behind on any path.
#include "idl/participant.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "tests/idl/test_support.h"
#include "tests/support/test_domain.h"

namespace neurodmc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using std::chrono::seconds;

std::size_t ParticipantsOn(int domain) {
  return fdds::DomainParticipantFactory::get_instance()
      ->lookup_participants(static_cast<fdds::DomainId_t>(domain))
      .size();
}

// The message of the std::runtime_error that @p make throws ("" if it throws none).
template <class Fn>
std::string ErrorOf(Fn&& make) {
  try {
    make();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

TEST(Participant, RefusesADomainIdOutOfRange) {
  const std::string error = ErrorOf([] { Participant p(300); });
  EXPECT_NE(error.find("300"), std::string::npos) << error;
  EXPECT_NE(error.find("0..232"), std::string::npos) << error;
  EXPECT_NE(ErrorOf([] { Participant p(-1); }).find("-1"), std::string::npos);
  EXPECT_EQ(ParticipantsOn(300), 0u);
}

TEST(Participant, AcceptsTheLargestDomainId) {
  Participant p(kMaxDomainId);
  EXPECT_EQ(p.domain_id(), kMaxDomainId);
}

TEST(Participant, RefusesAnUnknownProfile) {
  ParticipantOptions options;
  options.profile = "no_such_profile";
  const std::string error =
      ErrorOf([&] { Participant p(neurodmc::testing::TestDomain(), options); });
  EXPECT_NE(error.find("no_such_profile"), std::string::npos) << error;
  EXPECT_NE(error.find("neurodmc_qos.xml"), std::string::npos) << error;
  EXPECT_EQ(ParticipantsOn(neurodmc::testing::TestDomain()), 0u);
}

TEST(Participant, RefusesAMissingQosFile) {
  ParticipantOptions options;
  options.qos_file = "/nonexistent/neurodmc_qos.xml";
  const std::string error =
      ErrorOf([&] { Participant p(neurodmc::testing::TestDomain(), options); });
  EXPECT_NE(error.find("/nonexistent/neurodmc_qos.xml"), std::string::npos) << error;
}

// Fast DDS keeps the first definition of each profile, so a second file could not take
// effect: the Participant says so instead of running on the first file's profiles.
TEST(Participant, RefusesToSwitchToAnotherQosFile) {
  Participant first(neurodmc::testing::TestDomain());  // the build-tree copy, found by default
  ParticipantOptions options;
  options.qos_file = std::string(NEURODMC_SOURCE_DIR) + "/idl/neurodmc_qos.xml";
  const std::string error =
      ErrorOf([&] { Participant second(neurodmc::testing::TestDomain(), options); });
  EXPECT_NE(error.find(options.qos_file), std::string::npos) << error;
  EXPECT_NE(error.find("already uses"), std::string::npos) << error;
  // The same file under another spelling is the same file.
  options.qos_file = std::string(NEURODMC_BINARY_DIR) + "/tests/../idl/neurodmc_qos.xml";
  Participant same(neurodmc::testing::TestDomain(), options);
}

TEST(Participant, CreatesFromTheProfileWithTheGivenName) {
  ParticipantOptions options;
  options.name = "neurodmc-test";
  Participant p(neurodmc::testing::TestDomain(), options);
  ASSERT_NE(p.native(), nullptr);
  EXPECT_EQ(p.native()->get_qos().name().to_string(), "neurodmc-test");
  EXPECT_NE(p.qos_file().find("neurodmc_qos.xml"), std::string::npos);
  ParticipantOptions udp;
  udp.profile = kParticipantUdpProfile;
  Participant q(neurodmc::testing::TestDomain(), udp);
  EXPECT_FALSE(q.native()->get_qos().transport().use_builtin_transports);
}

TEST(Participant, DeletesEveryEntityOnDestruction) {
  const int domain = neurodmc::testing::TestDomain();
  {
    Participant p(domain);
    TypedWriter<Measurement> writer(p);
    TypedReader<Measurement> reader(p);
    TypedReader<SetPoint> set_points(p);
    EXPECT_EQ(ParticipantsOn(domain), 1u);
  }
  EXPECT_EQ(ParticipantsOn(domain), 0u);
}

// Readers and writers share ownership of the entities, so destroying the Participant
// first is safe: the entities go when the last of them goes.
TEST(Participant, EndpointsKeepTheEntitiesAliveInAnyDestructionOrder) {
  const int domain = neurodmc::testing::TestDomain();
  const std::string loop = neurodmc::testing::TestLoopId("order");
  auto p = std::make_unique<Participant>(domain);
  auto writer = std::make_unique<TypedWriter<Measurement>>(*p);
  p.reset();
  EXPECT_EQ(ParticipantsOn(domain), 1u);

  Participant other(domain);
  testing::Inbox<Measurement> inbox;
  ReaderOptions<Measurement> options;
  options.on_sample = [&](const Measurement& m, const fdds::SampleInfo&) {
    if (m.loop_id() == loop) inbox.Push(m);
  };
  TypedReader<Measurement> reader(other, options);
  ASSERT_TRUE(writer->WaitForMatch(seconds(10)));
  ASSERT_TRUE(writer->Write(testing::MakeMeasurement(loop, 1)));
  ASSERT_TRUE(inbox.WaitFor(1, std::chrono::seconds(10)));
  writer.reset();
  EXPECT_EQ(ParticipantsOn(domain), 1u);  // only `other`
}

// enable_later: the endpoints exist but take no part in discovery until Enable(), which
// brings every one of them up at once (how the controller avoids creating readers while
// Fast DDS pairs a plant's writers).
TEST(Participant, MadeToEnableLaterShowsNothingUntilEnabledThenEverything) {
  const int domain = neurodmc::testing::TestDomain();
  const std::string loop = neurodmc::testing::TestLoopId("later");
  ParticipantOptions later;
  later.enable_later = true;
  Participant quiet(domain, later);
  testing::Inbox<Measurement> inbox;
  ReaderOptions<Measurement> options;
  options.on_sample = [&](const Measurement& m, const fdds::SampleInfo&) {
    if (m.loop_id() == loop) inbox.Push(m);
  };
  TypedReader<Measurement> reader(quiet, options);
  TypedWriter<SetPoint> set_points(quiet);
  EXPECT_FALSE(quiet.native()->is_enabled());
  EXPECT_FALSE(quiet.core()->subscriber()->is_enabled());
  EXPECT_FALSE(quiet.core()->publisher()->is_enabled());

  // The factory's setting was switched for that one creation only.
  Participant peer(domain);
  EXPECT_TRUE(peer.native()->is_enabled());
  TypedWriter<Measurement> writer(peer);
  TypedReader<SetPoint> set_point_reader(peer);

  quiet.Enable();
  EXPECT_TRUE(quiet.native()->is_enabled());
  EXPECT_TRUE(quiet.core()->subscriber()->is_enabled());
  EXPECT_TRUE(quiet.core()->publisher()->is_enabled());
  // Both endpoints made before Enable() now match the peer's, and data flows.
  ASSERT_TRUE(writer.WaitForMatch(seconds(10)));
  ASSERT_TRUE(set_point_reader.WaitForMatch(seconds(10)));
  ASSERT_TRUE(writer.Write(testing::MakeMeasurement(loop, 1)));
  ASSERT_TRUE(inbox.WaitFor(1, seconds(10)));
  EXPECT_EQ(inbox.items().front(), testing::MakeMeasurement(loop, 1));
  quiet.Enable();  // again: nothing happens
  EXPECT_TRUE(quiet.native()->is_enabled());
}

TEST(Participant, AFailedEndpointLeavesNothingBehind) {
  Participant p(neurodmc::testing::TestDomain());
  const std::string error =
      ErrorOf([&] { TypedWriter<Measurement> w(p, kMeasurementTopic, "no_such_writer_profile"); });
  EXPECT_NE(error.find("no_such_writer_profile"), std::string::npos) << error;
  EXPECT_NE(ErrorOf([&] {
              TypedReader<Measurement> r(p, kMeasurementTopic, "no_such_reader_profile");
            }).find("no_such_reader_profile"),
            std::string::npos);
  EXPECT_EQ(p.native()->lookup_topicdescription(kMeasurementTopic), nullptr);
}

// Fast DDS itself refuses the writer (inconsistent QoS: a liveliness announcement period
// longer than the lease); the topic made for it is deleted again.
TEST(Participant, AWriterThatFastDdsRefusesLeavesNoTopic) {
  char name[] = "/tmp/neurodmc_bad_qos_XXXXXX";
  const int fd = mkstemp(name);
  ASSERT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="neurodmc_test_inconsistent_writer">
    <qos>
      <liveliness>
        <kind>AUTOMATIC</kind>
        <lease_duration><sec>1</sec></lease_duration>
        <announcement_period><sec>2</sec></announcement_period>
      </liveliness>
    </qos>
  </data_writer>
</profiles></dds>)";
  LoadQosProfiles(name);
  std::remove(name);
  Participant p(neurodmc::testing::TestDomain());
  const std::string error = ErrorOf([&] {
    TypedWriter<Measurement> w(p, kMeasurementTopic, "neurodmc_test_inconsistent_writer");
  });
  EXPECT_NE(error.find("could not create a writer"), std::string::npos) << error;
  EXPECT_EQ(p.native()->lookup_topicdescription(kMeasurementTopic), nullptr);
}

TEST(Participant, RefusesATopicWithAnotherType) {
  Participant p(neurodmc::testing::TestDomain());
  TypedWriter<Measurement> writer(p, "neurodmc/test_shared", kControlPathWriterProfile);
  const std::string error =
      ErrorOf([&] { TypedReader<SetPoint> r(p, "neurodmc/test_shared", kSetPointReaderProfile); });
  EXPECT_NE(error.find("neurodmc::Measurement"), std::string::npos) << error;
  EXPECT_NE(error.find("neurodmc::SetPoint"), std::string::npos) << error;
}

}  // namespace
}  // namespace neurodmc::dds
