#pragma once

// Runs a step-test plan on an in-process plant, the way neurodmc-steptest does over DDS:
// u(k) from the plan is held over [k, k+1), y(k) is sampled before it acts. Values are
// absolute (the plant's deviations plus the bases), with optional white noise on y.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "common/random.h"
#include "controller/step_response_identification.h"
#include "controller/step_test_plan.h"
#include "plant/plant.h"

namespace neurodmc::testing {

struct SimulationSettings {
  Eigen::VectorXd output_base;       ///< y at rest (absolute)
  Eigen::VectorXd disturbance_base;  ///< d at rest (absolute)
  /// If not empty: K × nd absolute d(k) (a moving, observed disturbance); else d at rest.
  Eigen::MatrixXd disturbance_path;
  double noise_sigma = 0.0;  ///< std of white noise on every y(k)
  std::uint64_t seed = 1;
};

// Standard normal by Box-Muller on the platform-fixed generator.
inline double Gaussian(Rng& rng) {
  const double u1 = 1.0 - UniformReal(rng, 0.0, 1.0);  // (0, 1]
  const double u2 = UniformReal(rng, 0.0, 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

inline controller::StepTestRecord SimulateStepTest(plant::Plant& plant,
                                                   const controller::StepTestPlan& plan,
                                                   const SimulationSettings& settings) {
  const int samples = plan.total_samples();
  controller::StepTestRecord record;
  record.sample_time = plant.sample_time();
  record.inputs = plan.inputs();
  record.outputs.resize(samples, plant.num_outputs());
  record.disturbances.resize(samples, plant.num_disturbances());
  Rng rng(settings.seed);
  plant.Reset();
  for (int k = 0; k < samples; ++k) {
    const Eigen::VectorXd d = settings.disturbance_path.rows() > 0
                                  ? Eigen::VectorXd(settings.disturbance_path.row(k).transpose())
                                  : settings.disturbance_base;
    // A plant without disturbances has no columns: row() of it offsets a null pointer
    // (Clang's UBSan says so).
    if (record.disturbances.cols() > 0) record.disturbances.row(k) = d.transpose();
    for (int o = 0; o < plant.num_outputs(); ++o) {
      record.outputs(k, o) =
          settings.output_base(o) + plant.output()(o) +
          (settings.noise_sigma > 0.0 ? settings.noise_sigma * Gaussian(rng) : 0.0);
    }
    const Eigen::VectorXd u = plan.inputs().row(k).transpose() - plan.settings().base;
    if (plant.Advance(u, d - settings.disturbance_base) != plant::AdvanceStatus::kOk) {
      throw std::runtime_error("the plant failed at sample " + std::to_string(k));
    }
  }
  return record;
}

// Random held levels around a base, changing every `every` samples: a moving disturbance
// like the training pattern's.
inline Eigen::MatrixXd RandomSteps(int samples, const Eigen::VectorXd& base, double amplitude,
                                   int every, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd path(samples, base.size());
  Eigen::VectorXd level = base;
  for (int k = 0; k < samples; ++k) {
    if (k % every == 0) {
      for (Eigen::Index i = 0; i < base.size(); ++i) {
        level(i) = base(i) + UniformReal(rng, -amplitude, amplitude);
      }
    }
    path.row(k) = level.transpose();
  }
  return path;
}

}  // namespace neurodmc::testing
