#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "tools/monitor/monitor.h"

namespace neurodmc::monitor {

/// When a live run stops by itself (--samples, --linger, --duration, the plant's end).
struct StopLimits {
  std::uint64_t samples = 0;  ///< 0: no limit
  double duration = 0.0;      ///< seconds; 0: no limit
  double linger = 5.0;        ///< seconds to wait for the rest of the last samples' topics
};

/// Decides, each time it is asked, whether the run is over: after `duration` seconds; or
/// once `samples` samples are in (over all loops), or every loop's plant has announced the
/// end of its run (however many samples came), and every loop has joined each of its
/// samples up to the newest it had then (the statuses and actions of the last samples may
/// still be on their way), or `linger` seconds after that in any case.
class StopRule {
 public:
  enum class Verdict {
    kGoOn,
    kDurationPassed,  ///< --duration seconds have passed
    kSamplesJoined,   ///< --samples are in and joined
    kRunEnded,        ///< every plant ended its run, and its samples are joined
    kLingerPassed,    ///< --samples are in or the runs ended, but not all joined within --linger
  };

  explicit StopRule(StopLimits limits) : limits_(limits) {}

  /// @p elapsed_seconds since the run started (never decreasing).
  Verdict Check(const Monitor& hub, double elapsed_seconds);

  const StopLimits& limits() const { return limits_; }

 private:
  StopLimits limits_;
  std::optional<std::map<std::string, std::uint64_t>> marks_;
  bool run_ended_ = false;  // the marks were set by the end of the runs
  double linger_until_ = 0.0;
};

}  // namespace neurodmc::monitor
