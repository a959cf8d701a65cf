// FreshParticipantId: an id whose shared-memory ports nobody holds or left behind.
#include "idl/participant_id.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "idl/participant.h"
#include "tests/support/test_domain.h"

namespace neurodmc::dds {
namespace {

// RTPS 2.2 §9.6.1.1, default port parameters: PB 7400, DG 250, PG 2, d1 10, d3 11.
int MetatrafficPort(int domain, int id) { return 7400 + 250 * domain + 10 + 2 * id; }
int UserPort(int domain, int id) { return 7400 + 250 * domain + 11 + 2 * id; }

std::string EmptyFolder(const std::string& name) {
  const std::string folder = ::testing::TempDir() + neurodmc::testing::TestLoopId("shm-" + name);
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

void LeavePortFile(const std::string& folder, int port) {
  std::ofstream(folder + "/fastrtps_port" + std::to_string(port)) << "";
}

TEST(FreshParticipantIdTest, StartsFromTheGivenPointAndSkipsIdsWhosePortsAreLeft) {
  const std::string shm = EmptyFolder("skip");
  const int domain = 7;
  EXPECT_EQ(FreshParticipantId(domain, shm, 1234), 1234 % 120);
  const int first = 1234 % 120;
  LeavePortFile(shm, MetatrafficPort(domain, first));  // either port is enough to skip it
  LeavePortFile(shm, UserPort(domain, first + 1));
  EXPECT_EQ(FreshParticipantId(domain, shm, 1234), first + 2);
  // Another domain's files are not this one's.
  EXPECT_EQ(FreshParticipantId(domain + 1, shm, 1234), first);
}

TEST(FreshParticipantIdTest, WrapsAroundAndGivesUpOnlyWhenEveryIdIsTaken) {
  const std::string shm = EmptyFolder("full");
  const int domain = 3;
  for (int id = 0; id < 119; ++id) LeavePortFile(shm, MetatrafficPort(domain, id));
  EXPECT_EQ(FreshParticipantId(domain, shm, 50), 119);
  LeavePortFile(shm, UserPort(domain, 119));
  EXPECT_EQ(FreshParticipantId(domain, shm, 50), -1) << "Fast DDS's own choice, then";
}

TEST(FreshParticipantIdTest, IdsStayInsideTheDomainsPortsAndBelow65536) {
  const std::string shm = EmptyFolder("range");
  for (const int domain : {0, 100, 230, 232}) {
    for (long start = 0; start < 400; start += 13) {
      const int id = FreshParticipantId(domain, shm, start);
      ASSERT_GE(id, 0);
      EXPECT_LE(UserPort(domain, id), 65535) << "domain " << domain << " id " << id;
      EXPECT_LT(UserPort(domain, id), 7400 + 250 * (domain + 1)) << "the next domain's ports";
    }
  }
  EXPECT_EQ(FreshParticipantId(0, shm, -1), -1);
}

TEST(FreshParticipantIdTest, TwoParticipantsOfOneProcessGetDifferentIds) {
  const std::string shm = EmptyFolder("twice");
  EXPECT_NE(FreshParticipantId(5, shm), FreshParticipantId(5, shm));
}

// The port files of @p domain in /dev/shm.
std::set<int> PortFilesOf(int domain) {
  std::set<int> ports;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "fastrtps_port";
    if (name.rfind(prefix, 0) != 0 || name.find('_', prefix.size()) != std::string::npos) continue;
    const int port = std::atoi(name.c_str() + prefix.size());
    if (port >= 7400 + 250 * domain && port < 7400 + 250 * (domain + 1)) ports.insert(port);
  }
  return ports;
}

// The truth about the file names is Fast DDS itself: a new participant on the default
// transports adds exactly the two port files the rule looks for, of one id, and not those
// of an id whose files were there before (live or left by a killed process).
TEST(FreshParticipantIdTest, ANewParticipantAddsThePortFilesTheRuleLooksFor) {
  if (!std::filesystem::is_directory("/dev/shm")) GTEST_SKIP() << "no /dev/shm";
  const int domain = neurodmc::testing::TestDomain(17);  // this process's alone
  const std::set<int> before = PortFilesOf(domain);
  Participant participant(domain);  // enabled: its transports are open
  std::set<int> added;
  for (const int port : PortFilesOf(domain)) {
    if (!before.count(port)) added.insert(port);
  }
  ASSERT_EQ(added.size(), 2u) << "port files added: " << added.size();
  const int id = (*added.begin() - MetatrafficPort(domain, 0)) / 2;
  EXPECT_EQ(added, (std::set<int>{MetatrafficPort(domain, id), UserPort(domain, id)}));
  EXPECT_FALSE(before.count(MetatrafficPort(domain, id)) || before.count(UserPort(domain, id)));
}

}  // namespace
}  // namespace neurodmc::dds
