#pragma once

#include <chrono>

namespace neurodmc::plant {

/// The time a plant-side run is paced and bounded in.
using RunTime = std::chrono::steady_clock::time_point;

/// The clock port of a PlantRunner: what time it is, a sleep, and whether to stop. A test
/// gives the runner a fake one, so that real-time runs need neither real time nor sleeps.
class RunClock {
 public:
  virtual ~RunClock() = default;
  virtual RunTime Now() = 0;
  /// Returns at @p until, or earlier once a stop is requested.
  virtual void SleepUntil(RunTime until) = 0;
  virtual bool StopRequested() = 0;
};

/// std::chrono::steady_clock, and process::ShutdownSignal (SIGINT, SIGTERM) as the stop.
class SteadyRunClock final : public RunClock {
 public:
  RunTime Now() override { return std::chrono::steady_clock::now(); }
  void SleepUntil(RunTime until) override;
  bool StopRequested() override;
};

}  // namespace neurodmc::plant
