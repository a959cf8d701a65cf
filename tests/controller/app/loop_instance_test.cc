#include "controller/app/loop_instance.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <limits>

#include "learner/weight_file.h"
#include "tests/controller/app/app_test_support.h"
#include "tests/support/eigen_vectors.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::controller {
namespace {

using testing::kFixedDisturbance;
using testing::kFixedMeasurement;
using testing::kNoReadback;
using testing::MakeTestLoop;
using testing::TestLoopOptions;

// The same loop's ControllerNode run by hand: what the loop must have computed.
ControllerNode Twin(bool learning = true) {
  return ControllerNode(testing::WoodBerryNeuralDmc(true), learning);
}

using neurodmc::testing::ToVector;

TEST(LoopInstanceTest, TriggeredAnswersEachPairAsTheNodeDoes) {
  auto loop = MakeTestLoop("loop-a");
  ControllerNode twin = Twin();
  LoopReport report;
  ASSERT_TRUE(loop->OnSetPoint(Eigen::Vector2d(0.5, -0.5)));
  twin.OnSetPoint(Eigen::Vector2d(0.5, -0.5));
  for (std::uint64_t k = 0; k < 3; ++k) {
    EXPECT_FALSE(loop->OnDisturbance(k, kFixedDisturbance, 0.0, &report));  // waits for k
    ASSERT_TRUE(loop->OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement, kNoReadback,
                                    0.0, &report));
    twin.OnDisturbance(k, kFixedDisturbance);
    const auto expected = twin.OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement);
    EXPECT_EQ(report.loop_id, "loop-a");
    EXPECT_EQ(report.sequence_number, k);
    EXPECT_EQ(report.sample_time, 3.0 * static_cast<double>(k));
    EXPECT_TRUE(report.publish_control);
    EXPECT_TRUE(report.accepted);
    EXPECT_EQ(report.handled, k + 1);
    EXPECT_EQ(report.u, ToVector(*expected->u));
    EXPECT_EQ(report.u_network, ToVector(expected->step->u_network));
    EXPECT_EQ(report.delta_u_disturbance, ToVector(expected->step->dmc.delta_u_disturbance));
    EXPECT_EQ(report.setpoint, (std::vector<double>{0.5, -0.5}));
    EXPECT_EQ(report.training_error, expected->step->training_error);
    EXPECT_EQ(report.counters.samples, k + 1);
    EXPECT_TRUE(report.learning);
    EXPECT_TRUE(report.auto_mode);
  }
  EXPECT_EQ(loop->handled(), 3u);
  EXPECT_FALSE(loop->Tick(1.0, &report)) << "a triggered loop has no clock";
}

