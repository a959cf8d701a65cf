#pragma once

#include <Eigen/Core>
#include <vector>

namespace neurodmc::learner {

/// The buffer and preprocessor (BPP) of Fig. 3: it keeps the recent measured
/// disturbances and hands the network the scaled D(k-n) for each configured delay n.
struct BppSpec {
  std::vector<int> delays;            ///< e.g. {0, 1, 2, 3}; each ≥ 0, strictly rising.
  Eigen::VectorXd disturbance_scale;  ///< one per disturbance, > 0: input = D / scale.
  /// How many samples back PastInput() can rebuild the input (the filtered update learns
  /// through the passes of U_n(k−1) … U_n(k−lookback)); ≥ 0.
  int lookback = 0;
  /// The input for each delay after the first is D(k−delays[n]) − D(k−delays[n−1]) instead
  /// of D(k−delays[n]): the same information, but a step then excites one input at a time,
  /// so gradient descent does not crawl along the steps' nearly equal delayed copies.
  bool differences = false;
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

  /// The input as it was @p samples_ago samples ago (0: input()), 0 ≤ samples_ago ≤
  /// lookback; entries older than the first Push() are zero. Real-time safe.
  void PastInput(int samples_ago, Eigen::Ref<Eigen::VectorXd> input) const;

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
