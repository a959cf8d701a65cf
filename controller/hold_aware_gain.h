#pragma once

#include <Eigen/Core>

#include "controller/dmc.h"
#include "controller/step_response_model.h"

namespace neurodmc::controller {

/// K of Eq. 8 for a path that loses controls: the N moves planned minimise the expected cost
/// when each sample's control reaches the plant with probability 1 − @p loss, independently,
/// and the plant otherwise holds the MVs it has. Each control carries the plan's MVs for its
/// sample, so move m reaches the plant at the first sample ≥ m whose control arrives (or not
/// within P). The plain K's first move is right only if the moves after it are made: held
/// over a run of lost controls, it overshoots; this one is what a held plan can afford. With
/// @p loss 0 it is the plain K. Allocates (construction time).
/// @throws std::invalid_argument when @p loss is outside [0, 1) or the tuning does not fit.
Eigen::MatrixXd HoldAwareGain(const StepResponseModel& model, const DmcTuning& tuning, double loss);

}  // namespace neurodmc::controller
