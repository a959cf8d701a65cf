#include "tools/steptest/step_test_session.h"

#include <spdlog/spdlog.h>

#include <utility>

#include "tools/process/process_support.h"

namespace neurodmc::steptest {

StepTestSession::StepTestSession(const controller::StepTestPlan& plan,
                                 const config::PlantFile& plant, Peer peer)
    : plan_(plan),
      plant_(plant),
      peer_(std::move(peer)),
      input_names_(SignalNames(plant.inputs)),
      recorder_(plan, plant.num_outputs(), plant.num_disturbances(), plant.sample_time),
      last_sample_(Clock::now()) {}

std::optional<StepTestRecorder::Answer> StepTestSession::OnMeasurement(
    std::uint64_t sequence, const Eigen::Ref<const Eigen::VectorXd>& values, double source_time,
    const Eigen::Ref<const Eigen::VectorXd>& applied_u) {
  std::optional<StepTestRecorder::Answer> answer;
  StepTestRecorder::Refusal refusal = StepTestRecorder::Refusal::kNone;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    answer = recorder_.OnMeasurement(sequence, values, &refusal, source_time);
    if (answer && applied_u.size() > 0 && !recorder_.OnReadback(sequence, applied_u)) {
      spdlog::warn("measurement {}: a readback of {} values ignored (need {} finite ones)",
                   sequence, applied_u.size(), plant_.num_inputs());
    }
    last_sample_ = Clock::now();
    if (!first_sample_) first_sample_ = last_sample_;
  }
  changed_.notify_all();
  if (!answer && refusal != StepTestRecorder::Refusal::kBeforeStart) {
    spdlog::error(
        "measurement {} is malformed ({} values, need {} finite ones): the test cannot go on",
        sequence, values.size(), plant_.num_outputs());
    failed_.store(true);
    changed_.notify_all();
  }
  return answer;
}

void StepTestSession::OnControlWritten(long index, double time) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    recorder_.OnControlWritten(index, time);
  }
  const int samples = plan_.total_samples();
  if (index >= samples) return;
  const controller::StepTestSegment& segment = plan_.SegmentAt(index);
  const int number = static_cast<int>(&segment - plan_.segments().data());
  int previous = logged_segment_.load();
  while (number > previous && !logged_segment_.compare_exchange_weak(previous, number)) {
  }
  if (number > previous) {
    spdlog::info("sample {}/{} ({:.0f} %): {}", index, samples, 100.0 * index / samples,
                 plan_.Describe(segment, input_names_));
  }
}

void StepTestSession::OnDisturbance(std::uint64_t sequence,
                                    const Eigen::Ref<const Eigen::VectorXd>& values) {
  bool good = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    good = recorder_.OnDisturbance(sequence, values);
  }
  if (!good) {
    spdlog::error(
        "disturbance {} is malformed ({} values, need {} finite ones): the test cannot go on",
        sequence, values.size(), plant_.num_disturbances());
    failed_.store(true);
  }
  changed_.notify_all();
}

void StepTestSession::OnRunEnded() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!run_ended_) run_ended_ = Clock::now();
  }
  changed_.notify_all();
}

StepTestSession::End StepTestSession::Wait(double timeout_seconds,
                                           const std::function<bool()>& stop_requested) {
  const auto timeout =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_seconds));
  // The end of the run comes after the last measurement; a disturbance (another writer) may
  // still be on its way for a moment.
  constexpr auto kAfterTheEnd = std::chrono::seconds(2);
  bool timed_out = false;
  bool run_ended = false;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!recorder_.complete()) {
    if (stop_requested() || failed_.load()) break;
    if (run_ended_ && Clock::now() - *run_ended_ > kAfterTheEnd) {
      spdlog::error(
          "the plant ended its run at sample {} of the {} this step test needs (run "
          "neurodmc-plant for at least {} samples on domain {}, loop '{}')",
          recorder_.measurements(), plan_.total_samples(), plan_.total_samples(), peer_.domain,
          peer_.loop_id);
      run_ended = true;
      break;
    }
    if (Clock::now() - last_sample_ > timeout) {
      spdlog::error(
          "no measurement for {} s, at sample {} of {} (is neurodmc-plant running for at least "
          "{} samples on domain {}, loop '{}'?)",
          timeout_seconds, recorder_.measurements(), plan_.total_samples(), plan_.total_samples(),
          peer_.domain, peer_.loop_id);
      timed_out = true;
      break;
    }
    changed_.wait_for(lock, std::chrono::milliseconds(100));
  }
  wall_seconds_ =
      first_sample_ ? std::chrono::duration<double>(Clock::now() - *first_sample_).count() : 0.0;
  if (failed_.load()) return End::kFailed;
  if (timed_out) return End::kTimedOut;
  if (run_ended) return End::kRunEnded;
  return recorder_.complete() ? End::kComplete : End::kStopped;
}

int StepTestSession::ExitCode(End end) const {
  switch (end) {
    case End::kComplete:
      return process::kExitOk;
    case End::kTimedOut:
      return process::kExitTimeout;
    case End::kStopped: {
      std::lock_guard<std::mutex> lock(mutex_);
      spdlog::info("stopped at sample {} of {}: nothing written", recorder_.measurements(),
                   plan_.total_samples());
      return process::kExitFailure;
    }
    case End::kFailed:
    case End::kRunEnded:
      break;
  }
  return process::kExitFailure;
}

StepTestSummary StepTestSession::Summary(const StepTestSetup& setup) const {
  StepTestSummary summary;
  summary.plant = plant_.name;
  summary.time_unit = plant_.time_unit;
  summary.loop_id = peer_.loop_id;
  summary.domain = peer_.domain;
  summary.outputs = SignalNames(plant_.outputs);
  summary.inputs = input_names_;
  summary.disturbances = SignalNames(plant_.disturbances);
  summary.plan = setup.plan;
  summary.identification = setup.identification;
  summary.samples = plan_.total_samples();
  std::lock_guard<std::mutex> lock(mutex_);
  summary.first_sequence = recorder_.first_sequence().value_or(0);
  summary.wall_seconds = wall_seconds_;
  return summary;
}

}  // namespace neurodmc::steptest
