#include "controller/dmc.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "controller/gain_problem.h"
#include "controller/hold_aware_gain.h"

namespace neurodmc::controller {

namespace {

void Require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument("Dmc: " + message);
}

}  // namespace

Dmc::Dmc(StepResponseModel model, DmcTuning tuning)
    : model_(std::move(model)), tuning_(std::move(tuning)) {
  model_.Validate();
  ny_ = model_.num_outputs();
  nu_ = model_.num_inputs();
  nd_ = model_.num_disturbances();
  horizon_ = model_.horizon;
  const int p = tuning_.prediction_horizon;
  const int n = tuning_.control_horizon;
  Require(p >= 1, "prediction horizon P must be ≥ 1, got " + std::to_string(p));
  Require(n >= 1 && n <= p, "control horizon N must be in [1, P = " + std::to_string(p) +
                                "], got " + std::to_string(n));
  Require(p <= horizon_, "prediction horizon P = " + std::to_string(p) +
                             " exceeds the model horizon " + std::to_string(horizon_));
  Require(tuning_.output_weights.size() == ny_,
          "|Γ| = " + std::to_string(tuning_.output_weights.size()) + " but there are " +
              std::to_string(ny_) + " CVs");
  Require(tuning_.move_suppression.size() == nu_,
          "|Λ| = " + std::to_string(tuning_.move_suppression.size()) + " but there are " +
              std::to_string(nu_) + " MVs");
  Require(tuning_.output_weights.allFinite() && (tuning_.output_weights.array() > 0.0).all(),
          "output weights Γ must be finite and > 0");
  Require(tuning_.move_suppression.allFinite() && (tuning_.move_suppression.array() >= 0.0).all(),
          "move suppression Λ must be finite and ≥ 0");

  // Eq. 5: A has P × N blocks; block (i, j) is S_{i−j+1} below the diagonal.
  dynamic_matrix_ = Eigen::MatrixXd::Zero(p * ny_, n * nu_);
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j <= std::min(i, n - 1); ++j) {
      dynamic_matrix_.block(i * ny_, j * nu_, ny_, nu_) = model_.input_step(i - j + 1);
    }
  }

  // Eq. 8 as the least-squares problem min ‖[ΓA; Λ] ΔU − [Γe; 0]‖, solved by
  // Householder QR: no normal equations, no explicit inverse.
  const GainProblem problem =
      MakeGainProblem(dynamic_matrix_, tuning_.output_weights, tuning_.move_suppression, p, n);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(problem.matrix);
  Require(qr.rank() == n * nu_, "[ΓA; Λ] is rank deficient (rank " + std::to_string(qr.rank()) +
                                    " < " + std::to_string(n * nu_) +
                                    "): an MV has no effect within P and Λ is 0");
  gain_ = qr.solve(problem.right);
  first_move_gain_ = gain_.topRows(nu_);
  summed_first_move_gain_ = Eigen::MatrixXd::Zero(nu_, ny_);
  for (int i = 0; i < p; ++i) summed_first_move_gain_ += first_move_gain_.middleCols(i * ny_, ny_);

  free_response_ = Eigen::VectorXd::Zero((horizon_ + 1) * ny_);
  u_dmc_ = Eigen::VectorXd::Zero(nu_);
  last_disturbance_ = Eigen::VectorXd::Zero(nd_);
  delta_d_ = Eigen::VectorXd::Zero(nd_);
  zero_move_ = Eigen::VectorXd::Zero(nu_);
  error_total_ = Eigen::VectorXd::Zero(p * ny_);
  setpoint_ = Eigen::VectorXd::Zero(ny_);
  unconstrained_first_ = Eigen::VectorXd::Zero(nu_);
  last_estimate_ = Eigen::VectorXd::Zero(ny_);
  if (!tuning_.limits.empty()) {
    try {
      tuning_.limits = tuning_.limits.Completed(nu_, ny_);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("Dmc: ") + e.what());
    }
    constrained_.emplace(dynamic_matrix_, tuning_.output_weights, tuning_.move_suppression,
                         tuning_.limits, ny_, nu_);
  }
}

DmcMoves Dmc::MakeMoves() const {
  DmcMoves moves;
  moves.delta_u_model = Eigen::VectorXd::Zero(nu_);
  moves.delta_u_disturbance = Eigen::VectorXd::Zero(nu_);
  moves.delta_u_total = Eigen::VectorXd::Zero(nu_);
  moves.u_dmc = Eigen::VectorXd::Zero(nu_);
  moves.disturbance_estimate = Eigen::VectorXd::Zero(ny_);
  moves.pinned = Eigen::VectorXd::Zero(nu_);
  return moves;
}

