// The loop on this host discovering through a Fast DDS Discovery Server on 127.0.0.1
// instead of multicast, with the default transports. (That a client meets its peers only
// through the server is proved in tests/idl/discovery_server_test.cc; across hosts with no
// multicast at all, in namespaces_test.cc.)
#include <gtest/gtest.h>

#include "tests/network/discovery_server.h"
#include "tests/network/lockstep_loop.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

TEST(DiscoveryServerLoop, LoopThroughAServerOnThisHostEqualsInProcess) {
  const int cycles = 3;
  const std::string folder = TestFolder("discovery_server_loop");
  DiscoveryServer server("127.0.0.1", DiscoveryServerTestPort(1), folder + "/server.log");
  ASSERT_TRUE(server.WaitUntilRunning(10000ms)) << server.Log();
  LoopPlacement here;
  here.transport = {"--discovery-server", server.locator()};
  const LoopResult run = RunLockstepLoop(folder, TestDomain(), TestLoopId("ds-loop"), cycles, here);
  ExpectEqualsInProcess(run, folder, cycles);
  EXPECT_EQ(server.process().Stop(), kServerEndedBySigterm) << server.Log();
}

}  // namespace
}  // namespace neurodmc::testing
