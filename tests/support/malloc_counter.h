#pragma once

#include <cstddef>

namespace neurodmc::testing {

/// Counts heap allocations made on this thread while it is alive, like Drake's
/// LimitMalloc. It interposes malloc/calloc/realloc (glibc), so it sees Eigen's
/// allocations as well as operator new. Under AddressSanitizer the interposition is
/// off and supported() is false: tests then skip.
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
