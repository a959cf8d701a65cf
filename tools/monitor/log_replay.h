#pragma once

// A recorded loop joined again: the sample log's records of one loop, in arrival order,
// through the same LoopView as the live monitor, so the joins and the ISE per cycle are the
// live ones bit for bit. The export and the web page's history both read a log this way.

#include <string>
#include <vector>

#include "tools/monitor/log_reader.h"
#include "tools/monitor/loop_view.h"

namespace neurodmc::monitor {

/// What a replay of one loop gives.
struct ReplayedLoop {
  std::vector<JoinedSample> joined;  ///< in sequence order
  std::vector<CycleResult> cycles;   ///< the complete cycles
  LoopCounters counters;
  LatestValues latest;
};

/// Replays the records of @p loop_id (the others are skipped), then finishes the view.
ReplayedLoop ReplayLoop(const SampleLogContents& contents, const LoopShape& shape,
                        const std::string& loop_id);

}  // namespace neurodmc::monitor
