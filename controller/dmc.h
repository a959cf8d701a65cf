#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "controller/constrained_moves.h"
#include "controller/dropped_output_gains.h"
#include "controller/move_limits.h"
#include "controller/step_response_model.h"

namespace neurodmc::controller {

/// The DMC tuning of Eqs. 5-8.
struct DmcTuning {
  int prediction_horizon = 0;        ///< P
  int control_horizon = 0;           ///< N ≤ P
  Eigen::VectorXd output_weights;    ///< diagonal of Γ, one per CV (> 0)
  Eigen::VectorXd move_suppression;  ///< diagonal of Λ, one per MV (≥ 0)
  /// Feedforward DMC: the measured disturbances' step responses enter the prediction.
  bool feedforward = false;
  /// MV and CV limits (absolute): with any, the moves come from the constrained problem
  /// (QDMC, ConstrainedMoves); without, from the gain K (Eq. 8).
  MoveLimits limits{};
};

/// What one DMC step decided: only the first move of each vector (the one applied).
struct DmcMoves {
  Eigen::VectorXd delta_u_model;         ///< ΔU_m(k) = K e_m, first move (Eq. 11)
  Eigen::VectorXd delta_u_disturbance;   ///< ΔU_d(k) = K e_d, first move (Eq. 11)
  Eigen::VectorXd delta_u_total;         ///< ΔU_c(k) = ΔU_m + ΔU_d
  Eigen::VectorXd u_dmc;                 ///< U_c(k) = U_c(k−1) + ΔU_c(k)
  Eigen::VectorXd disturbance_estimate;  ///< d(k) = Y(k) − Ŷ*(k) (Eq. 9)
  /// With limits: ΔU_m and ΔU_d stay the unconstrained split (K e_m, K e_d: what the model
  /// and the disturbance ask for), and ΔU_c is the constrained problem's first move.
  bool constrained = false;  ///< a limit shaped ΔU_c (it differs from ΔU_m + ΔU_d)
  bool qp_failed = false;    ///< the problem was not solved: ΔU_c is K e's first move, clipped
  /// Per MV, 1 where the limits changed its move (pinned at a range or a rate), else 0.
  Eigen::VectorXd pinned;
};

enum class DmcStatus { kOk, kBadInputSize, kNonFiniteInput };

/// What a Dmc remembers between samples (for a checkpoint): the record of past moves as the
/// free response, U_c, and the last measured disturbance (feedforward's Δd).
struct DmcMemory {
  Eigen::VectorXd free_response;
  Eigen::VectorXd u_dmc;
  Eigen::VectorXd last_disturbance;
};

/// Multivariable dynamic matrix control (Cutler & Ramaker) with the split of Eq. 11.
///
/// The model predicts from the DMC's own past moves ΔU_c only (NOTES.md): the network's
/// U_n is not in the model, so d(k) holds the disturbance's effect and the network's,
/// and ΔU_d vanishes once the network cancels the disturbance.
class Dmc {
 public:
  /// Builds A, K, and the free response at rest.
  /// @throws std::invalid_argument on bad sizes, horizons (N > P, P > model horizon, < 1),
  /// non-positive output weights, negative move suppression, or a non-finite value.
  Dmc(StepResponseModel model, DmcTuning tuning);

  /// One sample: measured Y(k), measured disturbances D(k) and set points R(k) (kept
  /// constant over the horizon). Computes the moves, applies ΔU_c to U_c and to the
  /// free response. On a bad input it changes nothing and returns the reason. Plan, then
  /// Commit with no network. Real-time safe: no allocation, no exceptions.
  [[nodiscard]] DmcStatus Step(const Eigen::Ref<const Eigen::VectorXd>& y,
                               const Eigen::Ref<const Eigen::VectorXd>& d,
                               const Eigen::Ref<const Eigen::VectorXd>& r, DmcMoves* moves);

