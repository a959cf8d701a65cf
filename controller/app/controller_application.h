#pragma once

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/app/controller_port.h"
#include "controller/app/loop_command.h"
#include "controller/app/loop_instance.h"
#include "controller/app/loop_report.h"

namespace neurodmc::controller {

/// When a controller application stops by itself, and how it is clocked.
struct ApplicationSettings {
  std::uint64_t samples = 0;  ///< stop once every loop has answered this many (0: never)
  double idle_exit_s = 0.0;   ///< stop when no measurement has come for this long (0: never)
  double period_s = 0.0;      ///< clocked: every loop ticks once per period (s); 0: triggered
  std::string where;          ///< where the samples come from, for the log ("on domain 3")
  /// Answers nothing for this long after the port opens (s): time to hear another
  /// controller of its loops before driving them (one controller per loop).
  double listen_s = 0.0;
};

/// The controller process without its transport: many loops (LoopInstance), each sample
/// routed to its loop by id, answered and handed to the port. Triggered loops step inside
/// the transport's call (the fastest path); clocked loops are stepped by a clock thread on
/// the newest samples of their mailboxes. Periodic checkpoints are asked for on the control
/// path, and copied and written by the thread that called Run() (their fsyncs would stall
/// the control path); with --checkpoint-every 1 each is written before its answer goes out.
///
/// Life cycle: the constructor configures (nothing runs), Run() activates the port and
/// serves until Stop(), --samples or --idle-exit, then closes the port and saves.
class ControllerApplication : private ControllerPort::Receiver {
 public:
  /// @throws std::invalid_argument for no loops, or two loops with one id.
  ControllerApplication(ApplicationSettings settings,
                        std::vector<std::unique_ptr<LoopInstance>> loops, ControllerPort& port);
  ControllerApplication(const ControllerApplication&) = delete;
  ControllerApplication& operator=(const ControllerApplication&) = delete;

  /// Serves until stopped; the calling thread sleeps on one event that a queued checkpoint,
  /// a loop reaching --samples and Stop() raise (and the idle deadline ends). On return the
  /// port is closed, the answers flushed and every loop's exit checkpoint written. Once.
  /// @throws std::runtime_error when the port cannot be opened.
  void Run();
  /// Asks Run() to return; from any thread, before or during Run().
  void Stop();
  /// Whether Run() returned because another controller drives every loop this one serves
  /// (and none is a standby): the process exits with process::kExitRefused.
  bool refused() const { return refused_.load(); }
  /// The loop of that id, or nullptr (for a look at its state, e.g. in tests).
  const LoopInstance* loop(std::string_view loop_id) const { return Find(loop_id); }

 private:
  using Clock = std::chrono::steady_clock;

  // ControllerPort::Receiver: the transport's threads.
  void OnMeasurement(std::string_view loop_id, std::uint64_t sequence_number, double sample_time,
                     const Eigen::Ref<const Eigen::VectorXd>& values,
                     const Eigen::Ref<const Eigen::VectorXd>& applied_u) override;
  void OnDisturbance(std::string_view loop_id, std::uint64_t sequence_number,
                     const Eigen::Ref<const Eigen::VectorXd>& values) override;
  void OnSetPoint(std::string_view loop_id,
                  const Eigen::Ref<const Eigen::VectorXd>& values) override;
  void OnCommand(std::string_view loop_id, const LoopCommand& command) override;
  /// Says so in the log; the loop stays ready for a new run.
  void OnRunEnded(std::string_view loop_id) override;
  /// One controller per loop (LoopInstance::OnOtherController); when every loop has stopped
  /// driving, Run() returns.
  void OnOtherController(std::string_view loop_id, const OtherControllerStatus& other,
                         const std::string& own) override;

  // Whether it still listens for another controller before it answers (--listen).
  bool Listening() const { return Clock::now().time_since_epoch().count() < listen_until_.load(); }
  // The loop a sample is for; nullptr for another loop's (a binary search, no allocation).
  LoopInstance* Find(std::string_view loop_id) const;
  // Publishes what `decide` answered, then queues the checkpoint it asks for.
  template <class Decide>
  void Answer(LoopInstance& loop, Decide&& decide);
  // Sets *flag (when given) and wakes the thread in Run().
  void Raise(bool* flag);
  void Serve();
  // Hot standbys: each follower whose awaited answer is overdue at @p now takes over and its
  // answer is published; returns the next deadline of those that still wait.
  std::optional<Clock::time_point> TakeOverOverdue(Clock::time_point now);
  bool AllAnswered() const;
  void RunClock();

  const ApplicationSettings settings_;
  std::vector<std::unique_ptr<LoopInstance>> loops_;  // sorted by loop id
  ControllerPort& port_;
  std::atomic<Clock::rep> last_measurement_{0};  // steady_clock ticks; 0: none yet
  // The one event the thread in Run() sleeps on, and the clock's stop; guarded by mutex_.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable clock_wake_;
  bool stop_requested_ = false;
  bool checkpoints_queued_ = false;
  bool samples_reached_ = false;
  bool silence_armed_ = false;   // a loop has a new moment to fall silent at (SilenceWatch)
  bool takeover_armed_ = false;  // a hot standby awaits an answer of the primary
  bool clock_running_ = true;
  std::atomic<bool> refused_{false};
  std::atomic<Clock::rep> listen_until_{0};  // steady_clock ticks: no answer before
};

}  // namespace neurodmc::controller
