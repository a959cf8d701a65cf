#include "controller/move_limits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace neurodmc::controller {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

Eigen::VectorXd Full(const Eigen::VectorXd& given, int size, double absent, const char* name) {
  if (given.size() == 0) return Eigen::VectorXd::Constant(size, absent);
  if (given.size() != size) {
    throw std::invalid_argument(std::string("limits: ") + name + " has " +
                                std::to_string(given.size()) + " entries, not " +
                                std::to_string(size));
  }
  for (Eigen::Index i = 0; i < given.size(); ++i) {
    if (std::isnan(given[i])) {
      throw std::invalid_argument(std::string("limits: ") + name + "[" + std::to_string(i) +
                                  "] is NaN");
    }
  }
  return given;
}

void RequireOrdered(const Eigen::VectorXd& low, const Eigen::VectorXd& high, const char* what) {
  for (Eigen::Index i = 0; i < low.size(); ++i) {
    if (!(low[i] <= high[i]) || low[i] == kInfinity || high[i] == -kInfinity) {
      throw std::invalid_argument(std::string("limits: ") + what + " " + std::to_string(i) +
                                  ": min " + std::to_string(low[i]) + " is not below max " +
                                  std::to_string(high[i]));
    }
  }
}

void RequirePositive(const Eigen::VectorXd& values, const char* name) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!(values[i] > 0.0)) {
      throw std::invalid_argument(std::string("limits: ") + name + "[" + std::to_string(i) +
                                  "] must be > 0, not " + std::to_string(values[i]));
    }
  }
}

}  // namespace

MoveLimits MoveLimits::Completed(int num_inputs, int num_outputs) const {
  MoveLimits full;
  full.u_min = Full(u_min, num_inputs, -kInfinity, "inputs.min");
  full.u_max = Full(u_max, num_inputs, kInfinity, "inputs.max");
  full.rate = Full(rate, num_inputs, kInfinity, "inputs.rate");
  full.y_min = Full(y_min, num_outputs, -kInfinity, "outputs.min");
  full.y_max = Full(y_max, num_outputs, kInfinity, "outputs.max");
  full.y_weight = Full(y_weight, num_outputs, kDefaultCvWeight, "outputs.weight");
  RequireOrdered(full.u_min, full.u_max, "MV");
  RequireOrdered(full.y_min, full.y_max, "CV");
  RequirePositive(full.rate, "inputs.rate");
  RequirePositive(full.y_weight, "outputs.weight");
  for (Eigen::Index i = 0; i < full.y_weight.size(); ++i) {
    if (!std::isfinite(full.y_weight[i])) {
      throw std::invalid_argument("limits: outputs.weight[" + std::to_string(i) +
                                  "] must be finite");
    }
  }
  return full;
}

bool MoveLimits::Admits(const Eigen::Ref<const Eigen::VectorXd>& u) const {
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double slack = 1e-9 * std::max(1.0, std::abs(u[i]));
    if (i < u_min.size() && u[i] < u_min[i] - slack) return false;
    if (i < u_max.size() && u[i] > u_max[i] + slack) return false;
  }
  return true;
}

}  // namespace neurodmc::controller
