// Issue 11's goal on a subset of the random plants: 4 plants × 40 training cycles, a few
// seconds in Release and minutes under the sanitizers, so it runs with the Release tests.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tools/plant_benchmark/benchmark_report.h"
#include "tools/plant_benchmark/plant_benchmark.h"

namespace neurodmc::plant_benchmark {
namespace {

BenchmarkOptions Subset() {
  BenchmarkOptions options;
  options.plants = 4;
  options.cycles = 40;
  options.seed = 1;
  options.out = ::testing::TempDir() + "pb_goal";
  return options;
}

// Issue 11's goal on the first four plants, with the learner's defaults (`learner: {}`):
// each ends at most 0.5 × DMC alone on the unseen pattern (seed 1: 0.23, 0.14, 0.23, 0.23).
// The whole benchmark: 90 % of the plants, none worse than DMC alone (learner/LEARNING.md).
TEST(PlantBenchmarkTest, TheFirstPlantsMeetTheGoalOnDefaultSettings) {
  const BenchmarkOptions options = Subset();
  const BenchmarkRun run = RunBenchmark(options);
  for (const PlantResult& p : run.plants) {
    ASSERT_TRUE(p.ok()) << "plant " << p.index << ": " << p.error;
    std::printf("plant %d: NN / DMC alone %.3f\n", p.index, p.nn_ratio);
    EXPECT_LE(p.nn_ratio, options.goal.ratio) << "plant " << p.index;
  }
  EXPECT_TRUE(run.summary.goal_met) << Verdict(run.summary, options.goal);
}

}  // namespace
}  // namespace neurodmc::plant_benchmark
