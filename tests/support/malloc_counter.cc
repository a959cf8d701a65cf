#include "tests/support/malloc_counter.h"

#include <cstdlib>

#include "tests/support/sanitizer.h"

// Under a sanitizer, which owns malloc (ASan, TSan), the counter uses the sanitizer's allocation
// hook instead of interposing malloc itself.
#if defined(NEURODMC_SANITIZER)
// The sanitizer runtime's hook (sanitizer/allocator_interface.h, which GCC does not ship).
// NOLINTNEXTLINE(readability-identifier-naming)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace {
thread_local bool counting = false;
thread_local std::size_t allocations = 0;
}  // namespace

#if defined(NEURODMC_SANITIZER)
namespace {
void CountAllocation(const volatile void*, std::size_t) {
  if (counting) ++allocations;
}
void IgnoreFree(const volatile void*) {}
// Installed before main; the sanitizer calls it on every malloc, calloc, realloc and new.
const int kHookInstalled = __sanitizer_install_malloc_and_free_hooks(CountAllocation, IgnoreFree);
}  // namespace
#else
extern "C" {
// glibc's own names for its allocator.
// NOLINTBEGIN(readability-identifier-naming)
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
// NOLINTEND(readability-identifier-naming)

// Defined in the executable, these take precedence over glibc's; they forward to the
// real allocator and count while a MallocCounter is alive.
void* malloc(std::size_t size) {
  if (counting) ++allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  if (counting) ++allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  if (counting) ++allocations;
  return __libc_realloc(pointer, size);
}
}
#endif

namespace neurodmc::testing {

MallocCounter::MallocCounter() {
  allocations = 0;
  counting = true;
}
MallocCounter::~MallocCounter() { counting = false; }
std::size_t MallocCounter::count() const { return allocations; }

bool MallocCounter::supported() {
#if defined(NEURODMC_SANITIZER)
  return kHookInstalled != 0;
#else
  return true;
#endif
}

}  // namespace neurodmc::testing