void Dmc::SetLimitOrigin(const Eigen::Ref<const Eigen::VectorXd>& u_origin,
                         const Eigen::Ref<const Eigen::VectorXd>& y_origin) {
  if (constrained_) constrained_->SetOrigin(u_origin, y_origin);
  dropped_gains_.SetOrigin(u_origin, y_origin);
}

void Dmc::PrepareDroppedOutputs(OutputMask droppable) {
  dropped_gains_ = DroppedOutputGains(
      dynamic_matrix_, tuning_.output_weights, tuning_.move_suppression, tuning_.limits,
      tuning_.prediction_horizon, tuning_.control_horizon, droppable);
}

void Dmc::PrepareControlLoss() {
  if (constrained_ || !loss_gains_.empty()) return;
  const int p = tuning_.prediction_horizon;
  for (double level : kControlLossLevels) {
    LossGains gains;
    gains.first_move = HoldAwareGain(model_, tuning_, level).topRows(nu_);
    gains.summed_first_move = Eigen::MatrixXd::Zero(nu_, ny_);
    for (int i = 0; i < p; ++i) {
      gains.summed_first_move += gains.first_move.middleCols(i * ny_, ny_);
    }
    loss_gains_.push_back(std::move(gains));
  }
}

void Dmc::SetControlLoss(double share) {
  loss_level_ = -1;
  for (std::size_t i = 0; i < loss_gains_.size(); ++i) {
    if (share >= kControlLossLevels[i]) loss_level_ = static_cast<int>(i);
  }
}

bool Dmc::SetOutputStates(OutputMask predicted, OutputMask dropped) {
  if (dropped != 0 && dropped_gains_.Find(dropped) == nullptr) return false;
  held_ = predicted | dropped;
  dropped_ = dropped;
  return true;
}

void Dmc::Restore(const DmcMemory& memory) {
  Require(memory.free_response.size() == free_response_.size() && memory.u_dmc.size() == nu_ &&
              memory.last_disturbance.size() == nd_,
          "the memory to restore is not of this controller's sizes");
  Require(memory.free_response.allFinite() && memory.u_dmc.allFinite() &&
              memory.last_disturbance.allFinite(),
          "the memory to restore is not finite");
  free_response_ = memory.free_response;
  u_dmc_ = memory.u_dmc;
  last_disturbance_ = memory.last_disturbance;
}

void Dmc::Reset() {
  last_estimate_.setZero();
  free_response_.setZero();
  u_dmc_.setZero();
  last_disturbance_.setZero();
}

DmcStatus Dmc::Step(const Eigen::Ref<const Eigen::VectorXd>& y,
                    const Eigen::Ref<const Eigen::VectorXd>& d,
                    const Eigen::Ref<const Eigen::VectorXd>& r, DmcMoves* moves) {
  const DmcStatus status = Plan(y, d, r, moves);
  if (status == DmcStatus::kOk) Commit(zero_move_, zero_move_, moves);
  return status;
}

DmcStatus Dmc::Plan(const Eigen::Ref<const Eigen::VectorXd>& y,
                    const Eigen::Ref<const Eigen::VectorXd>& d,
                    const Eigen::Ref<const Eigen::VectorXd>& r, DmcMoves* moves) {
  if (y.size() != ny_ || d.size() != nd_ || r.size() != ny_ || moves->delta_u_total.size() != nu_ ||
      moves->disturbance_estimate.size() != ny_ || moves->pinned.size() != nu_) {
    return DmcStatus::kBadInputSize;
  }
  if (!y.allFinite() || !d.allFinite() || !r.allFinite()) return DmcStatus::kNonFiniteInput;
  const int p = tuning_.prediction_horizon;

  AddMeasuredDisturbance(d);

  moves->disturbance_estimate = y - free_response_.head(ny_);  // Eq. 9
  if (held_ != 0) {
    // A CV without a good reading is predicted: the model's Ŷ*(k) with the last d̂, so its
    // estimate holds (BAD_VALUES.md).
    for (int i = 0; i < ny_; ++i) {
      if (held_ & (OutputMask{1} << i)) moves->disturbance_estimate[i] = last_estimate_[i];
    }
  }
  last_estimate_ = moves->disturbance_estimate;
  const DroppedOutputGains::Gains* reduced = dropped_ ? dropped_gains_.Find(dropped_) : nullptr;
  const LossGains* lossy =
      loss_level_ >= 0 ? &loss_gains_[static_cast<std::size_t>(loss_level_)] : nullptr;
  const auto& first_move_gain = reduced ? reduced->first_move
                                : lossy ? lossy->first_move
                                        : first_move_gain_;
  const auto& summed_first_move_gain = reduced ? reduced->summed_first_move
                                       : lossy ? lossy->summed_first_move
                                               : summed_first_move_gain_;
  // Eqs. 10-11 without forming e_m and e_d: with e_m(i) = R − Ŷ*(k+i) and e_d(i) = −d̂(k)
  // for i = 1..P, K e_m = K_Σ R − K Ŷ*(k+1 … k+P) (a contiguous slice of the free response)
  // and K e_d = −K_Σ d̂(k).
  const auto predicted = free_response_.segment(ny_, p * ny_);
  moves->delta_u_model.noalias() = summed_first_move_gain * r;
  moves->delta_u_model.noalias() -= first_move_gain * predicted;
  moves->delta_u_disturbance.noalias() = -summed_first_move_gain * moves->disturbance_estimate;
  if (constrained_) {
    for (int i = 0; i < p; ++i) {
      error_total_.segment(i * ny_, ny_) =
          r - moves->disturbance_estimate - predicted.segment(i * ny_, ny_);
    }
  }
  setpoint_ = r;
  return DmcStatus::kOk;
}

