#pragma once

#include <Eigen/Core>

#include "controller/step_response_model.h"
#include "plant/plant.h"
#include "plant/transfer_function_matrix.h"

/// Where a plant meets the controller's model: the DMC's step-response coefficients taken
/// from a plant model (analytically) or from a simulator (by perturbing it). The controller
/// core knows no plant, and the plant no controller; this library links both.
namespace neurodmc::modeling {

/// Samples the analytic step responses of a transfer-function matrix, which a
/// zero-order hold makes exact at the samples.
/// @throws std::invalid_argument on a sample time ≤ 0 or a horizon < 1.
controller::StepResponseModel SampleStepResponse(const plant::TransferFunctionMatrix& model,
                                                 double sample_time, int horizon);

/// Measures the step responses by perturbing a plant around its steady state: for each MV
/// and each disturbance in turn, Reset(), hold a step of size `step` (the same for every
/// column, in that column's units) for `horizon` samples, and divide the response by it.
/// The plant is Reset() afterwards.
/// @throws std::runtime_error when the plant fails to advance.
controller::StepResponseModel MeasureStepResponse(plant::Plant& plant, int horizon,
                                                  const Eigen::VectorXd& step);

}  // namespace neurodmc::modeling