  /// The first half of a step: d̂ (Eq. 9), the errors (Eq. 10) and the unconstrained split
  /// ΔU_m, ΔU_d (Eq. 11), with the measured disturbance in the prediction (feedforward).
  /// Nothing is moved yet: Commit must follow before the next Plan.
  [[nodiscard]] DmcStatus Plan(const Eigen::Ref<const Eigen::VectorXd>& y,
                               const Eigen::Ref<const Eigen::VectorXd>& d,
                               const Eigen::Ref<const Eigen::VectorXd>& r, DmcMoves* moves);
  /// The second half: ΔU_c (K e, or the constrained problem's first move, which bounds
  /// U = U_c + U_n: hence @p u_network = U_n(k) and @p u_network_before = U_n(k−1)),
  /// applied to U_c and the free response.
  void Commit(const Eigen::Ref<const Eigen::VectorXd>& u_network,
              const Eigen::Ref<const Eigen::VectorXd>& u_network_before, DmcMoves* moves);

  /// Where the absolute limits are measured from: the operating point (u_op, y_op), set
  /// again when it is captured.
  void SetLimitOrigin(const Eigen::Ref<const Eigen::VectorXd>& u_origin,
                      const Eigen::Ref<const Eigen::VectorXd>& y_origin);
  bool has_limits() const { return constrained_.has_value(); }

  /// Applied-MV readback: the move of the last Step (or Idle) was not applied as computed;
  /// what was applied differs from it by @p correction (applied − computed). U_c and the
  /// record of past moves (the free response) take what was applied, wholly as a DMC move:
  /// the network's U_n is outside the model (NOTES.md), so whatever the final element did
  /// differently is the DMC's input. Call it before the next Step. Real-time safe.
  /// @return false (nothing changes) on a wrong size or a non-finite value.
  bool CorrectLastMove(const Eigen::Ref<const Eigen::VectorXd>& correction);

  /// The MVs in force before the first sample, as a deviation U_c: taken as settled (the
  /// outputs already show them), so the record of past moves does not change. Real-time safe.
  /// @return false (nothing changes) on a wrong size or a non-finite value.
  bool StartFrom(const Eigen::Ref<const Eigen::VectorXd>& u_dmc);

  /// A sample on which the DMC does not move (manual mode): time passes (the free response
  /// shifts with no move) and, in feedforward DMC, the measured disturbance enters the
  /// prediction. With CorrectLastMove the record then follows the MVs the operator applied,
  /// so that the return to auto starts from where the plant is (bumpless).
  [[nodiscard]] DmcStatus Idle(const Eigen::Ref<const Eigen::VectorXd>& d);

  /// Bad measurements (controller/BAD_VALUES.md): the CVs of @p droppable may be dropped
  /// from control at run time. Builds their gains now (DroppedOutputGains; allocates).
  /// @throws std::invalid_argument as DroppedOutputGains.
  void PrepareDroppedOutputs(OutputMask droppable);
  /// For the next Plan: the CVs of @p predicted have no good reading (the value passed for
  /// them is ignored): their d̂ is held at its last value, which predicts them from the
  /// model; those of @p dropped also leave the moves (their prepared gains). Real-time safe.
  /// @return false (nothing changes) when @p dropped was not prepared.
  bool SetOutputStates(OutputMask predicted, OutputMask dropped);
  OutputMask dropped_outputs() const { return dropped_; }
  /// d̂ of the last Plan: with Ŷ*(k) (the head of free_response()), what predicts a CV
  /// that has no good reading.
  const Eigen::VectorXd& last_disturbance_estimate() const { return last_estimate_; }

  /// A path that loses controls (tools/relay/README.md): builds the first
  /// moves of HoldAwareGain for each of kControlLossLevels (allocates). Without limits only:
  /// the constrained problem plans as it did.
  void PrepareControlLoss();
  /// For the next Plan: the share of samples whose control is expected not to reach the
  /// plant in time. The prepared level at or below it plans the moves; below the first, or
  /// unprepared, the plain K (Eq. 8). Real-time safe.
  void SetControlLoss(double share);
  /// The loss level the next Plan plans for (0: the plain K).
  double control_loss_level() const {
    return loss_level_ < 0 ? 0.0 : kControlLossLevels[static_cast<std::size_t>(loss_level_)];
  }
  // From 30 %: with 10 % of the controls held at random (ClosedLoopTest.ReadbackKeeps...),
  // the estimate over 20 samples often passes 0.1 and 0.2, and planning for those levels cost
  // more than the plain K (final-cycle ISE 7.1 and 7.0 against 4.0 clean; the test allows
  // 6.9). 30 % is about four standard deviations above a 10 % rate.
  static constexpr std::array<double, 4> kControlLossLevels{0.3, 0.4, 0.5, 0.6};

