// The crash report that every test binary links (crash_report.cc): a crash names its signal
// and prints a stack, and still ends the process with that signal.
#include <gtest/gtest.h>
#include <signal.h>

#include "tests/support/sanitizer.h"

namespace {

#if !defined(NEURODMC_SANITIZER)
void CrashOnPurpose(int signal_number) { raise(signal_number); }
#endif

TEST(CrashReportTest, ACrashNamesItsSignalPrintsTheStackAndStillDiesOfIt) {
#if defined(NEURODMC_SANITIZER)
  GTEST_SKIP() << "the sanitizer reports crashes itself";
#else
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(CrashOnPurpose(SIGSEGV), ::testing::KilledBySignal(SIGSEGV),
              "crashed with SIGSEGV; stack of the crashing thread.*\n.*neurodmc_support_test"
              ".*\n.*gsignal.*\n.*neurodmc_support_test\\(");
  EXPECT_EXIT(CrashOnPurpose(SIGABRT), ::testing::KilledBySignal(SIGABRT), "crashed with SIGABRT");
#endif
}

}  // namespace
