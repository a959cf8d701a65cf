#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "tools/monitor/monitor_observer.h"

namespace neurodmc::monitor::hmi {

/// Where a reader of a loop's feed is: how many joined samples and cycles it has had.
struct FeedCursor {
  std::uint64_t samples = 0;
  std::uint64_t cycles = 0;
};

/// What is new on a loop's feed since a cursor.
struct FeedBatch {
  std::vector<JoinedSample> samples;  ///< in sequence order
  std::vector<CycleResult> cycles;
  FeedCursor next;  ///< the cursor to ask with next time
  std::uint64_t skipped =
      0;  ///< samples older than the feed keeps (the page reads them from the log)
};

/// The web page's live data: the Monitor's joined samples and complete cycles of each loop,
/// the last `capacity` samples per loop, for the readers that wait on them (one per open
/// page). The same samples the Monitor joins for the ISE, so the page shows what the log's
/// replay gives. A sample is about 1 kB here: the default keeps about 2 MB per loop (a page
/// shows the last 1500; older ones are the log's). Thread-safe.
class LiveFeed final : public MonitorObserver {
 public:
  explicit LiveFeed(std::size_t capacity = 2000) : capacity_(capacity) {}

  void OnJoined(const std::string& loop_id, const JoinedSample& sample) override;
  void OnCycle(const std::string& loop_id, const CycleResult& cycle) override;

  /// What @p loop_id has after @p cursor (at most @p max_samples samples), waiting up to
  /// @p timeout for something new. Returns at once, empty, after Close().
  FeedBatch Since(const std::string& loop_id, FeedCursor cursor, std::size_t max_samples,
                  std::chrono::milliseconds timeout);
  /// The samples of @p loop_id joined so far (0 for a loop not seen yet).
  std::uint64_t Joined(const std::string& loop_id) const;
  /// Wakes every waiting reader for good (the server is stopping).
  void Close();
  bool closed() const;

 private:
  struct Loop {
    std::deque<JoinedSample> samples;
    std::uint64_t total_samples = 0;  // joined so far; samples.front() is number total − size
    std::vector<CycleResult> cycles;
  };

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, Loop> loops_;
  bool closed_ = false;
};

}  // namespace neurodmc::monitor::hmi
