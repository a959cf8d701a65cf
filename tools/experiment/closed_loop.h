#pragma once

#include <Eigen/Core>
#include <memory>

#include "controller/neural_dmc.h"
#include "plant/plant.h"
#include "plant/signal_pattern.h"
#include "tools/metrics/cycle_accumulator.h"
#include "tools/metrics/trace.h"

namespace neurodmc::experiment {

/// A plant and a controller in closed loop, in-process: the same read → step → write as
/// the distributed processes, without the transport. The plant keeps its state from one
/// cycle to the next, as a plant in continuous operation does.
class ClosedLoop {
 public:
  ClosedLoop(std::unique_ptr<plant::Plant> plant, controller::NeuralDmc controller);

  /// Runs one schedule. With `learn` the network learns online. Fills `trace` when given.
  /// @throws std::runtime_error when the plant or the controller reports a failure.
  metrics::CycleStats RunCycle(const plant::SignalSchedule& schedule, bool learn,
                               metrics::Trace* trace = nullptr);

  controller::NeuralDmc& controller() { return controller_; }
  plant::Plant& plant() { return *plant_; }
  /// The lowest MV sent so far, per MV (deviations; +∞ before the first sample).
  const Eigen::VectorXd& lowest_u() const { return lowest_u_; }
  double time() const { return time_; }

 private:
  std::unique_ptr<plant::Plant> plant_;
  controller::NeuralDmc controller_;
  controller::ControlStep action_;
  Eigen::VectorXd lowest_u_;
  double time_ = 0.0;
};

}  // namespace neurodmc::experiment
