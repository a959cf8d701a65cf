#include "controller/app/controller_application.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <thread>
#include <utility>

namespace neurodmc::controller {
namespace {

// The main thread looks for silent loops at most ten times a second, however many loops.
constexpr std::chrono::milliseconds kSilenceCheckInterval{100};

// Seconds on the steady clock: the controller's clock for the ages of clocked inputs.
double SteadySeconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// One report per thread, reused: after its first answers nothing allocates. A transport
// that calls from several threads gets one for each.
LoopReport& ThreadReport() {
  thread_local LoopReport report;
  return report;
}

}  // namespace

ControllerApplication::ControllerApplication(ApplicationSettings settings,
                                             std::vector<std::unique_ptr<LoopInstance>> loops,
                                             ControllerPort& port)
    : settings_(std::move(settings)), loops_(std::move(loops)), port_(port) {
  if (loops_.empty()) throw std::invalid_argument("a controller application needs a loop");
  std::sort(loops_.begin(), loops_.end(),
            [](const auto& a, const auto& b) { return a->loop_id() < b->loop_id(); });
  const auto twice =
      std::adjacent_find(loops_.begin(), loops_.end(),
                         [](const auto& a, const auto& b) { return a->loop_id() == b->loop_id(); });
  if (twice != loops_.end()) {
    throw std::invalid_argument("loop '" + (*twice)->loop_id() + "' is given twice");
  }
}

void ControllerApplication::Run() {
  listen_until_.store((Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(settings_.listen_s)))
                          .time_since_epoch()
                          .count());
  port_.Open(this);
  spdlog::info(
      "{} loop(s){}{}: waiting for measurements", loops_.size(),
      settings_.where.empty() ? "" : " " + settings_.where,
      settings_.period_s > 0.0 ? fmt::format(", clocked every {:.6g} s", settings_.period_s) : "");
  std::thread clock;
  if (settings_.period_s > 0.0) clock = std::thread([this] { RunClock(); });
  Serve();
  // No periodic checkpoint from here on: the exit checkpoint follows.
  for (auto& loop : loops_) loop->StopCheckpoints();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clock_running_ = false;
  }
  clock_wake_.notify_all();
  if (clock.joinable()) clock.join();
  // Then the transport, so that no callback runs while we checkpoint and exit.
  port_.Close();
  if (!port_.Flush(std::chrono::seconds(5))) {
    spdlog::warn("not every sample was acknowledged before exit");
  }
  for (auto& loop : loops_) loop->SaveAtExit();
}

void ControllerApplication::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
  }
  wake_.notify_all();
}

// The thread in Run(): sleeps until an event, writes the checkpoints queued, and returns
// when it is time to stop.
void ControllerApplication::Serve() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_requested_) {
    if (checkpoints_queued_) {
      checkpoints_queued_ = false;
      lock.unlock();
      for (auto& loop : loops_) {
        while (loop->SavePendingCheckpoint()) {
        }
      }
      lock.lock();
      continue;
    }
    if (samples_reached_) {
      samples_reached_ = false;
      lock.unlock();
      const bool done = AllAnswered();
      lock.lock();
      if (done) return;
      continue;
    }
    // A silent loop is looked for here, not by a DDS deadline (SilenceWatch): at the earliest
    // moment a loop could have fallen silent, and no sooner than kSilenceCheckInterval.
    silence_armed_ = false;  // an arrival that arms a loop from here on is seen below
    // The same for a hot standby's takeover deadline; under the lock (ThreadSanitizer found
    // it cleared after the unlock, racing with Raise on the transport's thread).
    takeover_armed_ = false;
    lock.unlock();
    const Clock::time_point now = Clock::now();
    std::optional<Clock::time_point> wake_at;
    for (auto& loop : loops_) {
      const std::optional<Clock::time_point> at = loop->CheckSilence(now);
      if (at && (!wake_at || *at < *wake_at)) wake_at = *at;
    }
    if (wake_at) wake_at = std::max(*wake_at, now + kSilenceCheckInterval);
    // A hot standby's takeover, at its deadline exactly (not held to the silence's interval).
    if (const std::optional<Clock::time_point> at = TakeOverOverdue(now)) {
      if (!wake_at || *at < *wake_at) wake_at = *at;
    }
    lock.lock();
    if (stop_requested_ || checkpoints_queued_ || samples_reached_ || silence_armed_ ||
        takeover_armed_) {
      continue;
    }
    const Clock::rep last = last_measurement_.load();
    if (settings_.idle_exit_s > 0.0 && last != 0) {
      const Clock::time_point deadline = Clock::time_point(Clock::duration(last)) +
                                         std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(settings_.idle_exit_s));
      if (now >= deadline) {
        spdlog::info("no measurement for {} s: stopping", settings_.idle_exit_s);
        return;
      }
      if (!wake_at || deadline < *wake_at) wake_at = deadline;
    }
    if (wake_at) {
      wake_.wait_until(lock, *wake_at);
    } else {
      wake_.wait(lock);
    }
  }
}

std::optional<ControllerApplication::Clock::time_point> ControllerApplication::TakeOverOverdue(
    Clock::time_point now) {
  std::optional<Clock::time_point> next;
  for (auto& loop : loops_) {
    if (!loop->standby()) continue;
    LoopReport& report = ThreadReport();
    if (loop->TakeOverIfOverdue(now, &report)) {
      port_.Publish(report);
      continue;
    }
    const std::optional<Clock::time_point> at = loop->takeover_deadline();
    if (at && (!next || *at < *next)) next = *at;
  }
  return next;
}

