#pragma once

// An unsecured participant on a secured loop's domain: it subscribes to every topic and
// counts what it hears, and (when told to) keeps publishing controls, set points and
// operator commands for the loop, as an attacker on the plant network would.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"

namespace neurodmc::testing {

class Intruder {
 public:
  // What it writes: values no run of the loop has (Wood-Berry's MVs are near 2 lb/min, its
  // set points 96 and 0.5 mol%), so that a log that holds one proves it got in.
  static constexpr double kInjectedControl = 10.0;
  static constexpr double kInjectedSetPoint = 42.25;

  Intruder(int domain, std::string loop_id, bool inject)
      : loop_id_(std::move(loop_id)),
        participant_(domain,
                     [] {
                       dds::ParticipantOptions options;
                       options.profile = dds::kParticipantUdpProfile;
                       return options;
                     }()),
        measurements_(participant_, Counting<neurodmc::Measurement>()),
        disturbances_(participant_, Counting<neurodmc::Disturbance>()),
        statuses_(participant_, Counting<neurodmc::ControllerStatus>()) {
    // A reader of the topics it writes would hear itself: it listens to those only when
    // it does not write.
    if (inject) {
      control_writer_.emplace(participant_);
      set_point_writer_.emplace(participant_);
      command_writer_.emplace(participant_);
    } else {
      controls_.emplace(participant_, Counting<neurodmc::ControlAction>());
      set_points_.emplace(participant_, Counting<neurodmc::SetPoint>());
    }
    worker_ = std::thread([this] { Run(); });
  }
  ~Intruder() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    stopped_.notify_all();
    if (worker_.joinable()) worker_.join();
  }
  Intruder(const Intruder&) = delete;
  Intruder& operator=(const Intruder&) = delete;

  // Every sample of any loop it received, on the topics the loop's processes publish (but
  // those it writes itself).
  long heard() const { return heard_; }
  // The most endpoints its readers and writers were paired with at once while it ran (0:
  // no secured one would talk to it).
  int peak_matched() const { return peak_matched_; }
  // The samples it wrote (injecting).
  long injected() const { return injected_; }

 private:
  int Matched() const {
    int n = measurements_.matched_writers() + disturbances_.matched_writers() +
            statuses_.matched_writers();
    if (controls_) n += controls_->matched_writers() + set_points_->matched_writers();
    if (control_writer_) {
      n += control_writer_->matched_readers() + set_point_writer_->matched_readers() +
           command_writer_->matched_readers();
    }
    return n;
  }

  template <class T>
  dds::ReaderOptions<T> Counting() {
    dds::ReaderOptions<T> options;
    options.on_sample = [this](const T&, const auto&) { ++heard_; };
    return options;
  }

  // Every 5 ms: notes its matches, and (injecting) writes a control far from any the
  // controller would send, for the samples ahead, a set point far off, and learning off,
  // manual or a reset: each would change the run's numbers.
  void Run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (unsigned long long k = 0; !stop_; ++k) {
      peak_matched_ = std::max(peak_matched_.load(), Matched());
      // A pace, not a wait for an event: the attack goes on until the test ends it.
      if (!control_writer_) {
        stopped_.wait_for(lock, std::chrono::milliseconds(5), [this] { return stop_; });
        continue;
      }
      neurodmc::ControlAction control;
      control.loop_id(loop_id_);
      control.sequence_number(k);
      control.u({kInjectedControl, -kInjectedControl});
      control.u_dmc({0.0, 0.0});
      control.u_network({0.0, 0.0});
      neurodmc::SetPoint set_point;
      set_point.loop_id(loop_id_);
      set_point.values({kInjectedSetPoint, 4.25});
      neurodmc::OperatorCommand command;
      command.loop_id(loop_id_);
      command.id(k + 1);
      command.command(k % 3 == 0   ? neurodmc::LEARNING_OFF
                      : k % 3 == 1 ? neurodmc::MANUAL
                                   : neurodmc::RESET_WEIGHTS);
      if (control_writer_->Write(control)) ++injected_;
      if (set_point_writer_->Write(set_point)) ++injected_;
      if (command_writer_->Write(command)) ++injected_;
      // A pace, not a wait for an event: the attack goes on until the test ends it.
      stopped_.wait_for(lock, std::chrono::milliseconds(5), [this] { return stop_; });
    }
  }

  const std::string loop_id_;
  dds::Participant participant_;
  std::atomic<long> heard_{0};
  std::atomic<long> injected_{0};
  std::atomic<int> peak_matched_{0};
  dds::TypedReader<neurodmc::Measurement> measurements_;
  dds::TypedReader<neurodmc::Disturbance> disturbances_;
  dds::TypedReader<neurodmc::ControllerStatus> statuses_;
  std::optional<dds::TypedReader<neurodmc::ControlAction>> controls_;
  std::optional<dds::TypedReader<neurodmc::SetPoint>> set_points_;
  std::optional<dds::TypedWriter<neurodmc::ControlAction>> control_writer_;
  std::optional<dds::TypedWriter<neurodmc::SetPoint>> set_point_writer_;
  std::optional<dds::TypedWriter<neurodmc::OperatorCommand>> command_writer_;
  std::mutex mutex_;
  std::condition_variable stopped_;
  bool stop_ = false;  // guarded by mutex_
  std::thread worker_;
};

}  // namespace neurodmc::testing
