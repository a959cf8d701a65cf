#include "tools/monitor/monitor_loop.h"

#include <spdlog/spdlog.h>

#include <utility>

#include "tools/metrics/atomic_file.h"

namespace neurodmc::monitor {

MonitorLoop::MonitorLoop(const Monitor& hub, ConsoleView& view, StopRule rule,
                         std::string ready_file, std::chrono::milliseconds pace)
    : hub_(hub), view_(view), rule_(rule), ready_file_(std::move(ready_file)), pace_(pace) {}

MonitorLoop::Outcome MonitorLoop::Run(const Ports& ports) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  bool ready_written = false;
  Outcome outcome = Outcome::kStopRequest;
  view_.Begin();
  while (!ports.stop_wait(pace_)) {
    if (!ready_file_.empty() && !ready_written && ports.peers_ready()) {
      metrics::WriteTextFile(ready_file_, "ready\n");
      ready_written = true;
    }
    if (ports.write_error && !ports.write_error().empty()) {
      outcome = Outcome::kWriteFailed;
      break;
    }
    const StopRule::Verdict verdict = rule_.Check(hub_, elapsed());
    if (verdict == StopRule::Verdict::kDurationPassed) {
      spdlog::info("{} s passed: stopping", rule_.limits().duration);
    } else if (verdict == StopRule::Verdict::kSamplesJoined) {
      spdlog::info("{} samples recorded: stopping", hub_.samples());
    } else if (verdict == StopRule::Verdict::kRunEnded) {
      const std::uint64_t asked = rule_.limits().samples;
      if (asked > 0 && hub_.samples() < asked) {
        spdlog::warn(
            "the plant ended its run with {} samples recorded, {} fewer than --samples "
            "{} (missed or never sent): stopping",
            hub_.samples(), asked - hub_.samples(), asked);
      } else {
        spdlog::info("the plant ended its run: stopping with {} samples recorded", hub_.samples());
      }
    } else if (verdict == StopRule::Verdict::kLingerPassed) {
      spdlog::warn(
          "{} samples recorded, but the last ones were not joined within {} s "
          "(a status, action or disturbance did not come): stopping",
          hub_.samples(), rule_.limits().linger);
    }
    if (verdict != StopRule::Verdict::kGoOn) {
      outcome = Outcome::kStopRule;
      break;
    }
    view_.Render(hub_, elapsed(), false);
  }
  if (outcome == Outcome::kStopRequest) spdlog::info("stop requested: stopping");
  view_.Render(hub_, elapsed(), true);
  return outcome;
}

}  // namespace neurodmc::monitor
