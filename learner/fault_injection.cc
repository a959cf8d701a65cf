#include "learner/fault_injection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/random.h"

namespace neurodmc::learner {

int ZeroRandomWeights(Mlp* network, double fraction, std::uint64_t seed) {
  if (network == nullptr) throw std::invalid_argument("ZeroRandomWeights: network is null");
  if (!(fraction >= 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("ZeroRandomWeights: fraction must be in [0, 1], got " +
                                std::to_string(fraction));
  }
  // Every weight, bias weights included, gets one flat index: layer by layer, each matrix in
  // storage (column-major) order.
  std::vector<double*> slots;
  slots.reserve(static_cast<std::size_t>(network->num_weights()));
  for (Eigen::MatrixXd& w : network->mutable_weights()) {
    for (Eigen::Index i = 0; i < w.size(); ++i) slots.push_back(w.data() + i);
  }
  const std::size_t n = slots.size();
  const auto count =
      std::min(n, static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n))));
  // Partial Fisher-Yates: the first `count` slots become a uniform sample without repeats.
  Rng rng(seed);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(UniformIndex(rng, n - i));
    std::swap(slots[i], slots[j]);
    *slots[i] = 0.0;
  }
  return static_cast<int>(count);
}

}  // namespace neurodmc::learner
