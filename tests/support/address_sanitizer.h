#pragma once

// NEURODMC_ADDRESS_SANITIZER is defined when this file is compiled with AddressSanitizer:
// GCC says so with __SANITIZE_ADDRESS__, Clang with __has_feature(address_sanitizer).

#if defined(__SANITIZE_ADDRESS__)
#define NEURODMC_ADDRESS_SANITIZER 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NEURODMC_ADDRESS_SANITIZER 1
#endif
#endif
