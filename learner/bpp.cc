#include "learner/bpp.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "learner/demand.h"

namespace neurodmc::learner {

Bpp::Bpp(BppSpec spec) : spec_(std::move(spec)) {
  const std::vector<int>& delays = spec_.delays;
  if (delays.empty()) throw std::invalid_argument("Bpp: delays must not be empty");
  if (delays.front() < 0) {
    throw std::invalid_argument("Bpp: delays[0] must be >= 0, got " +
                                std::to_string(delays.front()));
  }
  for (std::size_t n = 1; n < delays.size(); ++n) {
    if (delays[n] <= delays[n - 1]) {
      throw std::invalid_argument("Bpp: delays must be strictly rising, got delays[" +
                                  std::to_string(n - 1) + "] = " + std::to_string(delays[n - 1]) +
                                  " and delays[" + std::to_string(n) +
                                  "] = " + std::to_string(delays[n]));
    }
  }
  const Eigen::VectorXd& scale = spec_.disturbance_scale;
  if (scale.size() == 0) throw std::invalid_argument("Bpp: disturbance_scale must not be empty");
  for (Eigen::Index i = 0; i < scale.size(); ++i) {
    if (!(scale[i] > 0.0) || !std::isfinite(scale[i])) {
      throw std::invalid_argument("Bpp: disturbance_scale[" + std::to_string(i) +
                                  "] must be finite and > 0, got " + std::to_string(scale[i]));
    }
  }
  if (spec_.lookback < 0) {
    throw std::invalid_argument("Bpp: lookback must be >= 0, got " +
                                std::to_string(spec_.lookback));
  }
  // The ring keeps D(k) .. D(k − max delay − lookback).
  history_ = Eigen::MatrixXd::Zero(scale.size(), delays.back() + 1 + spec_.lookback);
  input_ = Eigen::VectorXd::Zero(scale.size() * static_cast<Eigen::Index>(delays.size()));
}

void Bpp::Push(const Eigen::Ref<const Eigen::VectorXd>& disturbance) {
  Demand(disturbance.size() == history_.rows(), "disturbance.size() == num_disturbances()");
  const int ring = static_cast<int>(history_.cols());
  newest_ = (newest_ + 1) % ring;
  history_.col(newest_) = disturbance;
  PastInput(0, input_);
}

void Bpp::PastInput(int samples_ago, Eigen::Ref<Eigen::VectorXd> input) const {
  Demand(samples_ago >= 0 && samples_ago <= spec_.lookback, "0 <= samples_ago <= lookback");
  Demand(input.size() == input_.size(), "input.size() == input_size()");
  const int ring = static_cast<int>(history_.cols());
  const int num_delays = static_cast<int>(spec_.delays.size());
  // Disturbance outer, delay inner: input[i·num_delays + n] = D_i(k − j − delays[n]) / scale_i.
  for (Eigen::Index i = 0; i < history_.rows(); ++i) {
    const double scale = spec_.disturbance_scale[i];
    for (int n = 0; n < num_delays; ++n) {
      const int column = (newest_ - spec_.delays[n] - samples_ago + 2 * ring) % ring;
      input[i * num_delays + n] = history_(i, column) / scale;
    }
    if (spec_.differences) {
      for (int n = num_delays - 1; n > 0; --n) {
        input[i * num_delays + n] = input[i * num_delays + n - 1] - input[i * num_delays + n];
      }
    }
  }
}

void Bpp::Restore(const BppMemory& memory) {
  if (memory.history.rows() != history_.rows() || memory.history.cols() != history_.cols() ||
      memory.input.size() != input_.size() || memory.newest < 0 ||
      memory.newest >= history_.cols() || !memory.history.allFinite() ||
      !memory.input.allFinite()) {
    throw std::invalid_argument("Bpp: the memory to restore does not fit this BPP");
  }
  history_ = memory.history;
  newest_ = memory.newest;
  input_ = memory.input;
}

void Bpp::Reset() {
  history_.setZero();
  newest_ = 0;
  input_.setZero();
}

}  // namespace neurodmc::learner
