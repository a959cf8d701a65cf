#include "tools/experiment/parallel_jobs.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace neurodmc::experiment {

void RunParallelJobs(const std::vector<std::function<void()>>& jobs, const std::vector<long>& cost,
                     int threads) {
  if (cost.size() != jobs.size()) {
    throw std::invalid_argument("RunParallelJobs: " + std::to_string(jobs.size()) + " jobs but " +
                                std::to_string(cost.size()) + " costs");
  }
  std::vector<std::size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const bool in_parallel = threads > 1 && jobs.size() > 1;
  // Stable, so equal costs keep the jobs' order.
  if (in_parallel) {
    std::stable_sort(order.begin(), order.end(),
                     [&cost](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  }

  std::vector<std::exception_ptr> failures(jobs.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < order.size(); i = next++) {
      try {
        jobs[order[i]]();
      } catch (...) {
        failures[order[i]] = std::current_exception();
      }
    }
  };
  if (in_parallel) {
    const auto helpers = std::min<std::size_t>(static_cast<std::size_t>(threads), jobs.size()) - 1;
    std::vector<std::thread> pool;
    pool.reserve(helpers);
    for (std::size_t t = 0; t < helpers; ++t) pool.emplace_back(work);
    work();
    for (std::thread& thread : pool) thread.join();
  } else {
    work();
  }
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace neurodmc::experiment
