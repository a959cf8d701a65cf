#pragma once

#include <Eigen/Core>
#include <vector>

namespace neurodmc::learner {

/// The buffer and preprocessor (BPP) of Fig. 3: it keeps the recent measured
/// disturbances and hands the network the scaled D(k-n) for each configured delay n.
struct BppSpec {
  std::vector<int> delays;            ///< e.g. {0, 1, 2, 3}; each ≥ 0, strictly rising.
  Eigen::VectorXd disturbance_scale;  ///< one per disturbance, > 0: input = D / scale.
};

/// What a Bpp remembers between samples (for a checkpoint): the ring of past disturbances,
/// where its newest entry is, and the input made from them.
struct BppMemory {
  Eigen::MatrixXd history;
  int newest = 0;
  Eigen::VectorXd input;
};

class Bpp {
 public:
  /// @throws std::invalid_argument on empty or non-rising delays or a scale ≤ 0.
  explicit Bpp(BppSpec spec);

  /// Stores D(k). Until enough samples exist the older entries are zero (the steady
  /// state). Real-time safe.
  void Push(const Eigen::Ref<const Eigen::VectorXd>& disturbance);

  /// The network input: for each disturbance i (outer) and delay n (inner),
  /// D_i(k-n) / scale_i.
  const Eigen::VectorXd& input() const { return input_; }

  int num_disturbances() const { return static_cast<int>(spec_.disturbance_scale.size()); }
  int input_size() const { return static_cast<int>(input_.size()); }
  const BppSpec& spec() const { return spec_; }
  void Reset();

  BppMemory memory() const { return {history_, newest_, input_}; }
  /// @throws std::invalid_argument when @p memory is not of this BPP's sizes or not finite.
  void Restore(const BppMemory& memory);

 private:
  BppSpec spec_;
  Eigen::MatrixXd history_;  // rows = disturbances, cols = ring of past samples
  int newest_ = 0;
  Eigen::VectorXd input_;
};

}  // namespace neurodmc::learner
