#pragma once

#include <functional>
#include <vector>

namespace neurodmc::experiment {

/// Runs independent jobs on up to `threads` threads (each job keeps its results where it
/// was told to). Jobs start largest `cost` first, so that a long job does not run alone at
/// the end. When a job throws, the others still finish (their files stay whole) and then
/// the exception of the first failing job, in the jobs' order, is rethrown.
/// threads ≤ 1 runs every job on the calling thread, in order.
/// @throws std::invalid_argument when cost and jobs differ in size.
void RunParallelJobs(const std::vector<std::function<void()>>& jobs, const std::vector<long>& cost,
                     int threads);

}  // namespace neurodmc::experiment