bool ControllerApplication::AllAnswered() const {
  return std::all_of(loops_.begin(), loops_.end(),
                     [&](const auto& loop) { return loop->handled() >= settings_.samples; });
}

void ControllerApplication::Raise(bool* flag) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (flag != nullptr) *flag = true;
  }
  wake_.notify_all();
}

LoopInstance* ControllerApplication::Find(std::string_view loop_id) const {
  const auto at = std::lower_bound(loops_.begin(), loops_.end(), loop_id,
                                   [](const auto& loop, std::string_view key) {
                                     return std::string_view(loop->loop_id()) < key;
                                   });
  return at != loops_.end() && (*at)->loop_id() == loop_id ? at->get() : nullptr;
}

template <class Decide>
void ControllerApplication::Answer(LoopInstance& loop, Decide&& decide) {
  // A hot standby steps every sample (from the first, so that it stays in step with the
  // primary), listening or not; a loop another controller drives answers nothing.
  if (!loop.standby()) {
    if (!loop.drives()) return;
    // Still listening for another controller of the loop (a plant re-offers its sample 0).
    if (Listening()) return;
  }
  LoopReport& report = ThreadReport();
  if (!decide(&report)) return;
  if (!report.follows) {
    port_.Publish(report);
  } else if (report.awaits_driver) {
    Raise(&takeover_armed_);  // the thread in Run() watches the deadline
  }
  loop.PrepareNextSample();
  if (report.checkpoint_due) {
    loop.QueueCheckpoint();
    Raise(&checkpoints_queued_);
  }
  // Each loop passes --samples once: only then is it worth looking at all of them.
  if (settings_.samples > 0 && report.handled == settings_.samples) Raise(&samples_reached_);
}

void ControllerApplication::OnMeasurement(std::string_view loop_id, std::uint64_t sequence_number,
                                          double sample_time,
                                          const Eigen::Ref<const Eigen::VectorXd>& values,
                                          const Eigen::Ref<const Eigen::VectorXd>& applied_u) {
  LoopInstance* loop = Find(loop_id);
  if (loop == nullptr) return;
  const Clock::time_point now = Clock::now();
  // Once per silence (or start): the thread in Run() has a new moment to look at.
  if (loop->NoteArrival(now)) Raise(&silence_armed_);
  // The first one starts the idle deadline, which the thread in Run() may be asleep without.
  if (last_measurement_.exchange(now.time_since_epoch().count()) == 0 &&
      settings_.idle_exit_s > 0.0) {
    Raise(nullptr);
  }
  if (loop->drives() && Listening()) {
    loop->NoteListening(sequence_number);  // the newest offered now: older ones are stale
    return;
  }
  Answer(*loop, [&](LoopReport* report) {
    return loop->OnMeasurement(sequence_number, sample_time, values, applied_u, SteadySeconds(now),
                               report);
  });
}

void ControllerApplication::OnDisturbance(std::string_view loop_id, std::uint64_t sequence_number,
                                          const Eigen::Ref<const Eigen::VectorXd>& values) {
  LoopInstance* loop = Find(loop_id);
  if (loop == nullptr) return;
  const double now_s = SteadySeconds(Clock::now());
  Answer(*loop, [&](LoopReport* report) {
    return loop->OnDisturbance(sequence_number, values, now_s, report);
  });
}

void ControllerApplication::OnSetPoint(std::string_view loop_id,
                                       const Eigen::Ref<const Eigen::VectorXd>& values) {
  LoopInstance* loop = Find(loop_id);
  if (loop != nullptr && !loop->OnSetPoint(values)) {
    spdlog::warn("loop '{}': set point rejected ({} values, or not all finite)", loop->loop_id(),
                 values.size());
  }
}

void ControllerApplication::OnCommand(std::string_view loop_id, const LoopCommand& command) {
  if (LoopInstance* loop = Find(loop_id)) loop->OnCommand(command);
}

void ControllerApplication::OnRunEnded(std::string_view loop_id) {
  if (LoopInstance* loop = Find(loop_id)) {
    loop->OnRunEnded();
    spdlog::info("loop '{}': the plant ended its run; ready for another (from sample 0)", loop_id);
  }
}

void ControllerApplication::OnOtherController(std::string_view loop_id,
                                              const OtherControllerStatus& other,
                                              const std::string& own) {
  LoopInstance* loop = Find(loop_id);
  if (loop == nullptr || !loop->OnOtherController(other, own)) return;
  for (const auto& each : loops_) {
    if (each->drives() || each->standby()) return;
  }
  refused_.store(true);
  Stop();
}

// Clocked mode: every loop once per period, on an absolute schedule (no drift). A period
// missed altogether (the machine stalled) is skipped, not run late in a burst.
void ControllerApplication::RunClock() {
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(settings_.period_s));
  Clock::time_point next = Clock::now() + period;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!clock_wake_.wait_until(lock, next, [&] { return !clock_running_; })) {
    lock.unlock();
    const double now_s = SteadySeconds(Clock::now());
    for (auto& loop : loops_) {
      Answer(*loop, [&](LoopReport* report) { return loop->Tick(now_s, report); });
    }
    next += period;
    while (next < Clock::now()) next += period;
    lock.lock();
  }
}

}  // namespace neurodmc::controller
