#include "controller/cv_health.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace neurodmc::controller {

const char* ToString(CvState state) {
  switch (state) {
    case CvState::kGood:
      return "GOOD";
    case CvState::kPredicted:
      return "PRED";
    case CvState::kDropped:
      return "DROP";
    case CvState::kShed:
      return "SHED";
  }
  return "?";
}

OutputMask BadValuePolicy::Droppable() const {
  OutputMask mask = 0;
  for (int i = 0; i < budget.size(); ++i) {
    if (Handles(i) && !Critical(i)) mask |= OutputMask{1} << i;
  }
  return mask;
}

void BadValuePolicy::Validate(int num_outputs) const {
  auto fail = [](const std::string& message) {
    throw std::invalid_argument("bad values: " + message);
  };
  if (empty()) return;
  if (budget.size() != num_outputs) {
    fail("a budget per CV: " + std::to_string(num_outputs) + " CVs, " +
         std::to_string(budget.size()) + " budgets");
  }
  if (num_outputs > DroppedOutputGains::kMaxOutputs) {
    fail("at most " + std::to_string(DroppedOutputGains::kMaxOutputs) + " CVs");
  }
  if (!critical.empty() && static_cast<int>(critical.size()) != num_outputs) {
    fail("a critical flag per CV: " + std::to_string(num_outputs) + " CVs, " +
         std::to_string(critical.size()) + " flags");
  }
  for (int i = 0; i < num_outputs; ++i) {
    if (budget[i] < -1) fail("CV " + std::to_string(i + 1) + ": a budget ≥ 0 (or none)");
    if (Critical(i) && !Handles(i)) {
      fail("CV " + std::to_string(i + 1) + " is critical but has no budget");
    }
  }
  if (return_samples < 1) fail("return_samples must be ≥ 1");
}

CvHealth::CvHealth(BadValuePolicy policy, int num_outputs)
    : policy_(std::move(policy)),
      ny_(num_outputs),
      states_(static_cast<std::size_t>(num_outputs), CvState::kGood),
      bad_in_a_row_(static_cast<std::size_t>(num_outputs), 0),
      ramp_left_(static_cast<std::size_t>(num_outputs), 0),
      ramp_from_(Eigen::VectorXd::Zero(num_outputs)) {
  policy_.Validate(num_outputs);
}

void CvHealth::StartRamp(int cv, double from) {
  ramp_left_[static_cast<std::size_t>(cv)] = policy_.return_samples;
  ramp_from_[cv] = from;
  ramping_ |= OutputMask{1} << cv;
}

void CvHealth::Update(const Eigen::Array<bool, Eigen::Dynamic, 1>& bad,
                      const Eigen::Ref<const Eigen::VectorXd>& y) {
  const bool was_shed = shed_;
  bool critical_lost = false;
  predicted_ = 0;
  dropped_ = 0;
  for (int i = 0; i < ny_; ++i) {
    const auto at = static_cast<std::size_t>(i);
    const OutputMask bit = OutputMask{1} << i;
    if (!policy_.Handles(i) || !bad[i]) {
      if (states_[at] == CvState::kDropped || states_[at] == CvState::kShed) StartRamp(i, y[i]);
      states_[at] = CvState::kGood;
      bad_in_a_row_[at] = 0;
      continue;
    }
    ++bad_reads_;
    ramp_left_[at] = 0;
    ramping_ &= ~bit;
    if (++bad_in_a_row_[at] <= policy_.budget[i]) {
      states_[at] = CvState::kPredicted;
      predicted_ |= bit;
    } else if (policy_.Critical(i)) {
      states_[at] = CvState::kShed;
      critical_lost = true;
    } else {
      if (states_[at] != CvState::kDropped) ++drops_;
      states_[at] = CvState::kDropped;
      dropped_ |= bit;
    }
  }
  const OutputMask all =
      ny_ == DroppedOutputGains::kMaxOutputs ? ~OutputMask{0} : (OutputMask{1} << ny_) - 1;
  shed_ = critical_lost || dropped_ == all;
  if (shed_ && !was_shed) ++sheds_;
  if (was_shed && !shed_) {
    // Nothing was controlled while the controller held: every CV returns from where it is.
    for (int i = 0; i < ny_; ++i) {
      if (states_[static_cast<std::size_t>(i)] == CvState::kGood) StartRamp(i, y[i]);
    }
  }
}

void CvHealth::RampSetpoint(const Eigen::Ref<const Eigen::VectorXd>& target,
                            Eigen::VectorXd* setpoint) {
  *setpoint = target;
  if (ramping_ == 0) return;
  const double samples = policy_.return_samples;
  for (int i = 0; i < ny_; ++i) {
    const auto at = static_cast<std::size_t>(i);
    if (!(ramping_ & (OutputMask{1} << i))) continue;
    // Sample j = 1..R of the return: 1/R of the way, then 2/R, ..., then the target itself.
    const double done = (samples - ramp_left_[at] + 1) / samples;
    (*setpoint)[i] = ramp_from_[i] + done * (target[i] - ramp_from_[i]);
    if (--ramp_left_[at] == 0) ramping_ &= ~(OutputMask{1} << i);
  }
}

void CvHealth::Reset() {
  std::fill(states_.begin(), states_.end(), CvState::kGood);
  std::fill(bad_in_a_row_.begin(), bad_in_a_row_.end(), 0);
  std::fill(ramp_left_.begin(), ramp_left_.end(), 0);
  predicted_ = dropped_ = ramping_ = 0;
  shed_ = false;
}

}  // namespace neurodmc::controller
