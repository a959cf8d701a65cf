#pragma once

#include <string>

#include "tools/monitor/loop_view.h"

namespace neurodmc::monitor {

/// Told of each loop's joined samples and complete cycles as a Monitor makes them (the web
/// page's live feed). Called under the Monitor's mutex, from the DDS listener threads: keep
/// it short, and never call back into the Monitor.
class MonitorObserver {
 public:
  virtual ~MonitorObserver() = default;
  virtual void OnJoined(const std::string& loop_id, const JoinedSample& sample) = 0;
  virtual void OnCycle(const std::string& loop_id, const CycleResult& cycle) = 0;
};

}  // namespace neurodmc::monitor
