#include "tests/support/malloc_counter.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace neurodmc::testing {
namespace {

// The guard other tests rely on must see both operator new and Eigen's allocations.
TEST(MallocCounterTest, SeesNewAndEigenAllocations) {
  if (!MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  {
    MallocCounter counter;
    auto boxed = std::make_unique<std::vector<int>>(100);
    EXPECT_GE(counter.count(), 2u);
  }
  {
    MallocCounter counter;
    Eigen::VectorXd v(1000);
    v.setZero();
    EXPECT_GE(counter.count(), 1u);
  }
  MallocCounter counter;
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::testing
