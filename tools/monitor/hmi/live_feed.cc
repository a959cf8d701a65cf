#include "tools/monitor/hmi/live_feed.h"

#include <algorithm>

namespace neurodmc::monitor::hmi {

void LiveFeed::OnJoined(const std::string& loop_id, const JoinedSample& sample) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Loop& loop = loops_[loop_id];
    loop.samples.push_back(sample);
    ++loop.total_samples;
    if (loop.samples.size() > capacity_) loop.samples.pop_front();
  }
  changed_.notify_all();
}

void LiveFeed::OnCycle(const std::string& loop_id, const CycleResult& cycle) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    loops_[loop_id].cycles.push_back(cycle);
  }
  changed_.notify_all();
}

FeedBatch LiveFeed::Since(const std::string& loop_id, FeedCursor cursor, std::size_t max_samples,
                          std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto has_news = [&] {
    if (closed_) return true;
    const auto it = loops_.find(loop_id);
    return it != loops_.end() &&
           (it->second.total_samples > cursor.samples || it->second.cycles.size() > cursor.cycles);
  };
  changed_.wait_for(lock, timeout, has_news);
  FeedBatch batch;
  batch.next = cursor;
  const auto it = loops_.find(loop_id);
  if (closed_ || it == loops_.end()) return batch;
  const Loop& loop = it->second;
  cursor.samples = std::min(cursor.samples, loop.total_samples);  // a cursor from the future
  const std::uint64_t first_kept = loop.total_samples - loop.samples.size();
  if (cursor.samples < first_kept) {
    batch.skipped = first_kept - cursor.samples;
    cursor.samples = first_kept;
  }
  const std::uint64_t available = loop.total_samples - cursor.samples;
  const std::uint64_t take = std::min<std::uint64_t>(available, max_samples);
  const auto begin =
      loop.samples.begin() + static_cast<std::ptrdiff_t>(cursor.samples - first_kept);
  batch.samples.assign(begin, begin + static_cast<std::ptrdiff_t>(take));
  for (std::size_t c = cursor.cycles; c < loop.cycles.size(); ++c)
    batch.cycles.push_back(loop.cycles[c]);
  batch.next = {cursor.samples + take, loop.cycles.size()};
  return batch;
}

std::uint64_t LiveFeed::Joined(const std::string& loop_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = loops_.find(loop_id);
  return it == loops_.end() ? 0 : it->second.total_samples;
}

void LiveFeed::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool LiveFeed::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

}  // namespace neurodmc::monitor::hmi
