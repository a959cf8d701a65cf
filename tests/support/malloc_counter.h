#pragma once

#include <cstddef>

namespace neurodmc::testing {

/// Counts heap allocations made on this thread while it is alive, like Drake's
/// LimitMalloc. It interposes malloc/calloc/realloc (glibc), so it sees Eigen's
/// allocations as well as operator new. Under AddressSanitizer, which owns malloc, it
/// counts through the sanitizer's allocation hook instead; supported() says whether that
/// hook is in (tests skip if not).
class MallocCounter {
 public:
  MallocCounter();
  ~MallocCounter();
  MallocCounter(const MallocCounter&) = delete;
  MallocCounter& operator=(const MallocCounter&) = delete;

  std::size_t count() const;
  static bool supported();
};

}  // namespace neurodmc::testing
