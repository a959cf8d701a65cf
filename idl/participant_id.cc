#include "idl/participant_id.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>

namespace neurodmc::dds {

namespace {

// The RTPS default port mapping (Fast DDS's defaults; our profiles do not change them).
constexpr int kPortBase = 7400;
constexpr int kDomainGain = 250;
constexpr int kParticipantGain = 2;
constexpr int kMetatrafficUnicastOffset = 10;
constexpr int kUserUnicastOffset = 11;
constexpr int kHighestPort = 65535;

int UnicastPort(int domain_id, int participant_id, int offset) {
  return kPortBase + kDomainGain * domain_id + offset + kParticipantGain * participant_id;
}

// How many ids the domain has: their ports stay inside its band of 250 and below 65536.
int IdsOf(int domain_id) {
  const int in_band = (kDomainGain - 1 - kUserUnicastOffset) / kParticipantGain + 1;
  const int below_top =
      (kHighestPort - UnicastPort(domain_id, 0, kUserUnicastOffset)) / kParticipantGain + 1;
  return std::max(0, std::min(in_band, below_top));
}

bool PortFileExists(const std::string& shm_dir, int port) {
  std::error_code ignored;
  return std::filesystem::exists(shm_dir + "/fastrtps_port" + std::to_string(port), ignored);
}

}  // namespace

int FreshParticipantId(int domain_id, const std::string& shm_dir, long start) {
  const int ids = IdsOf(domain_id);
  if (ids == 0 || start < 0) return -1;
  for (int tried = 0; tried < ids; ++tried) {
    const int id = static_cast<int>((start + tried) % ids);
    if (!PortFileExists(shm_dir, UnicastPort(domain_id, id, kMetatrafficUnicastOffset)) &&
        !PortFileExists(shm_dir, UnicastPort(domain_id, id, kUserUnicastOffset))) {
      return id;
    }
  }
  return -1;
}

int FreshParticipantId(int domain_id, const std::string& shm_dir) {
  // Two participants of one process start from different ids, and a second one created
  // before the first has opened its ports does not take the same.
  static std::atomic<long> created{0};
  return FreshParticipantId(domain_id, shm_dir, static_cast<long>(getpid()) + 7 * created++);
}

}  // namespace neurodmc::dds