  /// A DmcMoves with every vector sized for this controller.
  DmcMoves MakeMoves() const;

  /// Back to rest: no past moves, U_c = 0.
  void Reset();

  DmcMemory memory() const { return {free_response_, u_dmc_, last_disturbance_}; }
  /// @throws std::invalid_argument when @p memory is not of this controller's sizes or not
  /// finite.
  void Restore(const DmcMemory& memory);

  const StepResponseModel& model() const { return model_; }
  const DmcTuning& tuning() const { return tuning_; }
  /// A: (P·ny) × (N·nu), block (i, j) = S_{i−j+1} for i ≥ j (Eq. 5).
  const Eigen::MatrixXd& dynamic_matrix() const { return dynamic_matrix_; }
  /// K of Eq. 8: (N·nu) × (P·ny).
  const Eigen::MatrixXd& gain() const { return gain_; }
  /// Ŷ*(k + i), i = 0..horizon, stacked: what the outputs do without further moves.
  const Eigen::VectorXd& free_response() const { return free_response_; }
  const Eigen::VectorXd& u_dmc() const { return u_dmc_; }
  int num_outputs() const { return ny_; }
  int num_inputs() const { return nu_; }
  int num_disturbances() const { return nd_; }
  /// The step-response coefficients kept: past it a move has settled.
  int model_horizon() const { return horizon_; }

 private:
  void ApplyMove(const Eigen::VectorXd& delta_u);
  void AddMeasuredDisturbance(const Eigen::Ref<const Eigen::VectorXd>& d);
  // Adds S_{i+1} · delta_u to Ŷ*(k+i) without a shift: a move made at the last sample.
  void AddToLastMove(const Eigen::Ref<const Eigen::VectorXd>& delta_u);

  StepResponseModel model_;
  DmcTuning tuning_;
  int ny_, nu_, nd_, horizon_;
  Eigen::MatrixXd dynamic_matrix_;
  Eigen::MatrixXd gain_;
  // The first nu rows of K, row-major: each MV's move is one dot product over P · ny.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> first_move_gain_;
  // K_Σ: the sum of first_move_gain_'s P column blocks (nu × ny), what it makes of an error
  // that is the same at every i (R, and d̂ in e_d).
  Eigen::MatrixXd summed_first_move_gain_;
  Eigen::VectorXd free_response_;  // (horizon + 1) · ny
  Eigen::VectorXd u_dmc_;
  Eigen::VectorXd last_disturbance_;
  Eigen::VectorXd delta_d_;
  Eigen::VectorXd zero_move_;
  std::optional<ConstrainedMoves> constrained_;  // with limits
  Eigen::VectorXd error_total_;          // e = e_m + e_d (Eq. 10), for the constrained problem
  Eigen::VectorXd setpoint_;             // R of the planned step
  Eigen::VectorXd unconstrained_first_;  // ΔU_m + ΔU_d
  // Bad measurements: the gains without each subset of droppable CVs, the CVs held
  // (predicted or dropped) and dropped for the next Plan, and d̂ of the last Plan.
  DroppedOutputGains dropped_gains_;
  OutputMask held_ = 0;
  OutputMask dropped_ = 0;
  Eigen::VectorXd last_estimate_;
  // A lossy path: per level of kControlLossLevels, HoldAwareGain's first moves and their
  // column-block sum; the level the next Plan uses (−1: the plain K).
  struct LossGains {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> first_move;
    Eigen::MatrixXd summed_first_move;
  };
  std::vector<LossGains> loss_gains_;
  int loss_level_ = -1;
};

}  // namespace neurodmc::controller
