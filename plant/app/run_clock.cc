#include "plant/app/run_clock.h"

#include "tools/process/process_support.h"

namespace neurodmc::plant {

void SteadyRunClock::SleepUntil(RunTime until) {
  const auto left = until - std::chrono::steady_clock::now();
  if (left > std::chrono::steady_clock::duration::zero()) process::ShutdownSignal::WaitFor(left);
}

bool SteadyRunClock::StopRequested() { return process::ShutdownSignal::requested(); }

}  // namespace neurodmc::plant
