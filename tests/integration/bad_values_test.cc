// Bad CV readings with the real processes: the plant's x_B reads NaN over 20 samples
// (neurodmc-plant --bad-reading); the controller (tools/scenarios/wood_berry_bad_values.yaml)
// predicts it for 3 samples, drops it, and takes it back when it is good again, answering
// every sample; the monitor records each CV's state and draws it under the CV trends.
#include <gtest/gtest.h>

#include "tests/integration/log_database.h"
#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

std::string BadValuesScenario() {
  return std::string(NEURODMC_SOURCE_DIR) + "/tools/scenarios/wood_berry_bad_values.yaml";
}

TEST(BadValuesLoopTest, PredThenDropThenBackInControlOverDds) {
  const std::string folder = TestFolder("bad_values");
  process::ChildProcess launch(
      {Binary("neurodmc-launch"), BadValuesScenario(), "--domain", std::to_string(TestDomain()),
       "--loop-id", TestLoopId("bad"), "--out", folder, "--lockstep", "--cycles", "1",
       "--bad-reading", "x_B:100:120"},
      folder + ".launch.log");
  const auto code = launch.Wait(180s);
  ASSERT_TRUE(code.has_value()) << ReadFile(folder + ".launch.log");
  ASSERT_EQ(*code, 0) << ReadFile(folder + ".launch.log") << ReadFile(folder + "/controller.log");

  LogDatabase db(folder + "/log.sqlite");
  ASSERT_TRUE(db.ok());
  // x_B's state per sample, from the statuses the monitor recorded.
  const std::vector<std::string> states =
      db.Column("SELECT json_extract(cv_state, '$[1]') FROM controller_status ORDER BY seq");
  ASSERT_GE(states.size(), 300u);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const char* expected = k < 100 || k >= 120 ? "0" : k < 103 ? "1" : "2";
    EXPECT_EQ(states[k], expected) << "sample " << k;
  }
  EXPECT_EQ(db.Number("SELECT count(*) FROM controller_status WHERE accepted = 0"), 0);
  EXPECT_EQ(db.Number("SELECT max(bad_reads) FROM controller_status"), 20);
  EXPECT_EQ(db.Number("SELECT count(*) FROM controller_status WHERE "
                      "json_extract(cv_state, '$[0]') != 0"),
            0);  // x_D stayed good: no shed
  // Learning paused from the first bad read to the end of the ramp back (5 samples).
  EXPECT_EQ(db.Number("SELECT count(*) FROM controller_status WHERE seq >= 100 AND seq < 124 "
                      "AND training_error != 0"),
            0);
  EXPECT_GT(db.Number("SELECT count(*) FROM controller_status WHERE seq >= 130 AND "
                      "training_error != 0"),
            100);
  const std::string controller_log = ReadFile(folder + "/controller.log");
  EXPECT_NE(controller_log.find("x_B GOOD → PRED at sample 100"), std::string::npos)
      << controller_log;
  EXPECT_NE(controller_log.find("x_B PRED → DROP at sample 103"), std::string::npos);
  EXPECT_NE(controller_log.find("x_B DROP → GOOD at sample 120"), std::string::npos);
  // The picture: each CV's state under the trends.
  EXPECT_TRUE(FileContains(folder + "/plots/trace.csv", "cv_state:x_B"));
  EXPECT_TRUE(std::filesystem::exists(folder + "/plots/cvs.png"));
}

}  // namespace
}  // namespace neurodmc::testing
