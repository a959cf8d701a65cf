#include "tools/monitor/console_view.h"

#include <stdexcept>
#include <utility>

namespace neurodmc::monitor {

ViewMode ChooseViewMode(const std::string& view, bool terminal) {
  if (view == "live") return ViewMode::kLive;
  if (view == "plain") return ViewMode::kPlain;
  if (view == "none") return ViewMode::kNone;
  if (view == "auto") return terminal ? ViewMode::kLive : ViewMode::kPlain;
  throw std::invalid_argument("unknown view '" + view + "' (expected auto, live, plain or none)");
}

ConsoleView::ConsoleView(ViewMode mode, ViewContext context, std::ostream& out)
    : mode_(mode), context_(std::move(context)), pacer_(context_.target_samples), out_(out) {}

void ConsoleView::Begin() {
  if (mode_ == ViewMode::kLive) out_ << "\x1b[2J" << std::flush;
}

void ConsoleView::Render(const Monitor& hub, double elapsed_seconds, bool force) {
  context_.elapsed_seconds = elapsed_seconds;
  if (mode_ == ViewMode::kLive) {
    out_ << InPlace(RenderScreen(hub.Snapshot(), context_)) << std::flush;
  } else if (mode_ == ViewMode::kPlain && (force || pacer_.Due(hub.samples(), elapsed_seconds))) {
    out_ << RenderProgressLine(hub.Snapshot(), context_) << std::endl;
  }
}

}  // namespace neurodmc::monitor
