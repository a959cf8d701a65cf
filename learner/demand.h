#pragma once

#include <cstdio>
#include <cstdlib>

namespace neurodmc::learner {

/// An internal invariant on the real-time path: a wrong size is a programming error, and
/// letting Eigen resize would allocate, so stop loudly instead (Drake's DRAKE_DEMAND).
/// User errors are checked in constructors and throw; this is for what they cannot catch.
inline void Demand(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "neurodmc::learner: failed invariant: %s\n", what);
  std::abort();
}

}  // namespace neurodmc::learner
