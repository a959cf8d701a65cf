#include "tools/monitor/stop_rule.h"

namespace neurodmc::monitor {

StopRule::Verdict StopRule::Check(const Monitor& hub, double elapsed_seconds) {
  if (limits_.duration > 0.0 && elapsed_seconds >= limits_.duration) {
    return Verdict::kDurationPassed;
  }
  if (limits_.samples > 0 && !marks_ && hub.samples() >= limits_.samples) {
    marks_ = hub.LastMeasurements();
    linger_until_ = elapsed_seconds + limits_.linger;
  }
  if (!marks_ && hub.AllRunsEnded()) {
    marks_ = hub.LastMeasurements();
    linger_until_ = elapsed_seconds + limits_.linger;
    run_ended_ = true;
  }
  if (!marks_) return Verdict::kGoOn;
  if (hub.JoinedThrough(*marks_)) return run_ended_ ? Verdict::kRunEnded : Verdict::kSamplesJoined;
  if (elapsed_seconds >= linger_until_) return Verdict::kLingerPassed;
  return Verdict::kGoOn;
}

}  // namespace neurodmc::monitor
