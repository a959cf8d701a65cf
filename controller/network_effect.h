#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller/dmc.h"
#include "controller/step_response_model.h"

namespace neurodmc::controller {

/// A_j = Γ · (S_j − S_{j−1}) · diag(s), j = 1 … M: what a unit of the network's output
/// O = U_n / s at k−j does to Γ d̂ at k. The DMC's model holds only the DMC's own moves
/// (NOTES.md), so d̂ = Y − Ŷ* holds U_n through exactly this pulse response, beside the
/// disturbance's effect (learner/LEARNING.md).
///
/// M is the first j after which the rest of Σ_j ‖A_j‖ is below tail_fraction of the whole.
/// @throws std::invalid_argument when Γ is not one per CV or s not one > 0 per MV.
std::vector<Eigen::MatrixXd> NetworkEffect(const StepResponseModel& model,
                                           const Eigen::VectorXd& output_weights,
                                           const Eigen::VectorXd& output_scale,
                                           double tail_fraction = 0.01);

/// The same through the closed loop: what a unit of O at k−j does to Γ(Y − R) at k when the
/// DMC (unconstrained, as tuned, on its own model as the plant) answers the pulse's effect
/// as the disturbance it takes it for. Summed over j it is about zero: the DMC integrates a
/// lasting U_n away.
/// @throws std::invalid_argument as NetworkEffect, or when the DMC cannot be built.
std::vector<Eigen::MatrixXd> ClosedLoopNetworkEffect(const StepResponseModel& model,
                                                     const DmcTuning& tuning,
                                                     const Eigen::VectorXd& output_scale,
                                                     double tail_fraction = 0.01);

}  // namespace neurodmc::controller
