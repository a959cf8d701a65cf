#include "tools/bench/udp_qos_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "idl/qos.h"

namespace neurodmc::bench {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Profile(const std::string& name) { return "profile_name=\"" + name + "\""; }

TEST(UdpQosFileTest, TheUdpProfileBecomesTheDefaultParticipantAndTheFileGoesAway) {
  const std::string path = ::testing::TempDir() + "udp-qos-" + std::to_string(getpid()) + ".xml";
  {
    const UdpQosFile file(dds::FindQosProfileFile(), path);
    EXPECT_EQ(file.path(), path);
    const std::string xml = ReadFile(path);
    EXPECT_NE(xml.find(Profile(dds::kParticipantProfile)), std::string::npos);
    EXPECT_EQ(xml.find(Profile(dds::kParticipantUdpProfile)), std::string::npos);
    EXPECT_NE(xml.find(Profile("neurodmc_participant_shm_unused")), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(UdpQosFileTest, AFileWithoutTheProfilesIsRefused) {
  const std::string dir = ::testing::TempDir();
  const std::string bare = dir + "bare-qos-" + std::to_string(getpid()) + ".xml";
  std::ofstream(bare) << "<profiles/>\n";
  EXPECT_THROW(UdpQosFile(bare, bare + ".out"), std::runtime_error);
  EXPECT_THROW(UdpQosFile(dir + "missing.xml", bare + ".out"), std::runtime_error);
  std::filesystem::remove(bare);
}

}  // namespace
}  // namespace neurodmc::bench
