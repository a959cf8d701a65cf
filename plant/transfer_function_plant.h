#pragma once

#include <Eigen/Core>
#include <vector>

#include "plant/plant.h"
#include "plant/transfer_function_matrix.h"

namespace neurodmc::plant {

/// A transfer-function-matrix plant, discretised exactly for a zero-order hold.
///
/// Each element τ ẋ = −x + K v(t − θ) with θ = (m + f)·T, 0 ≤ f < 1. Over one sample the
/// delayed input is v(k−m−1) for the first f·T and v(k−m) for the rest, so
///   x(k+1) = a x(k) + b_old v(k−m−1) + b_new v(k−m),
///   a = e^{−T/τ}, b_new = K(1 − e^{−(1−f)T/τ}), b_old = K(e^{−(1−f)T/τ} − a).
/// This is exact at every sample for any fractional dead time.
class TransferFunctionPlant final : public Plant {
 public:
  /// @throws std::invalid_argument when sample_time is not finite and > 0.
  TransferFunctionPlant(TransferFunctionMatrix model, double sample_time);

  int num_outputs() const override { return model_.num_outputs(); }
  int num_inputs() const override { return model_.num_inputs(); }
  int num_disturbances() const override { return model_.num_disturbances(); }
  double sample_time() const override { return sample_time_; }
  [[nodiscard]] AdvanceStatus Advance(const Eigen::Ref<const Eigen::VectorXd>& u,
                                      const Eigen::Ref<const Eigen::VectorXd>& d) override;
  const Eigen::VectorXd& output() const override { return output_; }
  void Reset() override;

  const TransferFunctionMatrix& model() const { return model_; }

 private:
  struct Element {
    int output;
    int column;
    int delay_samples;  // m
    double a;
    double b_old;  // weight of v(k − m − 1)
    double b_new;  // weight of v(k − m)
    double state = 0.0;
  };

  TransferFunctionMatrix model_;
  double sample_time_;
  std::vector<Element> elements_;
  Eigen::MatrixXd history_;  // rows = columns of the model; a ring of past held inputs
  int newest_ = 0;
  Eigen::VectorXd output_;
};

}  // namespace neurodmc::plant
