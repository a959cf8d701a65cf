#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "tools/metrics/csv_file.h"
#include "tools/monitor/monitor.h"

namespace neurodmc::monitor {

/// What the views show besides the snapshot.
struct ViewContext {
  int domain = 0;
  std::string db;
  metrics::SignalNames names;
  std::string time_unit;
  std::uint64_t target_samples = 0;  ///< --samples (0: none)
  double elapsed_seconds = 0.0;
};

/// The live view: per loop, the CVs against their set points, the MVs with their split
/// U = U_c + U_n and |ΔU_d|, the ISE of the last complete cycles, and the counts. Plain
/// text lines (no escape codes); see InPlace.
std::string RenderScreen(const MonitorSnapshot& snapshot, const ViewContext& context);

/// One plain progress line (no newline), for a log or a pipe.
std::string RenderProgressLine(const MonitorSnapshot& snapshot, const ViewContext& context);

/// @p screen with the ANSI codes that draw it over the previous one without scrolling:
/// cursor home, each line cleared to its end, the rest of the screen cleared.
std::string InPlace(const std::string& screen);

/// When a plain progress line is due: at every 10 % of the target samples (if any), and
/// whenever `period` seconds have passed since the last line.
class ProgressPacer {
 public:
  explicit ProgressPacer(std::uint64_t target_samples, double period_seconds = 10.0)
      : target_(target_samples), period_(period_seconds) {}
  /// Whether to print now; remembers that it did.
  bool Due(std::uint64_t samples, double elapsed_seconds);

 private:
  std::uint64_t target_;
  double period_;
  int last_decile_ = 0;
  double last_time_ = 0.0;
};

}  // namespace neurodmc::monitor
