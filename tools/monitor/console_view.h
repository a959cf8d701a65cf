#pragma once

#include <ostream>
#include <string>

#include "tools/monitor/monitor.h"
#include "tools/monitor/terminal_view.h"

namespace neurodmc::monitor {

enum class ViewMode { kLive, kPlain, kNone };

/// --view: "live", "plain", "none", or "auto" (the live view on a terminal, else plain).
/// @throws std::invalid_argument for another name.
ViewMode ChooseViewMode(const std::string& view, bool terminal);

/// What the monitor shows while it records: the live screen redrawn in place, a plain
/// progress line when one is due (ProgressPacer), or nothing.
class ConsoleView {
 public:
  ConsoleView(ViewMode mode, ViewContext context, std::ostream& out);

  /// Once before the first Render: the live view clears the screen.
  void Begin();
  /// Shows @p hub at @p elapsed_seconds; @p force: a progress line even if none is due
  /// (the last one of a run).
  void Render(const Monitor& hub, double elapsed_seconds, bool force);

  ViewMode mode() const { return mode_; }

 private:
  ViewMode mode_;
  ViewContext context_;
  ProgressPacer pacer_;
  std::ostream& out_;
};

}  // namespace neurodmc::monitor
