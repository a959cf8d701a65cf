#pragma once

// Helpers shared by the controller application's tests: Wood-Berry loops, a fake port that
// records what the application publishes, and a folder of its own for the weight files.

#include <unistd.h>

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "controller/app/controller_port.h"
#include "controller/app/loop_instance.h"
#include "controller/clocked_inputs.h"
#include "controller/controller_node.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/test_folder.h"

namespace neurodmc::testing {

inline const Eigen::VectorXd kFixedDisturbance = Eigen::VectorXd::Constant(1, 0.3);
inline const Eigen::VectorXd kFixedMeasurement = Eigen::Vector2d(0.1, -0.2);
// A measurement without applied-MV readback.
inline const Eigen::VectorXd kNoReadback;

struct TestLoopOptions {
  std::string checkpoint;  // empty: none
  int checkpoint_every = 0;
  bool learning = true;
  std::optional<double> clocked_max_age_s;  // set: clocked, with this age limit
  bool standby = false;
  std::chrono::milliseconds takeover_timeout{50};  // a standby's wait for the primary
};
inline TestLoopOptions Clocked(double max_age_s) {
  TestLoopOptions options;
  options.clocked_max_age_s = max_age_s;
  return options;
}
inline TestLoopOptions Checkpointed(std::string file, int every) {
  TestLoopOptions options;
  options.checkpoint = std::move(file);
  options.checkpoint_every = every;
  return options;
}

// A Wood-Berry loop (DMC + the seeded 4-10-2 network), triggered unless asked otherwise.
inline std::unique_ptr<controller::LoopInstance> MakeTestLoop(const std::string& loop_id,
                                                              const TestLoopOptions& options = {}) {
  std::optional<controller::ClockedInputs> clocked;
  if (options.clocked_max_age_s) {
    clocked.emplace(2, 1, *options.clocked_max_age_s, *options.clocked_max_age_s);
  }
  controller::LoopSettings settings{
      loop_id, options.checkpoint,      options.checkpoint_every, 1, 0.01, options.standby, {},
      {},      options.takeover_timeout};
  return std::make_unique<controller::LoopInstance>(
      std::move(settings), controller::ControllerNode(WoodBerryNeuralDmc(true), options.learning),
      std::move(clocked));
}

// A status of another controller of a loop, as the port hands it over.
inline controller::OtherControllerStatus OtherStatus(std::string writer, std::uint64_t samples,
                                                     std::uint64_t sequence_number = 0,
                                                     std::uint32_t drive_term = 0) {
  controller::OtherControllerStatus status;
  status.writer = std::move(writer);
  status.samples = samples;
  status.sequence_number = sequence_number;
  status.drive_term = drive_term;
  return status;
}

// A report as published, with its loop id kept (the report's own points into the loop).
struct Published {
  std::string loop_id;
  controller::LoopReport report;
};

// Records every answer; hands the test the receiver the application opened it with.
class FakePort : public controller::ControllerPort {
 public:
  void Open(Receiver* receiver) override {
    std::lock_guard<std::mutex> lock(mutex_);
    receiver_ = receiver;
    ++opened_;
    changed_.notify_all();
  }
  void Close() override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++closed_;
    changed_.notify_all();
  }
  void Publish(const controller::LoopReport& report) override {
    std::lock_guard<std::mutex> lock(mutex_);
    published_.push_back({std::string(report.loop_id), report});
    changed_.notify_all();
  }
  bool Flush(std::chrono::nanoseconds) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++flushed_;
    return true;
  }

  // The receiver, once the application has opened the port (nullptr on a timeout).
  Receiver* WaitForOpen(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return opened_ > 0; });
    return receiver_;
  }
  // Waits until some published answer satisfies @p match; returns it.
  std::optional<Published> WaitFor(const std::function<bool(const Published&)>& match,
                                   std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<Published> found;
    changed_.wait_for(lock, timeout, [&] {
      for (const Published& p : published_) {
        if (match(p)) {
          found = p;
          return true;
        }
      }
      return false;
    });
    return found;
  }
  std::vector<Published> published() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return published_;
  }
  int opened() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return opened_;
  }
  int closed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_;
  }
  int flushed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return flushed_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  Receiver* receiver_ = nullptr;
  int opened_ = 0;
  int closed_ = 0;
  int flushed_ = 0;
  std::vector<Published> published_;
};

// Sends measurement k and its disturbance of loop @p loop_id through @p receiver.
inline void SendPair(controller::ControllerPort::Receiver& receiver, const std::string& loop_id,
                     std::uint64_t k) {
  receiver.OnDisturbance(loop_id, k, kFixedDisturbance);
  receiver.OnMeasurement(loop_id, k, 3.0 * static_cast<double>(k), kFixedMeasurement, kNoReadback);
}

}  // namespace neurodmc::testing
