#include "tools/bench/process_usage.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <vector>

namespace neurodmc::bench {
namespace {

// Burns this thread's CPU until its own clock says it has used `seconds`.
void Burn(double seconds) {
  const double start = CpuSeconds(getpid());
  volatile double x = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (CpuSeconds(getpid()) - start < seconds && std::chrono::steady_clock::now() < give_up) {
    for (int i = 0; i < 100000; ++i) x = x + 1.0;
  }
}

TEST(ProcessUsageTest, ThisProcessHasUsedCpuAndItGrows) {
  const ProcessUsage before = ReadProcessUsage(getpid());
  const double cpu_before = CpuSeconds(getpid());
  Burn(0.05);
  const ProcessUsage after = ReadProcessUsage(getpid());
  EXPECT_GT(after.cpu_us, before.cpu_us);
  EXPECT_GE(after.context_switches, before.context_switches);
  EXPECT_GT(CpuSeconds(getpid()), cpu_before);
}

TEST(ProcessUsageTest, AProcessThatIsNotThereUsedNothing) {
  const pid_t none = 0x7ffffff0;  // above any pid_max
  EXPECT_EQ(ReadProcessUsage(none).cpu_us, 0.0);
  EXPECT_EQ(ReadProcessUsage(none).context_switches, 0.0);
  EXPECT_EQ(CpuSeconds(none), 0.0);
  EXPECT_EQ(ResidentMiB(none), 0.0);
}

// 64 MiB touched page by page is resident: the figure moves with what the process holds.
TEST(ProcessUsageTest, ResidentMemoryGrowsWithTouchedPages) {
  const double before = ResidentMiB(getpid());
  EXPECT_GT(before, 0.0);
  std::vector<char> block(64u << 20);
  for (std::size_t i = 0; i < block.size(); i += 4096) block[i] = 1;
  EXPECT_GT(ResidentMiB(getpid()), before + 48.0);
  EXPECT_EQ(block[4096], 1);
}

}  // namespace
}  // namespace neurodmc::bench
