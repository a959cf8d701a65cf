#pragma once

#include <Eigen/Core>
#include <optional>

#include "controller/dmc.h"
#include "learner/disturbance_error_learner.h"

namespace neurodmc::controller {

/// Everything one control step of Fig. 2 produced: the applied U(k) and how it came about
/// (the DMC's moves, the network's feedforward, the learning step).
struct ControlStep {
  Eigen::VectorXd u;            ///< U(k) = U_c(k) + U_n(k), applied to the plant
  Eigen::VectorXd u_network;    ///< U_n(k), the network's feedforward (zero without one)
  DmcMoves dmc;                 ///< U_c(k), ΔU_m, ΔU_d, d̂
  double training_error = 0.0;  ///< ‖ΔU_d / output_scale‖² of the learning step, 0 if none
  bool learning = false;        ///< whether learning was on for this step
};

/// Fig. 2: DMC with a neural network in parallel, learning online by disturbance error
/// learning. Without a learner it is plain DMC (or feedforward DMC, by the tuning).
class NeuralDmc {
 public:
  /// @throws std::invalid_argument when the learner's outputs are not one per MV or its
  /// BPP does not take one input per measured disturbance.
  NeuralDmc(Dmc dmc, std::optional<learner::DisturbanceErrorLearner> learner);

  /// One sample: DMC step (Eqs. 9-11), then the learner's step with ΔU_d(k) (Eqs. 12-13,
  /// only when `learn`), then U = U_c + U_n. On a bad input nothing changes and @p step
  /// is left as it was. Real-time safe.
  [[nodiscard]] DmcStatus Step(const Eigen::Ref<const Eigen::VectorXd>& y,
                               const Eigen::Ref<const Eigen::VectorXd>& d,
                               const Eigen::Ref<const Eigen::VectorXd>& r, bool learn,
                               ControlStep* step);

  /// A step of the right sizes, all zeros, for Step() to fill (allocates; call it once).
  ControlStep MakeControlStep() const;
  void Reset();

  const Dmc& dmc() const { return dmc_; }
  /// For readback and manual mode (Dmc::CorrectLastMove, Dmc::Idle, Dmc::StartFrom).
  Dmc& mutable_dmc() { return dmc_; }
  bool has_learner() const { return learner_.has_value(); }
  const learner::DisturbanceErrorLearner& learner() const { return *learner_; }
  learner::DisturbanceErrorLearner& mutable_learner() { return *learner_; }

 private:
  Dmc dmc_;
  std::optional<learner::DisturbanceErrorLearner> learner_;
};

}  // namespace neurodmc::controller