TEST(LoopInstanceTest, TriggeredRejectionIsAnsweredWithTheHeldMvs) {
  auto loop = MakeTestLoop("loop-a");
  LoopReport report;
  (void)loop->OnDisturbance(0, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(loop->OnMeasurement(0, 0.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  const std::vector<double> held = report.u;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(loop->OnMeasurement(1, 3.0, Eigen::Vector2d(nan, 0.0), kNoReadback, 0.0, &report));
  EXPECT_FALSE(report.accepted);
  EXPECT_TRUE(report.publish_control);
  EXPECT_EQ(report.u, held);
  EXPECT_EQ(report.counters.rejected, 1u);
  EXPECT_EQ(report.training_error, 0.0);
  // Sample 0 again: the last one used, so a duplicate, answered again with the same MVs.
  ASSERT_TRUE(loop->OnMeasurement(0, 0.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  EXPECT_FALSE(report.accepted);
  EXPECT_EQ(report.u, held);
  EXPECT_TRUE(report.publish_control);
  EXPECT_EQ(report.counters.rejected, 1u) << "a re-offer is answered, not counted as rejected";
}

TEST(LoopInstanceTest, ClockedKeepsSamplesInItsMailboxAndTheTickSteps) {
  auto loop = MakeTestLoop("loop-c", testing::Clocked(0.5));
  LoopReport report;
  ASSERT_TRUE(loop->Tick(10.0, &report));  // nothing yet: the MVs are held
  EXPECT_FALSE(report.accepted);
  EXPECT_TRUE(report.publish_control);
  EXPECT_EQ(report.counters.late, 1u);
  EXPECT_EQ(report.sequence_number, 0u);

  EXPECT_FALSE(loop->OnMeasurement(7, 21.0, kFixedMeasurement, kNoReadback, 10.1, &report))
      << "only kept";
  EXPECT_FALSE(loop->OnDisturbance(3, kFixedDisturbance, 10.1, &report));
  ASSERT_TRUE(loop->Tick(10.2, &report));
  EXPECT_TRUE(report.accepted);
  EXPECT_EQ(report.sequence_number, 7u);  // the measurement's, whatever the disturbance's
  EXPECT_EQ(report.sample_time, 21.0);
  EXPECT_EQ(report.counters.samples, 1u);

  // The same step as a node stepping on those values.
  ControllerNode twin = Twin();
  const NodeOutput expected = twin.StepOn(7, 21.0, kFixedMeasurement, kFixedDisturbance);
  EXPECT_EQ(report.u, ToVector(*expected.u));

  ASSERT_TRUE(loop->Tick(10.7, &report));  // 0.6 s old: stale, held
  EXPECT_FALSE(report.accepted);
  EXPECT_EQ(report.u, ToVector(*expected.u));
  EXPECT_EQ(report.counters.late, 2u);
  EXPECT_EQ(loop->handled(), 3u);  // every tick is answered
}

TEST(LoopInstanceTest, ClockedRefusesABadSampleAndKeepsTheGoodOne) {
  auto loop = MakeTestLoop("loop-c", testing::Clocked(0.5));
  LoopReport report;
  EXPECT_FALSE(loop->OnMeasurement(5, 15.0, kFixedMeasurement, kNoReadback, 1.0, &report));
  EXPECT_FALSE(loop->OnDisturbance(5, kFixedDisturbance, 1.0, &report));
  EXPECT_FALSE(loop->OnMeasurement(6, 18.0, Eigen::Vector3d(1, 2, 3), kNoReadback, 1.1, &report));
  ASSERT_TRUE(loop->Tick(1.2, &report));
  EXPECT_TRUE(report.accepted);
  EXPECT_EQ(report.sequence_number, 5u);
}

TEST(LoopInstanceTest, CommandsSwitchLearningAndModeOnceEach) {
  auto loop = MakeTestLoop("loop-a");
  LoopReport report;
  loop->OnCommand({1, LoopCommand::Kind::kLearningOff, ""});
  (void)loop->OnDisturbance(0, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(loop->OnMeasurement(0, 0.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  EXPECT_FALSE(report.learning);

  loop->OnCommand({2, LoopCommand::Kind::kManual, ""});
  const std::vector<double> held = report.u;
  (void)loop->OnDisturbance(1, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(loop->OnMeasurement(1, 3.0, Eigen::Vector2d(1.0, 1.0), kNoReadback, 0.0, &report));
  EXPECT_FALSE(report.auto_mode);
  EXPECT_EQ(report.u, held) << "manual holds the MVs";

  loop->OnCommand({2, LoopCommand::Kind::kAuto, ""});  // a repeat of id 2: ignored
  (void)loop->OnDisturbance(2, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(loop->OnMeasurement(2, 6.0, Eigen::Vector2d(1.0, 1.0), kNoReadback, 0.0, &report));
  EXPECT_FALSE(report.auto_mode);

  loop->OnCommand({3, LoopCommand::Kind::kAuto, ""});
  loop->OnCommand({4, LoopCommand::Kind::kLearningOn, ""});
  (void)loop->OnDisturbance(3, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(loop->OnMeasurement(3, 9.0, Eigen::Vector2d(1.0, 1.0), kNoReadback, 0.0, &report));
  EXPECT_TRUE(report.auto_mode);
  EXPECT_TRUE(report.learning);
  EXPECT_NE(report.u, held);
}

TEST(LoopInstanceTest, SaveAndResetWeightsOnCommand) {
  const std::string folder = testing::TestFolder("loop-instance-commands");
  auto loop = MakeTestLoop("loop-a");
  loop->OnCommand({1, LoopCommand::Kind::kSaveWeights, folder + "/start.txt"});
  const learner::Mlp start = learner::LoadWeights(folder + "/start.txt");
  EXPECT_EQ(start.weights(), testing::WoodBerryNeuralDmc(true).learner().network().weights());

  loop->OnCommand({2, LoopCommand::Kind::kResetWeights, ""});  // seed 1, scale 0.01
  loop->OnCommand({3, LoopCommand::Kind::kSaveWeights, folder + "/reset.txt"});
  learner::Mlp expected({4, 10, 2});
  expected.InitializeRandom(1, 0.01);
  EXPECT_EQ(learner::LoadWeights(folder + "/reset.txt").weights(), expected.weights());
}

TEST(LoopInstanceTest, CheckpointsAreQueuedOnTheControlPathAndWrittenLater) {
  const std::string folder = testing::TestFolder("loop-instance-checkpoints");
  const std::string file = folder + "/weights.txt";
  auto loop = MakeTestLoop("loop-a", testing::Checkpointed(file, 2));
  ControllerNode twin = Twin();
  LoopReport report;
  std::vector<std::vector<Eigen::MatrixXd>> due;  // the twin's weights at each due checkpoint
  for (std::uint64_t k = 0; k < 4; ++k) {
    (void)loop->OnDisturbance(k, kFixedDisturbance, 0.0, &report);
    ASSERT_TRUE(loop->OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement, kNoReadback,
                                    0.0, &report));
    twin.OnDisturbance(k, kFixedDisturbance);
    (void)twin.OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement);
    EXPECT_EQ(report.checkpoint_due, k % 2 == 1) << "sample " << k;
    if (report.checkpoint_due) {
      loop->QueueCheckpoint();
      due.push_back(twin.controller().learner().network().weights());
    }
  }
  EXPECT_FALSE(std::filesystem::exists(file)) << "nothing is written on the control path";
  ASSERT_TRUE(loop->SavePendingCheckpoint());
  EXPECT_EQ(learner::LoadWeights(file).weights(), due[0]);  // the oldest first
  ASSERT_TRUE(loop->SavePendingCheckpoint());
  EXPECT_EQ(learner::LoadWeights(file).weights(), due[1]);
  EXPECT_FALSE(loop->SavePendingCheckpoint()) << "the queue is empty";
  EXPECT_NE(due[0], due[1]) << "learning moved the weights between checkpoints";

  (void)loop->OnDisturbance(4, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(loop->OnMeasurement(4, 12.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  twin.OnDisturbance(4, kFixedDisturbance);
  (void)twin.OnMeasurement(4, 12.0, kFixedMeasurement);
  loop->SaveAtExit();
  EXPECT_EQ(learner::LoadWeights(file).weights(), twin.controller().learner().network().weights());
}

TEST(LoopInstanceTest, AFullQueueWaitsForRoomUntilStopped) {
  const std::string folder = testing::TestFolder("loop-instance-queue");
  auto loop = MakeTestLoop("loop-a", testing::Checkpointed(folder + "/w.txt", 1));
  loop->QueueCheckpoint();
  loop->QueueCheckpoint();  // the queue holds two
  auto third = std::async(std::launch::async, [&] { loop->QueueCheckpoint(); });
  EXPECT_EQ(third.wait_for(std::chrono::milliseconds(50)), std::future_status::timeout)
      << "a full queue must wait, not drop a checkpoint";
  ASSERT_TRUE(loop->SavePendingCheckpoint());
  ASSERT_EQ(third.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  EXPECT_TRUE(loop->SavePendingCheckpoint());
  EXPECT_TRUE(loop->SavePendingCheckpoint()) << "the third was queued once there was room";
  EXPECT_FALSE(loop->SavePendingCheckpoint());

  loop->QueueCheckpoint();
  loop->QueueCheckpoint();
  auto blocked = std::async(std::launch::async, [&] { loop->QueueCheckpoint(); });
  loop->StopCheckpoints();  // the exit: a waiting callback returns
  ASSERT_EQ(blocked.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  loop->SaveAtExit();
  EXPECT_FALSE(loop->SavePendingCheckpoint());
}

// The loop's per-sample handling allocates nothing once warmed up, in both modes; queueing a
// checkpoint is a copy into a slot made at construction.
TEST(LoopInstanceTest, PerSampleHandlingDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  const std::string folder = testing::TestFolder("loop-instance-malloc");
  auto triggered = MakeTestLoop("loop-t", testing::Checkpointed(folder + "/t.txt", 4));
  auto clocked = MakeTestLoop("loop-c", testing::Clocked(100.0));
  LoopReport report;
  std::size_t allocations = 0;
  for (std::uint64_t k = 0; k < 40; ++k) {
    const double t = 3.0 * static_cast<double>(k);
    {
      testing::MallocCounter counter;
      (void)triggered->OnDisturbance(k, kFixedDisturbance, t, &report);
      ASSERT_TRUE(triggered->OnMeasurement(k, t, kFixedMeasurement, kNoReadback, t, &report));
      if (report.checkpoint_due) triggered->QueueCheckpoint();
      (void)clocked->OnMeasurement(k, t, kFixedMeasurement, kNoReadback, t, &report);
      (void)clocked->OnDisturbance(k, kFixedDisturbance, t, &report);
      ASSERT_TRUE(clocked->Tick(t + 0.5, &report));
      ASSERT_TRUE(report.accepted);
      if (k >= 8) allocations += counter.count();  // after a warm-up of 8 samples
    }
    // What the main thread does, uncounted: write the queued checkpoints.
    while (triggered->SavePendingCheckpoint()) {
    }
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::filesystem::exists(folder + "/t.txt"));
}

}  // namespace
}  // namespace neurodmc::controller
