// One controller per loop, with the real processes: a second controller started on a running
// loop stops driving it and exits with code 4, saying why; one started with --standby stays
// beside the first and answers nothing; the first drives the run to its end.
#include <gtest/gtest.h>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

TEST(TwoControllersTest, ASecondControllerRefusesTheLoopAndAStandbyStaysBeside) {
  const std::string folder = TestFolder("two_controllers");
  const LoopCommand argv(TestDomain(), TestLoopId("two"));
  process::ChildProcess first(argv("neurodmc-controller", {}), folder + "/first.log");
  // Real time, 5 ms a sample, 10 cycles: about 15 s.
  process::ChildProcess plant(argv("neurodmc-plant", {"--time-scale", "36000", "--cycles", "10"}),
                              folder + "/plant.log");
  ASSERT_TRUE(WaitUntil([&] { return FileContains(folder + "/plant.log", "sample 300/"); }, 60s))
      << ReadFile(folder + "/plant.log");

  process::ChildProcess second(argv("neurodmc-controller", {}), folder + "/second.log");
  const auto second_code = second.Wait(30s);
  ASSERT_TRUE(second_code.has_value()) << "the second controller kept running\n"
                                       << ReadFile(folder + "/second.log");
  EXPECT_EQ(*second_code, 4) << ReadFile(folder + "/second.log");
  EXPECT_TRUE(FileContains(folder + "/second.log", "is driven by another controller"))
      << ReadFile(folder + "/second.log");

  process::ChildProcess standby(argv("neurodmc-controller", {"--standby"}),
                                folder + "/standby.log");
  EXPECT_TRUE(
      WaitUntil([&] { return FileContains(folder + "/standby.log", "standby beside"); }, 30s))
      << ReadFile(folder + "/standby.log");

  const auto plant_code = plant.Wait(120s);
  ASSERT_TRUE(plant_code.has_value()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(*plant_code, 0) << ReadFile(folder + "/plant.log");
  EXPECT_FALSE(standby.Finished()) << "a standby stays: " << ReadFile(folder + "/standby.log");
  EXPECT_EQ(standby.Stop(), 0) << ReadFile(folder + "/standby.log");
  EXPECT_EQ(first.Stop(), 0) << ReadFile(folder + "/first.log");
  // The refused one listened first (--listen), so it should have sent nothing; if discovery
  // was slower than that, the plant reported its controls (not asserted: timing).
  std::cout << "the plant saw a second controller: "
            << (FileContains(folder + "/plant.log", "a second controller") ? "yes" : "no") << "\n";
}

}  // namespace
}  // namespace neurodmc::testing
