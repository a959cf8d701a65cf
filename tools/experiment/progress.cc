#include "tools/experiment/progress.h"

#include <unistd.h>

#include <algorithm>

namespace neurodmc::experiment {

Progress::Progress(long total, bool enabled)
    : total_(std::max(1L, total)), enabled_(enabled), terminal_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() {
  if (enabled_ && terminal_ && done_ > 0) std::fputc('\n', stderr);
}

void Progress::Advance(const std::string& label, long units) {
  const std::lock_guard<std::mutex> lock(mutex_);
  done_ = std::min(total_, done_ + units);
  if (!enabled_) return;
  const int percent = static_cast<int>(100 * done_ / total_);
  if (terminal_) {
    const int filled = percent / 4;
    std::fprintf(stderr, "\r[%.*s%.*s] %3d%%  %-40.40s", filled, "#########################",
                 25 - filled, ".........................", percent, label.c_str());
    std::fflush(stderr);
  } else if (percent / 10 != last_percent_ / 10) {
    std::fprintf(stderr, "progress %3d%%  %s\n", percent, label.c_str());
  }
  last_percent_ = percent;
}

}  // namespace neurodmc::experiment
