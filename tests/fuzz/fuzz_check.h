#pragma once

// A fuzzer's own findings: a broken invariant aborts, so that libFuzzer keeps the input that
// broke it as a crash (as it does for a sanitizer's report).

#include <cstdio>
#include <cstdlib>

#define NEURODMC_FUZZ_EXPECT(condition, what)                                                     \
  do {                                                                                            \
    if (!(condition)) {                                                                           \
      std::fprintf(stderr, "fuzz invariant broken at %s:%d: %s (%s)\n", __FILE__, __LINE__, what, \
                   #condition);                                                                   \
      std::abort();                                                                               \
    }                                                                                             \
  } while (false)
