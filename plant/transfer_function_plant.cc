#include "plant/transfer_function_plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::plant {

TransferFunctionPlant::TransferFunctionPlant(TransferFunctionMatrix model, double sample_time)
    : model_(std::move(model)), sample_time_(sample_time) {
  if (!std::isfinite(sample_time) || sample_time <= 0.0) {
    throw std::invalid_argument("sample time must be finite and > 0, got " +
                                std::to_string(sample_time));
  }
  int longest_delay = 0;
  for (int row = 0; row < model_.num_outputs(); ++row) {
    for (int column = 0; column < model_.num_columns(); ++column) {
      const FirstOrderDeadTime& e = model_.at(row, column);
      if (e.gain == 0.0) continue;  // no coupling: nothing to simulate
      const double delay = e.dead_time / sample_time_;
      int m = static_cast<int>(std::floor(delay));
      double f = delay - m;
      if (f > 1.0 - 1e-12) {  // a whole number of samples, up to rounding
        ++m;
        f = 0.0;
      }
      const double a = std::exp(-sample_time_ / e.time_constant);
      const double late = std::exp(-(1.0 - f) * sample_time_ / e.time_constant);
      Element element{row, column, m, a,
                      // K(e^{−(1−f)T/τ} − e^{−T/τ}) = −K e^{−(1−f)T/τ} expm1(−fT/τ)
                      -e.gain * late * std::expm1(-f * sample_time_ / e.time_constant),
                      -e.gain * std::expm1(-(1.0 - f) * sample_time_ / e.time_constant)};
      elements_.push_back(element);
      longest_delay = std::max(longest_delay, m);
    }
  }
  history_ = Eigen::MatrixXd::Zero(model_.num_columns(), longest_delay + 2);
  output_ = Eigen::VectorXd::Zero(model_.num_outputs());
}

AdvanceStatus TransferFunctionPlant::Advance(const Eigen::Ref<const Eigen::VectorXd>& u,
                                             const Eigen::Ref<const Eigen::VectorXd>& d) {
  if (u.size() != num_inputs() || d.size() != num_disturbances()) {
    return AdvanceStatus::kBadInputSize;
  }
  if (!u.allFinite() || !d.allFinite()) return AdvanceStatus::kNonFiniteInput;

  const int length = static_cast<int>(history_.cols());
  newest_ = (newest_ + 1) % length;
  history_.col(newest_).head(num_inputs()) = u;
  history_.col(newest_).tail(num_disturbances()) = d;
  auto held = [&](int column, int samples_ago) {
    return history_(column, (newest_ - samples_ago + length) % length);
  };

  output_.setZero();
  for (Element& e : elements_) {
    e.state = e.a * e.state + e.b_old * held(e.column, e.delay_samples + 1) +
              e.b_new * held(e.column, e.delay_samples);
    output_(e.output) += e.state;
  }
  return AdvanceStatus::kOk;
}

void TransferFunctionPlant::Reset() {
  for (Element& e : elements_) e.state = 0.0;
  history_.setZero();
  newest_ = 0;
  output_.setZero();
}

}  // namespace neurodmc::plant
