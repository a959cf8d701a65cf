// Two hosts on one machine (network namespaces joined by a veth pair), the plant on one and
// the controller on the other, over UDPv4 only: first with multicast discovery, then through
// a Discovery Server where multicast cannot cross. Skipped, with the reason, only where the
// machine forbids namespaces.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include "tests/network/discovery_server.h"
#include "tests/network/lockstep_loop.h"
#include "tests/network/network_namespace_pair.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;
using Multicast = NetworkNamespacePair::Multicast;

constexpr int kCycles = 3;

// Where each process of the loop runs: the plant and the monitor on host a, the controller
// on host b. So measurements cross the cable one way, controls and statuses the other.
const NamespaceHost& HostOf(const NetworkNamespacePair& hosts, const std::string& process) {
  return process == "neurodmc-controller" ? hosts.b() : hosts.a();
}

LoopPlacement Across(const NetworkNamespacePair& hosts, std::vector<std::string> transport) {
  LoopPlacement where;
  where.plant = hosts.In(hosts.a());
  where.monitor = hosts.In(hosts.a());
  where.controller = hosts.In(hosts.b());
  // --udp everywhere: the namespaces share /dev/shm, so the shared-memory transport could
  // carry the data past the network under test.
  where.transport = {"--udp"};
  where.transport.insert(where.transport.end(), transport.begin(), transport.end());
  return where;
}

// `ip netns exec` must exec, not fork: the PID that the test ends has to be the real
// program's, and it has to run in the namespace it was put in.
void ExpectIsProgramIn(process::ChildProcess& child, const std::string& program,
                       const NamespaceHost& host) {
  const std::string expected = std::filesystem::canonical(program).string();
  const std::string exe = "/proc/" + std::to_string(child.pid()) + "/exe";
  auto exe_is_program = [&] {
    std::error_code error;
    return std::filesystem::read_symlink(exe, error).string() == expected;
  };
  EXPECT_TRUE(WaitUntil([&] { return exe_is_program() || child.Finished(); }, 10s) &&
              exe_is_program())
      << "PID " << child.pid() << " is not " << expected;
  EXPECT_TRUE(NetworkNamespacePair::Runs(child.pid(), host))
      << program << " does not run in namespace " << host.name;
}

TEST(NetworkNamespaces, LoopOverUdpAcrossTwoHostsEqualsInProcess) {
  std::optional<NetworkNamespacePair> hosts;
  try {
    hosts.emplace(Multicast::kRouted);
  } catch (const NamespacesForbidden& e) {
    GTEST_SKIP() << e.what();
  }
  const std::string folder = TestFolder("netns_udp");
  const LoopResult run =
      RunLockstepLoop(folder, TestDomain(), TestLoopId("netns-udp"), kCycles, Across(*hosts, {}),
                      30s, [&](const std::string& name, process::ChildProcess& child) {
                        ExpectIsProgramIn(child, Binary(name), HostOf(*hosts, name));
                      });
  ExpectEqualsInProcess(run, folder, kCycles);
}

TEST(NetworkNamespaces, DiscoveryServerConnectsHostsThatMulticastCannot) {
  std::optional<NetworkNamespacePair> hosts;
  try {
    hosts.emplace(Multicast::kUnrouted);
  } catch (const NamespacesForbidden& e) {
    GTEST_SKIP() << e.what();
  }
  const std::string folder = TestFolder("netns_ds");
  const LoopCommand command(TestDomain(), TestLoopId("netns-ds-control"));

  // Control: with multicast discovery alone, the plant finds no controller across the cable.
  {
    process::ChildProcess controller(
        Placed(hosts->In(hosts->b()), command("neurodmc-controller", {"--udp"})),
        folder + "/control-controller.log");
    process::ChildProcess plant(
        Placed(hosts->In(hosts->a()), command("neurodmc-plant", {"--udp", "--lockstep", "--cycles",
                                                                 "1", "--discovery-timeout", "4"})),
        folder + "/control-plant.log");
    EXPECT_EQ(plant.Wait(30s).value_or(-1), 3)
        << "multicast discovery crossed the namespaces: the test below would prove nothing\n"
        << ReadFile(folder + "/control-plant.log");
    EXPECT_TRUE(FileContains(folder + "/control-plant.log", "no controller found"));
    controller.Stop();
  }

  // The server listens on host a's address only; host b reaches it through the cable.
  DiscoveryServer server(hosts->a().address, DiscoveryServerTestPort(), folder + "/server.log",
                         hosts->In(hosts->a()));
  ASSERT_TRUE(server.WaitUntilRunning(10000ms)) << server.Log();
  ExpectIsProgramIn(server.process(), DiscoveryServerBinary(), hosts->a());
  const LoopResult run =
      RunLockstepLoop(folder, TestDomain(), TestLoopId("netns-ds"), kCycles,
                      Across(*hosts, {"--discovery-server", server.locator()}), 30s,
                      [&](const std::string& name, process::ChildProcess& child) {
                        ExpectIsProgramIn(child, Binary(name), HostOf(*hosts, name));
                      });
  ExpectEqualsInProcess(run, folder, kCycles);
  EXPECT_EQ(server.process().Stop(), kServerEndedBySigterm) << server.Log();
}

}  // namespace
}  // namespace neurodmc::testing
