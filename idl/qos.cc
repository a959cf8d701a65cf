#include "idl/qos.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <mutex>
#include <set>
#include <stdexcept>
#include <vector>

namespace neurodmc::dds {
namespace {

bool IsFile(const std::string& path) { return access(path.c_str(), R_OK) == 0; }

// The folder of the running binary, or "" if /proc is not there.
std::string ExecutableDir() {
  std::vector<char> buffer(4096);
  const ssize_t n = readlink("/proc/self/exe", buffer.data(), buffer.size() - 1);
  if (n <= 0) return {};
  std::string path(buffer.data(), static_cast<std::size_t>(n));
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

}  // namespace

std::string FindQosProfileFile(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    if (!IsFile(explicit_path)) {
      throw std::runtime_error("QoS profile file '" + explicit_path +
                               "' does not exist or is "
                               "not readable");
    }
    return explicit_path;
  }
  if (const char* env = std::getenv(kQosFileEnvVar); env != nullptr && *env != '\0') {
    if (!IsFile(env)) {
      throw std::runtime_error(std::string("QoS profile file '") + env + "' (from $" +
                               kQosFileEnvVar + ") does not exist or is not readable");
    }
    return env;
  }
  std::vector<std::string> candidates;
  if (const std::string dir = ExecutableDir(); !dir.empty()) {
    candidates.push_back(dir + "/" + kQosFileName);
    candidates.push_back(dir + "/../idl/" + kQosFileName);
  }
  candidates.push_back(NEURODMC_QOS_BUILD_FILE);
  candidates.push_back(NEURODMC_QOS_SOURCE_FILE);
  std::string tried;
  for (const auto& candidate : candidates) {
    if (IsFile(candidate)) return candidate;
    tried += "\n  " + candidate;
  }
  throw std::runtime_error(std::string("no QoS profile file found: pass one, or set $") +
                           kQosFileEnvVar + "; tried:" + tried);
}

void LoadQosProfiles(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;  // canonical paths
  char buffer[PATH_MAX];
  const std::string canonical = realpath(path.c_str(), buffer) != nullptr ? buffer : path;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(canonical) != 0) return;
  if (eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(
          path) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS could not load the QoS profile file '" + path +
                             "' (see the Fast DDS log above)");
  }
  loaded.insert(canonical);
}

}  // namespace neurodmc::dds
