#pragma once

#include <cstdint>

#include "learner/mlp.h"

namespace neurodmc::learner {

/// Sets exactly round(fraction · num_weights) weights, chosen at random with the given
/// seed, to zero (Fig. 8c). Returns how many it zeroed.
/// @throws std::invalid_argument when fraction is outside [0, 1].
int ZeroRandomWeights(Mlp* network, double fraction, std::uint64_t seed);

}  // namespace neurodmc::learner
