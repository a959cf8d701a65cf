#include "tools/launch/ise_summary.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/support/test_domain.h"

namespace neurodmc::launch {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + neurodmc::testing::TestLoopId(name) + ".json";
  std::ofstream(path) << text;
  return path;
}

TEST(IseSummaryTest, OneLinePerCycleWithItsTotal) {
  const std::string path =
      Write("ise_summary", R"({"samples": 4, "ise_per_cycle": [[1.5, 0.25], [0.5, 0.125]]})");
  EXPECT_EQ(IseSummary(path, "north"),
            "\nISE per cycle (loop 'north'):\n"
            "  cycle 1: 1.5 0.25   (total 1.75)\n"
            "  cycle 2: 0.5 0.125   (total 0.625)\n");
}

TEST(IseSummaryTest, AMissingFileIsSaidAndAnEmptyRunShowsNothing) {
  const std::string missing = ::testing::TempDir() + "no-such-summary.json";
  EXPECT_EQ(IseSummary(missing, "north"), "no summary at \"" + missing + "\"\n");
  EXPECT_EQ(IseSummary(Write("ise_none", R"({"samples": 0})"), "north"), "");
  EXPECT_EQ(IseSummary(Write("ise_broken", "{\"ise_per"), "north"), "");
  EXPECT_EQ(IseSummary(Write("ise_no_cycle", R"({"ise_per_cycle": []})"), "north"),
            "\nISE per cycle (loop 'north'):\n");
}

}  // namespace
}  // namespace neurodmc::launch
