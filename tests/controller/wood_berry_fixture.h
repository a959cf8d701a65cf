#pragma once

#include <Eigen/Core>
#include <optional>
#include <utility>

#include "controller/dmc.h"
#include "controller/neural_dmc.h"
#include "controller/step_response_model.h"
#include "learner/bpp.h"
#include "learner/disturbance_error_learner.h"
#include "learner/mlp.h"
#include "plant/transfer_function_matrix.h"
#include "tools/modeling/plant_step_response.h"

namespace neurodmc::testing {

// The paper's Wood-Berry column (Eq. 14), sampled every 3 min.
inline plant::TransferFunctionMatrix WoodBerryPaper() {
  return plant::TransferFunctionMatrix(2, 2, 1,
                                       {{12.8, 16.7, 1.0},
                                        {-18.9, 21.0, 3.0},
                                        {3.8, 14.9, 8.0},
                                        {6.6, 10.9, 7.0},
                                        {-19.8, 14.4, 3.0},
                                        {4.9, 13.2, 3.0}});
}
inline constexpr double kWoodBerrySampleTime = 3.0;

// The paper's DMC tuning on that model: P = 40, N = 5, Γ = Λ = I.
inline controller::Dmc WoodBerryDmc() {
  return controller::Dmc(modeling::SampleStepResponse(WoodBerryPaper(), kWoodBerrySampleTime, 200),
                         {40, 5, Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(1.0, 1.0)});
}

// DMC + the 4-10-2 network of Fig. 3 (seeded), or plain DMC without it.
inline controller::NeuralDmc WoodBerryNeuralDmc(bool with_learner = true) {
  if (!with_learner) return controller::NeuralDmc(WoodBerryDmc(), std::nullopt);
  learner::Mlp network({4, 10, 2});
  network.InitializeRandom(1, 0.3);  // large enough that U_n is visibly non-zero
  learner::Bpp bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)});
  return controller::NeuralDmc(WoodBerryDmc(),
                               learner::DisturbanceErrorLearner(std::move(network), std::move(bpp),
                                                                {0.01, Eigen::Vector2d(0.3, 0.3)}));
}

}  // namespace neurodmc::testing
