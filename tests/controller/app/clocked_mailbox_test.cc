#include "controller/app/clocked_mailbox.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "tests/support/malloc_counter.h"

namespace neurodmc::controller {
namespace {

TEST(ClockedMailboxTest, AReadCopiesTheNewestSamples) {
  ClockedMailbox mailbox(ClockedInputs(2, 1, 0.5, 0.5));
  TickInputs tick = mailbox.MakeTickInputs();
  EXPECT_EQ(mailbox.Read(0.0, &tick), Rejection::kMissing);
  EXPECT_EQ(tick.sequence_number, 0u);
  EXPECT_EQ(mailbox.PutMeasurement(4, 12.0, Eigen::Vector2d(1, 2), 1.0), Rejection::kNone);
  EXPECT_EQ(mailbox.Read(1.1, &tick), Rejection::kMissing) << "no disturbance yet";
  EXPECT_EQ(tick.sequence_number, 4u) << "the held tick still names the measurement";
  EXPECT_EQ(mailbox.PutDisturbance(9, Eigen::VectorXd::Constant(1, 0.7), 1.0), Rejection::kNone);
  EXPECT_EQ(mailbox.PutMeasurement(5, 15.0, Eigen::Vector2d(3, 4), 1.2), Rejection::kNone);
  EXPECT_EQ(mailbox.Read(1.3, &tick), Rejection::kNone);
  EXPECT_EQ(tick.sequence_number, 5u);
  EXPECT_EQ(tick.sample_time, 15.0);
  EXPECT_EQ(tick.measurement, Eigen::Vector2d(3, 4));
  EXPECT_EQ(tick.disturbance, Eigen::VectorXd::Constant(1, 0.7));
  EXPECT_EQ(mailbox.Read(1.51, &tick), Rejection::kStale) << "the disturbance came at 1.0";
}

TEST(ClockedMailboxTest, ARefusedSampleLeavesTheSlotAsItWas) {
  ClockedMailbox mailbox(ClockedInputs(2, 0, 1.0, 1.0));
  TickInputs tick = mailbox.MakeTickInputs();
  ASSERT_EQ(mailbox.PutMeasurement(5, 15.0, Eigen::Vector2d(1, 2), 1.0), Rejection::kNone);
  EXPECT_EQ(mailbox.PutMeasurement(4, 12.0, Eigen::Vector2d(9, 9), 1.1), Rejection::kOutOfOrder);
  EXPECT_EQ(mailbox.PutMeasurement(6, 18.0, Eigen::Vector3d(1, 2, 3), 1.1),
            Rejection::kWrongLength);
  EXPECT_EQ(mailbox.Read(1.2, &tick), Rejection::kNone);
  EXPECT_EQ(tick.sequence_number, 5u);
  EXPECT_EQ(tick.measurement, Eigen::Vector2d(1, 2));
}

// A listener thread keeps writing while the clock reads: every read is one whole sample
// (both values of a sample are equal), never half of one and half of the next.
TEST(ClockedMailboxTest, ReadsAreWholeSamplesWhileAnotherThreadWrites) {
  ClockedMailbox mailbox(ClockedInputs(2, 0, 1e9, 1e9));
  ASSERT_EQ(mailbox.PutMeasurement(0, 0.0, Eigen::Vector2d(0, 0), 0.0), Rejection::kNone);
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t k = 1; k <= 20000; ++k) {
      const double v = static_cast<double>(k);
      (void)mailbox.PutMeasurement(k, v, Eigen::Vector2d(v, v), v);
    }
    done = true;
  });
  TickInputs tick = mailbox.MakeTickInputs();
  std::uint64_t last = 0;
  int reads = 0;
  int torn = 0;
  int backwards = 0;
  while (!done.load() || reads < 10) {
    if (mailbox.Read(0.0, &tick) != Rejection::kNone) ++torn;
    if (tick.measurement(0) != tick.measurement(1) ||
        tick.measurement(0) != static_cast<double>(tick.sequence_number)) {
      ++torn;
    }
    if (tick.sequence_number < last) ++backwards;
    last = tick.sequence_number;
    ++reads;
  }
  writer.join();
  EXPECT_EQ(torn, 0) << "of " << reads << " reads";
  EXPECT_EQ(backwards, 0) << "the newest only moves forward";
  ASSERT_EQ(mailbox.Read(0.0, &tick), Rejection::kNone);
  EXPECT_EQ(tick.sequence_number, 20000u);
}

TEST(ClockedMailboxTest, PutAndReadDoNotAllocateOnceFilled) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  ClockedMailbox mailbox(ClockedInputs(2, 1, 1.0, 1.0));
  TickInputs tick = mailbox.MakeTickInputs();
  const Eigen::VectorXd y = Eigen::Vector2d(1, 2);
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 0.5);
  (void)mailbox.PutMeasurement(0, 0.0, y, 0.0);
  (void)mailbox.PutDisturbance(0, d, 0.0);
  testing::MallocCounter counter;
  for (std::uint64_t k = 1; k < 20; ++k) {
    const double t = static_cast<double>(k);
    ASSERT_EQ(mailbox.PutMeasurement(k, t, y, t), Rejection::kNone);
    ASSERT_EQ(mailbox.PutDisturbance(k, d, t), Rejection::kNone);
    ASSERT_EQ(mailbox.Read(t, &tick), Rejection::kNone);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::controller
