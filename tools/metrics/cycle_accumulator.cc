#include "tools/metrics/cycle_accumulator.h"

namespace neurodmc::metrics {

CycleAccumulator::CycleAccumulator(int num_outputs, int num_inputs, double sample_time)
    : sample_time_(sample_time),
      ise_(Eigen::VectorXd::Zero(num_outputs)),
      dud_squares_(Eigen::VectorXd::Zero(num_inputs)) {}

void CycleAccumulator::Add(const Eigen::Ref<const Eigen::VectorXd>& y,
                           const Eigen::Ref<const Eigen::VectorXd>& r,
                           const Eigen::Ref<const Eigen::VectorXd>& delta_u_disturbance) {
  ise_ += sample_time_ * (r - y).array().square().matrix();
  dud_squares_ += delta_u_disturbance.array().square().matrix();
  ++samples_;
}

CycleStats CycleAccumulator::Stats() const {
  CycleStats stats{ise_, dud_squares_};
  if (samples_ > 0) stats.dud_rms = (dud_squares_ / samples_).array().sqrt().matrix();
  return stats;
}

void CycleAccumulator::Reset() {
  ise_.setZero();
  dud_squares_.setZero();
  samples_ = 0;
}

}  // namespace neurodmc::metrics
