#include "tests/support/test_domain.h"

#include <gtest/gtest.h>

#include <set>

namespace neurodmc::testing {
namespace {

TEST(TestDomainTest, StaysInItsRangeAndEachOffsetGetsItsOwnDomain) {
  std::set<int> domains;
  for (int offset = 0; offset < kTestDomainCount; ++offset) {
    const int domain = TestDomain(offset);
    EXPECT_GE(domain, 1) << "offset " << offset;
    EXPECT_LE(domain, kTestDomainCount) << "offset " << offset;
    domains.insert(domain);
  }
  EXPECT_EQ(domains.size(), static_cast<std::size_t>(kTestDomainCount));
  EXPECT_EQ(TestDomain(), TestDomain(0));
  EXPECT_EQ(TestDomain(), 1 + static_cast<int>(getpid() % kTestDomainCount));
}

TEST(TestDomainTest, LoopIdsCarryTheNameAndThePid) {
  EXPECT_EQ(TestLoopId("a"), "a-" + std::to_string(getpid()));
  EXPECT_NE(TestLoopId("a"), TestLoopId("b"));
}

}  // namespace
}  // namespace neurodmc::testing
