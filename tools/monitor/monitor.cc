#include "tools/monitor/monitor.h"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace neurodmc::monitor {

Monitor::Monitor(MonitorOptions options, SampleLog* log, MonitorObserver* observer)
    : options_(std::move(options)), log_(log), observer_(observer) {
  options_.shape.Check();
}

LoopView& Monitor::ViewFor(const std::string& loop_id) {
  auto it = views_.find(loop_id);
  if (it == views_.end()) {
    auto on_cycle = [this, loop_id](const CycleResult& c) {
      if (observer_ != nullptr) observer_->OnCycle(loop_id, c);
      if (log_ == nullptr) return;
      log_->Append(CycleRecord{loop_id, c.cycle, c.first_sequence, options_.shape.cycle_samples,
                               c.stats.ise, c.stats.dud_rms});
    };
    LoopView::JoinedSink on_joined;
    if (observer_ != nullptr) {
      on_joined = [this, loop_id](const JoinedSample& s) { observer_->OnJoined(loop_id, s); };
    }
    it = views_.emplace(loop_id, std::make_unique<LoopView>(options_.shape, on_joined, on_cycle))
             .first;
  }
  return *it->second;
}

template <class T>
void Monitor::Take(const T& sample) {
  const std::string loop_id = sample.loop_id().to_string();
  if (!options_.all_loops && loop_id != options_.loop_id) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (log_ != nullptr) log_->Append(sample);
  LoopView& view = ViewFor(loop_id);
  const std::uint64_t samples_before = view.counters().samples;
  view.Add(sample);
  if constexpr (std::is_same_v<T, neurodmc::Measurement>) {
    ended_.erase(loop_id);
    auto [it, inserted] = last_measurement_.try_emplace(loop_id, sample.sequence_number());
    if (!inserted) it->second = std::max(it->second, sample.sequence_number());
    samples_.fetch_add(view.counters().samples - samples_before);
  }
}

void Monitor::Receive(const neurodmc::Measurement& m) { Take(m); }
void Monitor::Receive(const neurodmc::Disturbance& d) { Take(d); }
void Monitor::Receive(const neurodmc::SetPoint& p) { Take(p); }
void Monitor::Receive(const neurodmc::ControlAction& c) { Take(c); }
void Monitor::Receive(const neurodmc::ControllerStatus& s) { Take(s); }

void Monitor::RunEnded(const std::string& loop_id) {
  if (!options_.all_loops && loop_id != options_.loop_id) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ended_.insert(loop_id);
}

namespace {

std::uint32_t GreatestTerm(const std::map<std::string, std::uint32_t>& writers) {
  std::uint32_t greatest = 0;
  for (const auto& [writer, term] : writers) greatest = std::max(greatest, term);
  return greatest;
}

std::size_t DrivingWriters(const std::map<std::string, std::uint32_t>& writers) {
  const std::uint32_t greatest = GreatestTerm(writers);
  return static_cast<std::size_t>(std::count_if(
      writers.begin(), writers.end(), [&](const auto& each) { return each.second == greatest; }));
}

}  // namespace

void Monitor::NoteController(const std::string& loop_id, const std::string& writer,
                             std::uint32_t drive_term, std::uint64_t took_over_at) {
  if (!options_.all_loops && loop_id != options_.loop_id) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::uint32_t>& writers = controllers_[loop_id];
  const bool any_before = !writers.empty();
  const std::uint32_t greatest_before = GreatestTerm(writers);
  const std::size_t driving_before = DrivingWriters(writers);
  auto [at, added] = writers.emplace(writer, drive_term);
  if (!added && drive_term <= at->second) return;
  at->second = std::max(at->second, drive_term);
  if (any_before && drive_term > greatest_before) {
    spdlog::warn(
        "loop '{}': controller {} took over at sample {} (drive term {}): a hot standby drives "
        "the loop now",
        loop_id, writer, took_over_at, drive_term);
    return;
  }
  if (driving_before == 1 && DrivingWriters(writers) == 2) {
    spdlog::error("loop '{}': a second controller publishes on it (writers {} and {})", loop_id,
                  writers.begin()->first, writers.rbegin()->first);
  }
}

bool Monitor::AllRunsEnded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (last_measurement_.empty()) return false;
  for (const auto& [id, last] : last_measurement_) {
    if (ended_.count(id) == 0) return false;
  }
  return true;
}

void Monitor::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [id, view] : views_) view->Finish();
}

std::map<std::string, std::uint64_t> Monitor::LastMeasurements() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_measurement_;
}

bool Monitor::JoinedThrough(const std::map<std::string, std::uint64_t>& marks) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, mark] : marks) {
    const auto it = views_.find(id);
    if (it != views_.end() && !it->second->JoinedThrough(mark)) return false;
  }
  return true;
}

MonitorSnapshot Monitor::Snapshot(std::size_t recent_cycles) const {
  MonitorSnapshot snapshot;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, view] : views_) {
      LoopSnapshot loop;
      loop.loop_id = id;
      loop.counters = view->counters();
      loop.latest = view->latest();
      const auto& cycles = view->cycles();
      const std::size_t first = cycles.size() > recent_cycles ? cycles.size() - recent_cycles : 0;
      loop.recent_cycles.assign(cycles.begin() + static_cast<std::ptrdiff_t>(first), cycles.end());
      loop.cycles = cycles.size();
      loop.pending = view->pending();
      loop.run_ended = ended_.count(id) > 0;
      const auto writers = controllers_.find(id);
      loop.controllers = writers == controllers_.end() ? 0 : DrivingWriters(writers->second);
      snapshot.loops.push_back(std::move(loop));
    }
  }
  if (log_ != nullptr) {
    snapshot.logged = log_->appended();
    snapshot.written = log_->written();
  }
  return snapshot;
}

std::vector<CycleResult> Monitor::Cycles(const std::string& loop_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = views_.find(loop_id);
  return it == views_.end() ? std::vector<CycleResult>{} : it->second->cycles();
}

}  // namespace neurodmc::monitor
