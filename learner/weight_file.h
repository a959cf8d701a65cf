#pragma once

#include <string>

#include "learner/mlp.h"

namespace neurodmc::learner {

/// The version written in the first line of every weight file.
inline constexpr int kWeightFileVersion = 1;

/// Writes the network (layer sizes, bias flag, every weight with 17 significant
/// digits, so that a reload is bit-identical). The write is atomic: a temporary file
/// in the same folder, flushed, then renamed over `path`.
/// @throws std::runtime_error when the file cannot be written.
void SaveWeights(const Mlp& network, const std::string& path);

/// Reads a weight file written by SaveWeights.
/// @throws std::runtime_error naming the file and the reason (missing, wrong version,
/// malformed, non-finite weight).
Mlp LoadWeights(const std::string& path);

}  // namespace neurodmc::learner
