#include "learner/window_rms.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "learner/demand.h"

namespace neurodmc::learner {

WindowRms::WindowRms(int size, Eigen::VectorXd weight) : size_(size), weight_(std::move(weight)) {
  Demand(size_ >= 1, "a window RMS of at least one entry");
  Demand(weight_.size() == 0 || weight_.size() == size_, "one weight per entry, or none");
}

void WindowRms::Add(const Eigen::Ref<const Eigen::VectorXd>& v) {
  Demand(v.size() == size_, "a window RMS sample of its size");
  sum_ += weight_.size() == 0 ? v.squaredNorm() : v.cwiseProduct(weight_).squaredNorm();
  ++samples_;
}

double WindowRms::Rms() const {
  if (samples_ == 0) return 0.0;
  return std::sqrt(sum_ / (static_cast<double>(samples_) * size_));
}

void WindowRms::Clear() {
  sum_ = 0.0;
  samples_ = 0;
}

void RequireSetting(bool condition, const char* owner, const std::string& field,
                    const std::string& rule, double value) {
  if (condition) return;
  throw std::invalid_argument(std::string(owner) + ": " + field + " must be " + rule + ", got " +
                              std::to_string(value));
}

Eigen::VectorXd InverseCvScale(const Eigen::VectorXd& cv_scale, int num_cvs,
                               const std::string& owner) {
  if (cv_scale.size() == 0) return Eigen::VectorXd::Ones(num_cvs);
  if (cv_scale.size() != num_cvs) {
    throw std::invalid_argument(owner + ": cv_scale has " + std::to_string(cv_scale.size()) +
                                " entries but there are " + std::to_string(num_cvs) +
                                " CVs (empty means 1 for each)");
  }
  for (Eigen::Index i = 0; i < cv_scale.size(); ++i) {
    RequireSetting(std::isfinite(cv_scale[i]) && cv_scale[i] > 0.0, owner.c_str(),
                   "cv_scale[" + std::to_string(i) + "]", "finite and > 0", cv_scale[i]);
  }
  return cv_scale.cwiseInverse();
}

}  // namespace neurodmc::learner
