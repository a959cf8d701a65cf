#include "tools/steptest/step_test_recorder.h"

#include <stdexcept>
#include <string>

namespace neurodmc::steptest {

namespace {
constexpr std::size_t kMaxEarlyDisturbances = 4096;
}

StepTestRecorder::StepTestRecorder(const controller::StepTestPlan& plan, int num_outputs,
                                   int num_disturbances, double sample_time)
    : plan_(plan), sample_time_(sample_time) {
  if (num_outputs < 1 || num_disturbances < 0 || !(sample_time > 0.0)) {
    throw std::invalid_argument(
        "step-test recorder: need ≥ 1 output, ≥ 0 disturbances and a "
        "sample time > 0, got " +
        std::to_string(num_outputs) + ", " + std::to_string(num_disturbances) + ", " +
        std::to_string(sample_time));
  }
  const int samples = plan.total_samples();
  outputs_.resize(samples, num_outputs);
  disturbances_values_.resize(samples, num_disturbances);
  have_output_.assign(static_cast<std::size_t>(samples), false);
  have_applied_.assign(static_cast<std::size_t>(samples), false);
  applied_ = Eigen::MatrixXd::Zero(samples, plan_.inputs().cols());
  have_disturbance_.assign(static_cast<std::size_t>(samples), num_disturbances == 0);
  written_.assign(static_cast<std::size_t>(samples), std::nan(""));
  stamped_.assign(static_cast<std::size_t>(samples), std::nan(""));
  if (num_disturbances == 0) disturbances_ = samples;
}

std::optional<StepTestRecorder::Answer> StepTestRecorder::OnMeasurement(
    std::uint64_t sequence, const Eigen::Ref<const Eigen::VectorXd>& values, Refusal* refusal,
    double source_time) {
  auto refuse = [&](Refusal why) {
    if (refusal) *refusal = why;
    return std::nullopt;
  };
  if (refusal) *refusal = Refusal::kNone;
  if (values.size() != outputs_.cols()) return refuse(Refusal::kWrongSize);
  if (!values.allFinite()) return refuse(Refusal::kNotFinite);
  if (!first_) {
    first_ = sequence;
    for (const auto& [early, d] : early_disturbances_) {
      if (early >= sequence) StoreDisturbance(static_cast<long>(early - sequence), d);
    }
    early_disturbances_.clear();
  }
  if (sequence < *first_) return refuse(Refusal::kBeforeStart);
  const long index = static_cast<long>(sequence - *first_);
  if (index < plan_.total_samples() && !have_output_[static_cast<std::size_t>(index)]) {
    outputs_.row(index) = values.transpose();
    have_output_[static_cast<std::size_t>(index)] = true;
    stamped_[static_cast<std::size_t>(index)] = source_time;
    ++measurements_;
  }
  return Answer{index, plan_.InputAt(index)};
}

bool StepTestRecorder::OnReadback(std::uint64_t sequence,
                                  const Eigen::Ref<const Eigen::VectorXd>& applied_u) {
  if (applied_u.size() != applied_.cols() || !applied_u.allFinite()) return false;
  if (!first_ || sequence <= *first_) return true;  // before the test's first interval
  const long row = static_cast<long>(sequence - *first_) - 1;
  if (row < plan_.total_samples() && !have_applied_[static_cast<std::size_t>(row)]) {
    applied_.row(row) = applied_u.transpose();
    have_applied_[static_cast<std::size_t>(row)] = true;
  }
  return true;
}

void StepTestRecorder::OnControlWritten(long index, double time) {
  if (index >= 0 && index < plan_.total_samples() &&
      std::isnan(written_[static_cast<std::size_t>(index)])) {
    written_[static_cast<std::size_t>(index)] = time;
  }
}

bool StepTestRecorder::OnDisturbance(std::uint64_t sequence,
                                     const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (values.size() != disturbances_values_.cols() || !values.allFinite()) return false;
  if (!first_) {
    if (early_disturbances_.size() < kMaxEarlyDisturbances) early_disturbances_[sequence] = values;
    return true;
  }
  if (sequence >= *first_) StoreDisturbance(static_cast<long>(sequence - *first_), values);
  return true;
}

bool StepTestRecorder::StoreDisturbance(long index,
                                        const Eigen::Ref<const Eigen::VectorXd>& values) {
  if (index >= plan_.total_samples() || have_disturbance_[static_cast<std::size_t>(index)]) {
    return false;
  }
  disturbances_values_.row(index) = values.transpose();
  have_disturbance_[static_cast<std::size_t>(index)] = true;
  ++disturbances_;
  return true;
}

bool StepTestRecorder::complete() const {
  return measurements_ == plan_.total_samples() && disturbances_ == plan_.total_samples();
}

controller::StepTestRecord StepTestRecorder::Record(long* late) const {
  if (!complete()) {
    throw std::logic_error("step-test record incomplete: " + std::to_string(measurements_) +
                           " measurements and " + std::to_string(disturbances_) +
                           " disturbances of " + std::to_string(plan_.total_samples()));
  }
  controller::StepTestRecord record;
  record.sample_time = sample_time_;
  record.inputs = plan_.inputs();
  long late_controls = 0;
  // Over [k, k+1) the plant applied the newest control written before it wrote y(k+1).
  for (long k = 0; k + 1 < plan_.total_samples(); ++k) {
    if (have_applied_[static_cast<std::size_t>(k)]) {  // the plant said what it applied
      const bool as_planned = applied_.row(k) == plan_.inputs().row(k);
      if (!as_planned) {
        ++late_controls;
        record.inputs.row(k) = applied_.row(k);
      }
      continue;
    }
    const double deadline = stamped_[static_cast<std::size_t>(k + 1)];
    if (std::isnan(deadline)) continue;
    long applied = k;
    while (applied >= 0 && !(written_[static_cast<std::size_t>(applied)] < deadline)) --applied;
    if (applied == k) continue;
    ++late_controls;
    record.inputs.row(k) = applied >= 0 ? Eigen::VectorXd(plan_.inputs().row(applied).transpose())
                                        : plan_.settings().base;
  }
  if (late) *late = late_controls;
  record.outputs = outputs_;
  record.disturbances = disturbances_values_;
  return record;
}

}  // namespace neurodmc::steptest
