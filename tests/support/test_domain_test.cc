#include "tests/support/test_domain.h"

#include <gtest/gtest.h>
#include <sys/file.h>

#include <set>

namespace neurodmc::testing {
namespace {

TEST(TestDomainTest, StaysInItsRangeAndEachOffsetGetsItsOwnDomain) {
  std::set<int> domains;
  for (int offset = 0; offset < 5; ++offset) {
    const int domain = TestDomain(offset);
    EXPECT_GE(domain, 1) << "offset " << offset;
    EXPECT_LE(domain, kTestDomainCount) << "offset " << offset;
    EXPECT_EQ(TestDomain(offset), domain) << "offset " << offset;
    domains.insert(domain);
  }
  EXPECT_EQ(domains.size(), 5u);
  EXPECT_EQ(TestDomain(), TestDomain(0));
}

TEST(TestDomainTest, ADomainAnotherProcessHoldsIsSkipped) {
  // The domain offset 40 would start from, held as another process would hold it (a
  // second open file description conflicts with flock even within one process).
  const int wanted = 1 + static_cast<int>((static_cast<long>(getpid()) + 40) % kTestDomainCount);
  const int fd = ::open(TestDomainLockPath(wanted).c_str(), O_CREAT | O_RDWR, 0666);
  ASSERT_GE(fd, 0);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) GTEST_SKIP() << "domain " << wanted << " is in use";
  EXPECT_NE(TestDomain(40), wanted);
  EXPECT_FALSE(ClaimTestDomain(wanted));
  ::close(fd);
}

TEST(TestDomainTest, LoopIdsCarryTheNameAndThePid) {
  EXPECT_EQ(TestLoopId("a"), "a-" + std::to_string(getpid()));
  EXPECT_NE(TestLoopId("a"), TestLoopId("b"));
}

}  // namespace
}  // namespace neurodmc::testing
