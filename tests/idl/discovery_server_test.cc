// Participant as a client of a Fast DDS Discovery Server (--discovery-server ADDRESS:PORT):
// malformed addresses refused, and two clients that meet only once the server runs.
#include "tests/network/discovery_server.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "idl/participant.h"
#include "idl/qos.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "tests/idl/test_support.h"
#include "tests/support/test_domain.h"

namespace neurodmc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using std::chrono::seconds;
using testing::Inbox;

// Generous: discovery on a loaded 2-core machine can take a while; a pass is fast.
constexpr seconds kMatchTimeout{15};

// UDPv4 only: what is tested is discovery, and Fast DDS 2.9 can crash deleting one of
// several shared-memory participants of a process (SharedMemTransport::delete_input_channel,
// seen once in CI; eProsima/Fast-DDS#3759 hardened that path after 2.9).
ParticipantOptions UdpOnly() {
  ParticipantOptions options;
  options.profile = kParticipantUdpProfile;
  return options;
}

ParticipantOptions ClientOf(const std::string& server) {
  ParticipantOptions options = UdpOnly();
  options.discovery_server = server;
  return options;
}

std::string ErrorOf(const std::string& server) {
  try {
    Participant p(neurodmc::testing::TestDomain(), ClientOf(server));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

TEST(DiscoveryServer, RefusesMalformedAddresses) {
  const std::vector<std::string> malformed{
      "127.0.0.1",          "127.0.0.1:",      ":11811",
      "localhost:11811",    "127.0.0.1:0",     "127.0.0.1:65536",
      "127.0.0.1:99999999", "127.0.0.1:12a",   "127.0.0.1:-5",
      "300.1.2.3:11811",    "10.0.0:11811",    "[::1]:11811",
      "127.0.0.1:11811:1",  " 127.0.0.1:11811"};
  for (const std::string& address : malformed) {
    const std::string error = ErrorOf(address);
    EXPECT_NE(error.find("malformed discovery server address '" + address + "'"), std::string::npos)
        << "for '" << address << "': " << error;
    EXPECT_NE(error.find("IPV4ADDRESS:PORT"), std::string::npos) << error;
  }
  // Refused before Fast DDS is asked for anything: no participant is left behind.
  EXPECT_TRUE(
      fdds::DomainParticipantFactory::get_instance()
          ->lookup_participants(static_cast<fdds::DomainId_t>(neurodmc::testing::TestDomain()))
          .empty());
}

TEST(DiscoveryServer, AcceptsTheLimitsOfAWellFormedAddress) {
  // A client needs no running server to be created; it keeps calling the server.
  for (const char* address : {"127.0.0.1:1", "10.255.0.254:65535", "0.0.0.0:11811"}) {
    EXPECT_EQ(ErrorOf(address), "") << address;
  }
}

// The proof that a client discovers through the server and through nothing else: two
// SIMPLE participants meet here (so multicast discovery works on this machine), two clients
// of a port where no server listens do not, and the same two clients meet, and deliver, as
// soon as a server runs on that port.
TEST(DiscoveryServer, ClientsMeetOnlyThroughTheServer) {
  const std::string loop = neurodmc::testing::TestLoopId("discovery-server");
  {
    Participant writer_side(neurodmc::testing::TestDomain(), UdpOnly());
    Participant reader_side(neurodmc::testing::TestDomain(), UdpOnly());
    TypedWriter<neurodmc::Measurement> writer(writer_side);
    TypedReader<neurodmc::Measurement> reader(reader_side);
    ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout))
        << "SIMPLE discovery does not work on this machine: the rest would prove nothing";
  }

  const int port = neurodmc::testing::DiscoveryServerTestPort();
  const std::string locator = "127.0.0.1:" + std::to_string(port);
  Participant writer_side(neurodmc::testing::TestDomain(), ClientOf(locator));
  Participant reader_side(neurodmc::testing::TestDomain(), ClientOf(locator));
  TypedWriter<neurodmc::Measurement> writer(writer_side);
  Inbox<neurodmc::Measurement> inbox;
  ReaderOptions<neurodmc::Measurement> on_sample;
  on_sample.on_sample = [&](const neurodmc::Measurement& m, const fdds::SampleInfo&) {
    if (m.loop_id() == loop) inbox.Push(m);
  };
  TypedReader<neurodmc::Measurement> reader(reader_side, std::move(on_sample));
  // Bounded by design: SIMPLE participants met well within this above.
  EXPECT_FALSE(writer.WaitForMatch(seconds(3)))
      << "two clients met with no server: they did not discover through it alone";
  EXPECT_EQ(reader.matched_writers(), 0);

  neurodmc::testing::DiscoveryServer server(
      "127.0.0.1", port,
      ::testing::TempDir() + "discovery-server-" + std::to_string(getpid()) + ".log");
  ASSERT_TRUE(server.WaitUntilRunning(std::chrono::milliseconds(10000))) << server.Log();
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout)) << "the clients did not meet through the server";
  ASSERT_TRUE(reader.WaitForMatch(kMatchTimeout));
  const neurodmc::Measurement sent = testing::MakeMeasurement(loop, 7);
  ASSERT_TRUE(writer.Write(sent));
  ASSERT_TRUE(inbox.WaitFor(1, std::chrono::milliseconds(10000)));
  const neurodmc::Measurement received = inbox.items().front();
  EXPECT_EQ(received.sequence_number(), 7u);
  ASSERT_EQ(received.values().size(), sent.values().size());
  for (std::size_t i = 0; i < sent.values().size(); ++i) {
    EXPECT_EQ(std::memcmp(&received.values()[i], &sent.values()[i], sizeof(double)), 0) << i;
  }
  EXPECT_EQ(server.process().Stop(), neurodmc::testing::kServerEndedBySigterm) << server.Log();
}

}  // namespace
}  // namespace neurodmc::dds