void Dmc::Commit(const Eigen::Ref<const Eigen::VectorXd>& u_network,
                 const Eigen::Ref<const Eigen::VectorXd>& u_network_before, DmcMoves* moves) {
  unconstrained_first_ = moves->delta_u_model + moves->delta_u_disturbance;
  moves->constrained = false;
  moves->qp_failed = false;
  moves->pinned.setZero();
  DroppedOutputGains::Gains* reduced = dropped_ ? dropped_gains_.Find(dropped_) : nullptr;
  std::optional<ConstrainedMoves>& chosen = reduced ? reduced->constrained : constrained_;
  ConstrainedMoves* problem = chosen ? &*chosen : nullptr;
  if (problem) {
    const ConstrainedMove solved =
        problem->Solve(error_total_, setpoint_, u_dmc_, u_network, u_network_before,
                       unconstrained_first_, moves->delta_u_total);
    moves->constrained = solved.constrained;
    moves->qp_failed = solved.fallback;
    // No limit active: K e itself (the problem's solution equals it to round-off).
    if (!solved.constrained) moves->delta_u_total = unconstrained_first_;
    if (solved.constrained) {
      for (int i = 0; i < nu_; ++i) {
        const double free = unconstrained_first_[i];
        const double scale = std::max(1.0, std::abs(free));
        moves->pinned[i] = std::abs(moves->delta_u_total[i] - free) > 1e-9 * scale ? 1.0 : 0.0;
      }
    }
  } else {
    moves->delta_u_total = unconstrained_first_;
  }
  u_dmc_ += moves->delta_u_total;
  moves->u_dmc = u_dmc_;
  ApplyMove(moves->delta_u_total);
}

bool Dmc::CorrectLastMove(const Eigen::Ref<const Eigen::VectorXd>& correction) {
  if (correction.size() != nu_ || !correction.allFinite()) return false;
  u_dmc_ += correction;
  AddToLastMove(correction);
  return true;
}

bool Dmc::StartFrom(const Eigen::Ref<const Eigen::VectorXd>& u_dmc) {
  if (u_dmc.size() != nu_ || !u_dmc.allFinite()) return false;
  u_dmc_ = u_dmc;
  return true;
}

DmcStatus Dmc::Idle(const Eigen::Ref<const Eigen::VectorXd>& d) {
  if (d.size() != nd_) return DmcStatus::kBadInputSize;
  if (!d.allFinite()) return DmcStatus::kNonFiniteInput;
  AddMeasuredDisturbance(d);
  ApplyMove(zero_move_);
  return DmcStatus::kOk;
}

void Dmc::AddMeasuredDisturbance(const Eigen::Ref<const Eigen::VectorXd>& d) {
  if (tuning_.feedforward && nd_ > 0) {
    // The measured change Δd(k) moves the outputs from k+1 on: Ŷ*(k+i) += S^d_i Δd(k).
    delta_d_ = d - last_disturbance_;
    free_response_.segment(ny_, horizon_ * ny_).noalias() += model_.disturbance_steps * delta_d_;
  }
  last_disturbance_ = d;
}

void Dmc::ApplyMove(const Eigen::VectorXd& delta_u) {
  // Shift one sample: Ŷ*(k+1+i | k+1) = Ŷ*(k+1+i | k) + S_{i+1} ΔU(k); past the horizon
  // the response is settled, so the last entry repeats and takes S_horizon.
  double* data = free_response_.data();
  std::memmove(data, data + ny_, sizeof(double) * static_cast<std::size_t>(horizon_ * ny_));
  AddToLastMove(delta_u);
}

void Dmc::AddToLastMove(const Eigen::Ref<const Eigen::VectorXd>& delta_u) {
  free_response_.head(horizon_ * ny_).noalias() += model_.input_steps * delta_u;
  free_response_.tail(ny_).noalias() += model_.input_step(horizon_) * delta_u;
}

}  // namespace neurodmc::controller
