#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "idl/types.h"
#include "tools/monitor/loop_shape.h"
#include "tools/monitor/loop_view.h"
#include "tools/monitor/monitor_observer.h"
#include "tools/monitor/sample_log.h"

namespace neurodmc::monitor {

/// Which loops a Monitor takes.
struct MonitorOptions {
  std::string loop_id;     ///< the loop to take, unless all_loops
  bool all_loops = false;  ///< take every loop id
  LoopShape shape;         ///< the same for every loop
};

/// What the live view shows of one loop.
struct LoopSnapshot {
  std::string loop_id;
  LoopCounters counters;
  LatestValues latest;
  std::vector<CycleResult> recent_cycles;  ///< the last few complete cycles, oldest first
  std::size_t cycles = 0;                  ///< complete cycles so far
  std::size_t pending = 0;                 ///< samples waiting for the rest of their topics
  bool run_ended = false;                  ///< its plant announced the end of its run
  /// Controllers seen publishing on it at the greatest drive term (one is right: those of
  /// a smaller term were replaced by a standby that took over).
  std::size_t controllers = 0;
};

struct MonitorSnapshot {
  std::vector<LoopSnapshot> loops;  ///< by loop id
  std::uint64_t logged = 0;         ///< records appended to the sample log
  std::uint64_t written = 0;        ///< of which committed
};

/// The monitor without the transport: takes each sample of its loop(s) (from the DDS
/// listener threads, or a test), appends it to the SampleLog, and joins it into that loop's
/// LoopView, whose complete cycles go to the log too. Both happen under one mutex, so the
/// log's arrival order (rx) is the order the views saw: replaying a log in rx order gives
/// the same joins and the same ISE. Thread-safe. The mutex is never held across a DDS call.
class Monitor {
 public:
  /// @param log may be null (nothing is recorded). It must outlive the Monitor.
  /// @param observer may be null; else told of every joined sample and cycle. It must
  ///        outlive the Monitor.
  /// @throws std::invalid_argument when the shape is not valid.
  Monitor(MonitorOptions options, SampleLog* log, MonitorObserver* observer = nullptr);

  void Receive(const neurodmc::Measurement& m);
  void Receive(const neurodmc::Disturbance& d);
  void Receive(const neurodmc::SetPoint& p);
  void Receive(const neurodmc::ControlAction& c);
  void Receive(const neurodmc::ControllerStatus& s);

  /// The plant of @p loop_id announced the end of its run (it disposed its measurement
  /// instance). A later measurement of that loop (a new run) makes it run again.
  void RunEnded(const std::string& loop_id);
  /// A controller's status of @p loop_id came from writer @p writer (any id that tells
  /// writers apart), driving at @p drive_term (ControllerStatus.drive_term). A writer of a
  /// greater term than any before is a hot standby that took over (logged once, at
  /// @p took_over_at); a second writer at the greatest term is a second controller (logged
  /// once).
  void NoteController(const std::string& loop_id, const std::string& writer,
                      std::uint32_t drive_term = 0, std::uint64_t took_over_at = 0);
  /// Whether a run has been seen and every loop with samples has ended its run.
  bool AllRunsEnded() const;
  /// The end of the run: every loop hands on its pending samples (and logs its last cycles).
  /// Samples received later are still logged and joined.
  void Finish();

  /// Samples so far (LoopCounters::samples: measurements with a new, higher sequence
  /// number), over all loops (lock-free, for the main loop).
  std::uint64_t samples() const { return samples_.load(); }
  /// The largest measurement sequence number of each loop so far.
  std::map<std::string, std::uint64_t> LastMeasurements() const;
  /// Whether each loop of @p marks has joined every sample up to its mark.
  bool JoinedThrough(const std::map<std::string, std::uint64_t>& marks) const;

  /// @param recent_cycles how many of the last cycles each loop snapshot carries.
  MonitorSnapshot Snapshot(std::size_t recent_cycles = 5) const;
  /// Every complete cycle of @p loop_id so far (empty for an unknown loop).
  std::vector<CycleResult> Cycles(const std::string& loop_id) const;

  const MonitorOptions& options() const { return options_; }

 private:
  template <class T>
  void Take(const T& sample);
  LoopView& ViewFor(const std::string& loop_id);

  const MonitorOptions options_;
  SampleLog* const log_;
  MonitorObserver* const observer_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<LoopView>> views_;
  std::map<std::string, std::uint64_t> last_measurement_;
  std::set<std::string> ended_;  // loops whose plant announced the end of its run
  // The status writers of each loop, with the greatest drive term each published.
  std::map<std::string, std::map<std::string, std::uint32_t>> controllers_;
  std::atomic<std::uint64_t> samples_{0};
};

}  // namespace neurodmc::monitor
