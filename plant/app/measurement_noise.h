#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/random.h"
#include "tools/config/config_node.h"

namespace neurodmc::plant {

/// Seeded Gaussian noise on a simulated plant's published CVs (a step test must cope with it).
/// One standard deviation for every CV, or one per CV; none: no noise.
class MeasurementNoise {
 public:
  MeasurementNoise(const std::vector<double>& sigma, int num_outputs, std::uint64_t seed)
      : sigma_(Eigen::VectorXd::Zero(num_outputs)), rng_(seed) {
    if (sigma.size() == 1) {
      sigma_.setConstant(sigma[0]);
    } else if (!sigma.empty()) {
      if (static_cast<int>(sigma.size()) != num_outputs) {
        throw config::ConfigError(
            "--measurement-noise", "",
            "needs one value or one per CV (" + std::to_string(num_outputs) + ")");
      }
      sigma_ = Eigen::Map<const Eigen::VectorXd>(sigma.data(), num_outputs);
    }
  }

  Eigen::VectorXd Add(Eigen::VectorXd y) {
    if (sigma_.isZero()) return y;
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += sigma_[i] * StandardNormal();
    return y;
  }

 private:
  // Box-Muller on the platform-fixed uniform draw, so a seed gives the same noise everywhere.
  double StandardNormal() {
    const double u1 = 1.0 - neurodmc::UniformReal(rng_, 0.0, 1.0);  // (0, 1]
    const double u2 = neurodmc::UniformReal(rng_, 0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

  Eigen::VectorXd sigma_;
  neurodmc::Rng rng_;
};

}  // namespace neurodmc::plant
