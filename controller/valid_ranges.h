#pragma once

#include <Eigen/Core>

namespace neurodmc::controller {

/// The readings a controller accepts, per CV and per measured disturbance (absolute, as on
/// the wire): a reading outside its range is rejected like a NaN (the MVs are held, nothing
/// is learned), so that one wild sample (1e300 from a broken transmitter) cannot reach the
/// DMC's estimate or the network's weights. Empty vectors: no range (any finite reading).
struct ValidRanges {
  Eigen::VectorXd output_min, output_max;
  Eigen::VectorXd disturbance_min, disturbance_max;

  /// Whether every value is within [min, max]; true where no range is given.
  static bool Within(const Eigen::Ref<const Eigen::VectorXd>& values, const Eigen::VectorXd& min,
                     const Eigen::VectorXd& max) {
    if (min.size() != values.size() || max.size() != values.size()) return true;
    return (values.array() >= min.array()).all() && (values.array() <= max.array()).all();
  }
};

}  // namespace neurodmc::controller
