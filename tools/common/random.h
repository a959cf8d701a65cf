#pragma once

#include <cstdint>
#include <random>

namespace neurodmc {

/// Part of neurodmc_common: what every layer may use (plant/ and learner/ draw from it).
/// A generator whose sequence the C++ standard fixes, so a seed gives the same run
/// on every platform (std::uniform_real_distribution is not fixed by the standard).
using Rng = std::mt19937_64;

/// Uniform in [lo, hi), from the top 53 bits of one draw.
inline double UniformReal(Rng& rng, double lo, double hi) {
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
}

/// Uniform integer in [0, n), n ≥ 1, by rejection (no modulo bias).
inline std::uint64_t UniformIndex(Rng& rng, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t draw = rng();
  while (draw >= limit) draw = rng();
  return draw % n;
}

}  // namespace neurodmc
