#pragma once

// NEURODMC_SANITIZER is defined when this file is compiled with a sanitizer that owns malloc
// and the deadly signals: AddressSanitizer (GCC says so with __SANITIZE_ADDRESS__, Clang with
// __has_feature(address_sanitizer)) or ThreadSanitizer (__SANITIZE_THREAD__,
// __has_feature(thread_sanitizer)).

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define NEURODMC_SANITIZER 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define NEURODMC_SANITIZER 1
#endif
#endif

// NEURODMC_THREAD_SANITIZER: ThreadSanitizer alone (it changes how signals are delivered).
#if defined(__SANITIZE_THREAD__)
#define NEURODMC_THREAD_SANITIZER 1
#endif
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define NEURODMC_THREAD_SANITIZER 1
#endif
#endif
