// RunParallelJobs: every job runs once, results land where each job was told, and a
// failure neither stops the other jobs nor is lost.
#include "tools/experiment/parallel_jobs.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace {

using neurodmc::experiment::RunParallelJobs;

TEST(ParallelJobs, RunsEveryJobOnceWithItsOwnResult) {
  for (int threads : {1, 2, 4}) {
    std::vector<int> results(7, -1);
    std::vector<std::function<void()>> jobs;
    std::vector<long> costs;
    for (int i = 0; i < 7; ++i) {
      jobs.emplace_back([&results, i] { results[static_cast<std::size_t>(i)] = i * i; });
      costs.push_back(i % 3);
    }
    RunParallelJobs(jobs, costs, threads);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(results[static_cast<std::size_t>(i)], i * i) << threads;
  }
}

// Two jobs that each wait for the other can only both finish when they run at once.
TEST(ParallelJobs, TwoThreadsRunTwoJobsAtOnce) {
  std::mutex mutex;
  std::condition_variable changed;
  int arrived = 0;
  bool both_seen = true;
  auto rendezvous = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    ++arrived;
    changed.notify_all();
    if (!changed.wait_for(lock, std::chrono::seconds(20), [&] { return arrived == 2; })) {
      both_seen = false;
    }
  };
  RunParallelJobs({rendezvous, rendezvous}, {1, 1}, 2);
  EXPECT_TRUE(both_seen);
}

TEST(ParallelJobs, AFailureLetsTheOthersFinishAndTheFirstInOrderIsRethrown) {
  for (int threads : {1, 2}) {
    std::atomic<int> finished{0};
    std::vector<std::function<void()>> jobs{
        [&] { ++finished; }, [] { throw std::runtime_error("second"); },
        [&] { ++finished; }, [] { throw std::runtime_error("fourth"); },
        [&] { ++finished; },
    };
    // The fourth is the costliest, so with two threads it starts (and fails) first.
    try {
      RunParallelJobs(jobs, {1, 1, 1, 9, 1}, threads);
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "second") << threads;
    }
    EXPECT_EQ(finished.load(), 3) << threads;
  }
}

TEST(ParallelJobs, RejectsCostsThatDoNotMatchTheJobs) {
  EXPECT_THROW(RunParallelJobs({[] {}}, {}, 2), std::invalid_argument);
}

}  // namespace
