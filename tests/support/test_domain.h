#pragma once

// A DDS domain and a loop id of its own for each test process. ctest runs every test in a
// process of its own, so the PID tells them apart.

#include <unistd.h>

#include <string>

namespace neurodmc::testing {

// How many domains the tests use: 1..99. Domain 0 is left to processes started by hand, and
// above 99 the standard RTPS ports (7400 + 250 · domain + …) reach the kernel's ephemeral
// ports (32768 and up), which any socket of the machine may hold.
inline constexpr int kTestDomainCount = 99;

// The PID picks the domain; @p offset (0 ≤ offset < kTestDomainCount) steps from it, so the
// loops one test runs at the same time get different domains.
inline int TestDomain(int offset = 0) {
  const long step = static_cast<long>(getpid()) + offset;
  return 1 + static_cast<int>(((step % kTestDomainCount) + kTestDomainCount) % kTestDomainCount);
}

// A loop id that no other test process uses: filters out the samples of a test that happens
// to share the domain.
inline std::string TestLoopId(const std::string& name) {
  return name + "-" + std::to_string(getpid());
}

}  // namespace neurodmc::testing
