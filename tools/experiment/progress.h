#pragma once

#include <cstdio>
#include <mutex>
#include <string>

namespace neurodmc::experiment {

/// A progress bar on stderr over a known number of work units (cycles). On a terminal it
/// redraws in place; otherwise it prints a plain line every 10 %. Experiments running on
/// several threads share one bar, so Advance is thread-safe.
class Progress {
 public:
  explicit Progress(long total, bool enabled = true);
  ~Progress();
  void Advance(const std::string& label, long units = 1);

 private:
  std::mutex mutex_;
  long total_;
  long done_ = 0;
  bool enabled_;
  bool terminal_;
  int last_percent_ = -1;
};

}  // namespace neurodmc::experiment
