#pragma once

#include <memory>

#include <Eigen/Core>

#include "controller/neural_dmc.h"
#include "plant/plant.h"
#include "plant/signal_pattern.h"

namespace neurodmc::experiment {

/// Every signal of a run, one row per sample (deviation variables).
struct Trace {
  Eigen::VectorXd time;  ///< time within the cycle
  Eigen::MatrixXd y, r, d, u, u_dmc, u_network, delta_u_model, delta_u_disturbance;
  void Resize(int samples, int ny, int nu, int nd);
};

/// What one cycle of a closed loop cost.
struct CycleStats {
  Eigen::VectorXd ise;      ///< per CV: T · Σ_k (r(k) − y(k))² over the cycle
  Eigen::VectorXd dud_rms;  ///< per MV: RMS of the first move of ΔU_d over the cycle
  double Total() const { return ise.sum(); }
};

/// A plant and a controller in closed loop, in-process: the same read → step → write as
/// the distributed processes, without the transport. The plant keeps its state from one
/// cycle to the next, as a plant in continuous operation does.
class ClosedLoop {
 public:
  ClosedLoop(std::unique_ptr<plant::Plant> plant, controller::NeuralDmc controller);

  /// Runs one schedule. With `learn` the network learns online. Fills `trace` when given.
  /// @throws std::runtime_error when the plant or the controller reports a failure.
  CycleStats RunCycle(const plant::SignalSchedule& schedule, bool learn, Trace* trace = nullptr);

  controller::NeuralDmc& controller() { return controller_; }
  plant::Plant& plant() { return *plant_; }
  double time() const { return time_; }

 private:
  std::unique_ptr<plant::Plant> plant_;
  controller::NeuralDmc controller_;
  controller::ControlAction action_;
  double time_ = 0.0;
};

}  // namespace neurodmc::experiment
