#include "tools/experiment/closed_loop.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace neurodmc::experiment {

ClosedLoop::ClosedLoop(std::unique_ptr<plant::Plant> plant, controller::NeuralDmc controller)
    : plant_(std::move(plant)), controller_(std::move(controller)) {
  action_ = controller_.MakeControlStep();
  lowest_u_ =
      Eigen::VectorXd::Constant(plant_->num_inputs(), std::numeric_limits<double>::infinity());
}

metrics::CycleStats ClosedLoop::RunCycle(const plant::SignalSchedule& schedule, bool learn,
                                         metrics::Trace* trace) {
  const int samples = schedule.num_samples();
  const int ny = plant_->num_outputs();
  const int nu = plant_->num_inputs();
  metrics::CycleAccumulator cycle(ny, nu, plant_->sample_time());
  if (trace) trace->Resize(samples, ny, nu, plant_->num_disturbances());
  const double sample_time = plant_->sample_time();
  for (int k = 0; k < samples; ++k) {
    const auto d = schedule.disturbance.row(k).transpose();
    const auto r = schedule.setpoint.row(k).transpose();
    const Eigen::VectorXd& y = plant_->output();
    if (controller_.Step(y, d, r, learn, &action_) != controller::DmcStatus::kOk) {
      throw std::runtime_error("the controller rejected sample " + std::to_string(k) +
                               " (bad size or non-finite value)");
    }
    cycle.Add(y, r, action_.dmc.delta_u_disturbance);
    if (trace) {
      trace->time(k) = k * sample_time;  // time within the cycle, so cycles overlay
      trace->y.row(k) = y.transpose();
      trace->r.row(k) = r.transpose();
      trace->d.row(k) = d.transpose();
      trace->u.row(k) = action_.u.transpose();
      trace->u_dmc.row(k) = action_.dmc.u_dmc.transpose();
      trace->u_network.row(k) = action_.u_network.transpose();
      trace->delta_u_model.row(k) = action_.dmc.delta_u_model.transpose();
      trace->delta_u_disturbance.row(k) = action_.dmc.delta_u_disturbance.transpose();
    }
    lowest_u_ = lowest_u_.cwiseMin(action_.u);
    if (plant_->Advance(action_.u, d) != plant::AdvanceStatus::kOk) {
      throw std::runtime_error("the plant failed to advance at sample " + std::to_string(k) +
                               " (u = " + std::to_string(action_.u(0)) + ", …)");
    }
    time_ += sample_time;
  }
  return cycle.Stats();
}

}  // namespace neurodmc::experiment
