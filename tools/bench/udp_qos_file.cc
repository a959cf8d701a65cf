#include "tools/bench/udp_qos_file.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "idl/qos.h"

namespace neurodmc::bench {

UdpQosFile::UdpQosFile(const std::string& shipped, std::string path) : path_(std::move(path)) {
  std::ifstream in(shipped);
  if (!in) throw std::runtime_error("cannot read the QoS file " + shipped);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto rename = [&](const std::string& from, const std::string& to) {
    const std::size_t at = xml.find(from);
    if (at == std::string::npos) throw std::runtime_error("the QoS file lacks " + from);
    xml.replace(at, from.size(), to);
  };
  const auto profile = [](const std::string& name) { return "profile_name=\"" + name + "\""; };
  rename(profile(dds::kParticipantProfile), profile("neurodmc_participant_shm_unused"));
  rename(profile(dds::kParticipantUdpProfile), profile(dds::kParticipantProfile));
  std::ofstream out(path_);
  out << xml;
  if (!out) throw std::runtime_error("cannot write " + path_);
}

UdpQosFile::~UdpQosFile() { std::remove(path_.c_str()); }

}  // namespace neurodmc::bench
