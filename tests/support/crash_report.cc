// Linked into every test binary: a test that crashes (SIGSEGV, SIGBUS, SIGFPE, SIGILL,
// SIGABRT) prints the stack of the crashing thread to stderr before it dies, so that a crash
// seen once in a CI log can be traced. ctest keeps that output; without this a segfault
// leaves only "Exception: SegFault" and the test's last line.
//
// Not under AddressSanitizer, whose own handler prints a better stack (with lines).
#include <execinfo.h>
#include <signal.h>
#include <unistd.h>

#include <cstring>

#include "tests/support/sanitizer.h"

#if !defined(NEURODMC_SANITIZER)
namespace {

constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

void WriteText(const char* text) {
  // Only async-signal-safe calls from here on: write(2) and backtrace_symbols_fd.
  const ssize_t ignored = write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

const char* SignalName(int signal_number) {
  switch (signal_number) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGABRT:
      return "SIGABRT";
    default:
      return "?";
  }
}

void ReportCrash(int signal_number) {
  WriteText("\n*** test binary crashed with ");
  WriteText(SignalName(signal_number));
  WriteText("; stack of the crashing thread (addr2line -e <binary> turns offsets into lines):\n");
  void* frames[64];
  const int depth = backtrace(frames, 64);
  backtrace_symbols_fd(frames, depth, STDERR_FILENO);
  // SA_RESETHAND restored the default action: re-raise, so that the exit status (and a core
  // dump, where enabled) is the crash's.
  raise(signal_number);
}

// backtrace() loads libgcc on first use, which may allocate: do it now, not in the handler.
[[maybe_unused]] const bool kInstalled = [] {
  void* warm_up[1];
  backtrace(warm_up, 1);
  // Its own stack, so that a stack overflow can still be reported.
  static char alternate_stack[64 * 1024];
  stack_t stack{};
  stack.ss_sp = alternate_stack;
  stack.ss_size = sizeof(alternate_stack);
  sigaltstack(&stack, nullptr);
  struct sigaction action {};
  action.sa_handler = ReportCrash;
  action.sa_flags = SA_RESETHAND | SA_ONSTACK;
  sigemptyset(&action.sa_mask);
  for (const int signal_number : kCrashSignals) sigaction(signal_number, &action, nullptr);
  return true;
}();

}  // namespace
#endif
