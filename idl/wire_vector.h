#pragma once

#include <Eigen/Core>
#include <vector>

namespace neurodmc::dds {

/// A wire sequence<double> seen as an Eigen vector, without a copy.
inline Eigen::Map<const Eigen::VectorXd> FromWire(const std::vector<double>& values) {
  return {values.data(), static_cast<Eigen::Index>(values.size())};
}

/// Copies an Eigen vector into a wire sequence<double>; allocates only when the sequence
/// grows past its capacity, so a reused message allocates once.
inline void ToWire(const Eigen::Ref<const Eigen::VectorXd>& values, std::vector<double>* out) {
  out->assign(values.data(), values.data() + values.size());
}

}  // namespace neurodmc::dds
