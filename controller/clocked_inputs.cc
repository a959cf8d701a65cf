#include "controller/clocked_inputs.h"

#include <cmath>
#include <stdexcept>

namespace neurodmc::controller {

ClockedInputs::ClockedInputs(int num_outputs, int num_disturbances, double max_measurement_age_s,
                             double max_disturbance_age_s)
    : ny_(num_outputs),
      nd_(num_disturbances),
      max_measurement_age_s_(max_measurement_age_s),
      max_disturbance_age_s_(max_disturbance_age_s) {
  if (!(max_measurement_age_s > 0.0) || !(max_disturbance_age_s > 0.0)) {
    throw std::invalid_argument("the age limits must be positive");
  }
}

Rejection ClockedInputs::Keep(std::uint64_t sequence_number, double sample_time,
                              const Eigen::Ref<const Eigen::VectorXd>& values, double now_s,
                              int size, std::optional<LatestSample>* slot) {
  if (values.size() != size) return Rejection::kWrongLength;
  // A tick echoes the measurement's sample time: a non-finite one must not be kept.
  if (!values.allFinite() || !std::isfinite(sample_time)) return Rejection::kNonFinite;
  if (*slot && sequence_number < (*slot)->sequence_number) return Rejection::kOutOfOrder;
  if (!*slot) *slot = LatestSample{0, 0.0, Eigen::VectorXd(size), 0.0};  // allocates once
  LatestSample& kept = **slot;
  kept.sequence_number = sequence_number;
  kept.sample_time = sample_time;
  kept.values = values;
  kept.arrived_s = now_s;
  return Rejection::kNone;
}

Rejection ClockedInputs::OnMeasurement(std::uint64_t sequence_number, double sample_time,
                                       const Eigen::Ref<const Eigen::VectorXd>& values,
                                       double now_s) {
  return Keep(sequence_number, sample_time, values, now_s, ny_, &measurement_);
}

Rejection ClockedInputs::OnDisturbance(std::uint64_t sequence_number,
                                       const Eigen::Ref<const Eigen::VectorXd>& values,
                                       double now_s) {
  return Keep(sequence_number, 0.0, values, now_s, nd_, &disturbance_);
}

Rejection ClockedInputs::Check(double now_s) const {
  if (!measurement_ || (nd_ > 0 && !disturbance_)) return Rejection::kMissing;
  if (now_s - measurement_->arrived_s > max_measurement_age_s_) return Rejection::kStale;
  if (nd_ > 0 && now_s - disturbance_->arrived_s > max_disturbance_age_s_) return Rejection::kStale;
  return Rejection::kNone;
}

}  // namespace neurodmc::controller
