#pragma once

// A DDS domain and a loop id of its own for each test process. ctest runs every test in a
// process of its own; tests that run at the same time must not share a domain, or one
// test's readers count as another's (a plant waiting for two readers would start on a
// stranger's). So a test claims its domains: an exclusive flock on a file per domain, held
// until the test process ends (its children inherit it, so a domain is not handed out again
// while any process of the test may still be on it).

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace neurodmc::testing {

// How many domains the tests use: 1..99. Domain 0 is left to processes started by hand, and
// above 99 the standard RTPS ports (7400 + 250 · domain + …) reach the kernel's ephemeral
// ports (32768 and up), which any socket of the machine may hold.
inline constexpr int kTestDomainCount = 99;

// The claim file of @p domain; the folder is TMPDIR's (default /tmp), shared by every test.
inline std::string TestDomainLockPath(int domain) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/neurodmc-test-domain-" +
         std::to_string(domain) + ".lock";
}

// Takes @p domain if no other process holds it; the descriptor stays open (the claim) for
// the life of the process.
inline bool ClaimTestDomain(int domain) {
  const int fd = ::open(TestDomainLockPath(domain).c_str(), O_CREAT | O_RDWR, 0666);
  if (fd < 0) return false;
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return true;
  ::close(fd);
  return false;
}

// The domain of @p offset (0 ≤ offset < kTestDomainCount) for this process: the first free
// one from (PID + offset), the same on every call, and different for each offset, so the
// loops one test runs at the same time get different domains.
inline int TestDomain(int offset = 0) {
  static std::mutex mutex;
  static std::map<int, int> claimed;  // offset → domain
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = claimed.find(offset); it != claimed.end()) return it->second;
  for (int step = 0; step < kTestDomainCount; ++step) {
    const long start = static_cast<long>(getpid()) + offset + step;
    const int domain = 1 + static_cast<int>(start % kTestDomainCount);
    bool mine = false;
    for (const auto& [other_offset, other] : claimed) mine = mine || other == domain;
    if (!mine && ClaimTestDomain(domain)) return claimed[offset] = domain;
  }
  throw std::runtime_error("all " + std::to_string(kTestDomainCount) +
                           " test DDS domains are taken by other test processes");
}

// A loop id that no other test process uses: filters out the samples of anything else that
// still reaches the domain (a process started by hand, say).
inline std::string TestLoopId(const std::string& name) {
  return name + "-" + std::to_string(getpid());
}

}  // namespace neurodmc::testing
