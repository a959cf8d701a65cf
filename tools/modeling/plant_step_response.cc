#include "tools/modeling/plant_step_response.h"

#include <stdexcept>
#include <string>

namespace neurodmc::modeling {

controller::StepResponseModel SampleStepResponse(const plant::TransferFunctionMatrix& model,
                                                 double sample_time, int horizon) {
  if (!(sample_time > 0.0) || horizon < 1) {
    throw std::invalid_argument("SampleStepResponse needs sample time > 0 and horizon ≥ 1, got " +
                                std::to_string(sample_time) + " and " + std::to_string(horizon));
  }
  const int ny = model.num_outputs();
  controller::StepResponseModel result;
  result.sample_time = sample_time;
  result.horizon = horizon;
  result.input_steps.resize(horizon * ny, model.num_inputs());
  result.disturbance_steps.resize(horizon * ny, model.num_disturbances());
  for (int i = 1; i <= horizon; ++i) {
    for (int row = 0; row < ny; ++row) {
      for (int column = 0; column < model.num_columns(); ++column) {
        const double s = model.at(row, column).StepResponse(i * sample_time);
        if (column < model.num_inputs()) {
          result.input_steps((i - 1) * ny + row, column) = s;
        } else {
          result.disturbance_steps((i - 1) * ny + row, column - model.num_inputs()) = s;
        }
      }
    }
  }
  return result;
}

controller::StepResponseModel MeasureStepResponse(plant::Plant& plant, int horizon,
                                                  const Eigen::VectorXd& step) {
  const int ny = plant.num_outputs();
  const int nu = plant.num_inputs();
  const int nd = plant.num_disturbances();
  if (horizon < 1) throw std::invalid_argument("MeasureStepResponse: horizon must be ≥ 1");
  if (step.size() != nu + nd || (step.array() == 0.0).any() || !step.allFinite()) {
    throw std::invalid_argument(
        "MeasureStepResponse: need one finite non-zero step per MV and "
        "disturbance (" +
        std::to_string(nu + nd) + "), got " + std::to_string(step.size()));
  }
  controller::StepResponseModel result;
  result.sample_time = plant.sample_time();
  result.horizon = horizon;
  result.input_steps.resize(horizon * ny, nu);
  result.disturbance_steps.resize(horizon * ny, nd);
  for (int column = 0; column < nu + nd; ++column) {
    plant.Reset();
    Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(nd);
    if (column < nu)
      u(column) = step(column);
    else
      d(column - nu) = step(column);
    for (int i = 1; i <= horizon; ++i) {
      if (plant.Advance(u, d) != plant::AdvanceStatus::kOk) {
        plant.Reset();
        throw std::runtime_error("MeasureStepResponse: the plant failed at sample " +
                                 std::to_string(i) + " of the step in column " +
                                 std::to_string(column + 1));
      }
      const Eigen::VectorXd response = plant.output() / step(column);
      if (column < nu) {
        result.input_steps.block((i - 1) * ny, column, ny, 1) = response;
      } else {
        result.disturbance_steps.block((i - 1) * ny, column - nu, ny, 1) = response;
      }
    }
  }
  plant.Reset();
  return result;
}

}  // namespace neurodmc::modeling
