#pragma once

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "controller/step_test_plan.h"
#include "tools/config/plant_file.h"
#include "tools/steptest/step_test_recorder.h"
#include "tools/steptest/step_test_report.h"
#include "tools/steptest/step_test_setup.h"

namespace neurodmc::steptest {

/// A step test between the DDS listeners, which hand it each sample and send the control it
/// answers with, and the main thread, which waits for the end: a StepTestRecorder under a
/// mutex, the progress log, and the reasons a test ends. No DDS here.
class StepTestSession {
 public:
  /// Where the plant is expected, for the messages.
  struct Peer {
    int domain = 0;
    std::string loop_id;
  };
  enum class End {
    kComplete,  ///< every sample of the plan is recorded
    kStopped,   ///< a stop request (SIGINT, SIGTERM) came first
    kFailed,    ///< a malformed sample: the test cannot go on
    kTimedOut,  ///< no measurement for the timeout
    kRunEnded,  ///< the plant ended its run before the plan's last sample
  };

  /// @p plan and @p plant must outlive the session.
  StepTestSession(const controller::StepTestPlan& plan, const config::PlantFile& plant, Peer peer);

  /// From a listener: records y(k) and returns the control to send; nothing for an old,
  /// re-offered sample (before the start) or for a malformed one, which fails the test.
  /// @p source_time: when the plant wrote it, in seconds (the clock of OnControlWritten).
  /// @p applied_u: its readback (empty: none), which the record keeps.
  std::optional<StepTestRecorder::Answer> OnMeasurement(
      std::uint64_t sequence, const Eigen::Ref<const Eigen::VectorXd>& values, double source_time,
      const Eigen::Ref<const Eigen::VectorXd>& applied_u = Eigen::VectorXd());
  /// From a listener: the control answering plan sample @p index left at @p time (seconds);
  /// logs the progress when a new segment of the plan begins.
  void OnControlWritten(long index, double time);
  /// From a listener: records d(k); a malformed one fails the test.
  void OnDisturbance(std::uint64_t sequence, const Eigen::Ref<const Eigen::VectorXd>& values);
  /// The plant announced the end of its run (idl/README.md).
  void OnRunEnded();

  /// Blocks until the test is complete, fails, @p stop_requested says so (asked every
  /// 100 ms), or no measurement came for @p timeout_seconds (then it says so in the log).
  End Wait(double timeout_seconds, const std::function<bool()>& stop_requested);
  /// The exit code of an end (kExitOk only for kComplete); logs where a stopped test stood.
  int ExitCode(End end) const;

  /// Seconds from the first measurement to the end of Wait (0 if none came).
  double wall_seconds() const { return wall_seconds_; }
  /// The recorder; read it only once no listener runs any more.
  const StepTestRecorder& recorder() const { return recorder_; }
  /// What the report says of the test so far (model_csv and late_controls left empty).
  StepTestSummary Summary(const StepTestSetup& setup) const;

 private:
  using Clock = std::chrono::steady_clock;

  const controller::StepTestPlan& plan_;
  const config::PlantFile& plant_;
  const Peer peer_;
  const std::vector<std::string> input_names_;
  mutable std::mutex mutex_;  // guards recorder_, last_sample_, first_sample_
  std::condition_variable changed_;
  StepTestRecorder recorder_;
  Clock::time_point last_sample_;
  std::optional<Clock::time_point> first_sample_;
  std::atomic<bool> failed_{false};
  std::optional<Clock::time_point> run_ended_;  // under mutex_
  std::atomic<int> logged_segment_{-1};
  double wall_seconds_ = 0.0;
};

}  // namespace neurodmc::steptest
