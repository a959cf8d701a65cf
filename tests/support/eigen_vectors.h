#pragma once

// Small Eigen conversions many tests use: a 2-vector from two numbers, and a vector's
// values as a std::vector (for gtest's container matchers and the wire's sequences).

#include <Eigen/Dense>
#include <vector>

namespace neurodmc::testing {

inline Eigen::VectorXd Vec(double a, double b) { return (Eigen::VectorXd(2) << a, b).finished(); }

inline std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

}  // namespace neurodmc::testing
