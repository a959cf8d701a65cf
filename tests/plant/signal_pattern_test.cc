#include "plant/signal_pattern.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

namespace neurodmc::plant {
namespace {

TEST(SignalPatternTest, RandomStepsHoldLevelsWithinAmplitude) {
  const Eigen::MatrixXd levels = RandomSteps(300, 10, Eigen::Vector2d(0.5, 2.0), 7);
  ASSERT_EQ(levels.rows(), 300);
  ASSERT_EQ(levels.cols(), 2);
  for (int step = 0; step < 10; ++step) {
    for (int k = step * 30; k < step * 30 + 30; ++k) {
      EXPECT_EQ(levels(k, 0), levels(step * 30, 0));
      EXPECT_EQ(levels(k, 1), levels(step * 30, 1));
    }
    EXPECT_LE(std::abs(levels(step * 30, 0)), 0.5);
    EXPECT_LE(std::abs(levels(step * 30, 1)), 2.0);
    if (step > 0) {
      EXPECT_NE(levels(step * 30, 0), levels(step * 30 - 1, 0));
    }
  }
}

TEST(SignalPatternTest, SeedsReproduceAndDiffer) {
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_EQ(RandomSteps(100, 10, a, 3), RandomSteps(100, 10, a, 3));
  EXPECT_NE(RandomSteps(100, 10, a, 3), RandomSteps(100, 10, a, 4));
  RandomCycleSpec spec{107, 4, a, Eigen::Vector2d(0.3, 0.3), 21};
  EXPECT_EQ(MakeRandomCycle(spec, 2).disturbance, MakeRandomCycle(spec, 2).disturbance);
  EXPECT_NE(MakeRandomCycle(spec, 2).disturbance, MakeRandomCycle(spec, 3).disturbance);
  EXPECT_NE(MakeRandomCycle(spec, 2).setpoint, Eigen::MatrixXd::Zero(107, 2));
}

TEST(SignalPatternTest, TrainingPatternHasZeroSetpoints) {
  const SignalSchedule s = MakeTrainingPattern({300, 10, Eigen::VectorXd::Constant(1, 0.5), 11}, 2);
  EXPECT_EQ(s.num_samples(), 300);
  EXPECT_TRUE(s.setpoint.isZero(0.0));
  EXPECT_FALSE(s.disturbance.isZero(0.0));
}

TEST(SignalPatternTest, RejectsBadSpecs) {
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_THROW(RandomSteps(10, 11, a, 1), std::invalid_argument);
  EXPECT_THROW(RandomSteps(10, 0, a, 1), std::invalid_argument);
  EXPECT_THROW(RandomSteps(10, 2, -a, 1), std::invalid_argument);
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SignalPatternTest, CsvIsSampledWithZeroOrderHold) {
  const std::string path =
      WriteFile("pattern.csv", "time,feed,r1,r2\n0,0.1,0,0\n4,0.2,1,2\n9,-0.3,0,0\n12,0,0,0\n");
  const SignalSchedule s = ReadPatternCsv(path, 3.0, 1, 2);
  ASSERT_EQ(s.num_samples(), 4);                // 12 min at 3 min a sample
  EXPECT_DOUBLE_EQ(s.disturbance(0, 0), 0.1);   // t = 0
  EXPECT_DOUBLE_EQ(s.disturbance(1, 0), 0.1);   // t = 3 < 4
  EXPECT_DOUBLE_EQ(s.disturbance(2, 0), 0.2);   // t = 6
  EXPECT_DOUBLE_EQ(s.disturbance(3, 0), -0.3);  // t = 9
  EXPECT_DOUBLE_EQ(s.setpoint(2, 1), 2.0);
}

TEST(SignalPatternTest, CsvErrorsNameFileAndLine) {
  const std::string bad = WriteFile("bad.csv", "time,feed\n0,0.1\n3,abc\n");
  try {
    ReadPatternCsv(bad, 3.0, 1, 2);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadPatternCsv(WriteFile("w.csv", "t,a\n0,1,2,3,4\n"), 3.0, 1, 2),
               std::runtime_error);
  EXPECT_THROW(ReadPatternCsv(WriteFile("o.csv", "t,a\n0,1\n5,1\n4,1\n"), 3.0, 1, 2),
               std::runtime_error);
  EXPECT_THROW(ReadPatternCsv(WriteFile("n.csv", "t,a\n0,nan\n"), 3.0, 1, 2), std::runtime_error);
  EXPECT_THROW(ReadPatternCsv("/nonexistent/x.csv", 3.0, 1, 2), std::runtime_error);
}

// Found by tests/fuzz: a last time of 5e14 made the reader allocate a row per sample and
// run out of memory. More than kMaxPatternSamples is refused, and says why.
TEST(SignalPatternTest, APatternTooLongToHoldIsRefused) {
  const std::string path = WriteFile("long.csv", "time,d1\n0,0\n511111111111111,1\n");
  try {
    ReadPatternCsv(path, 3.0, 1, 2);
    FAIL() << "a pattern of 1.7e14 samples was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("long.csv:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time unit"), std::string::npos) << e.what();
  }
  // The longest one allowed still reads.
  const std::string longest =
      WriteFile("longest.csv", "time,d1\n0,0\n" + std::to_string(3 * kMaxPatternSamples) + ",1\n");
  EXPECT_EQ(ReadPatternCsv(longest, 3.0, 1, 2).num_samples(), kMaxPatternSamples);
}

}  // namespace
}  // namespace neurodmc::plant
