#include "controller/app/loop_instance.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <limits>

#include "controller/app/controller_checkpoint.h"
#include "learner/weight_file.h"
#include "tests/controller/app/app_test_support.h"
#include "tests/support/eigen_vectors.h"
#include "tests/support/log_capture.h"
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

std::size_t Occurrences(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// Weights gone bad (a NaN): the supervisor rolls back at the next step, which the report
// shows (learning_paused, rollbacks) and the log says once; LEARNING_ON resumes, and so does
// RESET_WEIGHTS.
TEST(LoopInstanceTest, ARollbackIsReportedOnceAndLearningOnResumes) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true);
  node.mutable_controller().mutable_learner().mutable_network().mutable_weights()[1](0, 3) =
      std::numeric_limits<double>::quiet_NaN();
  LoopSettings settings;
  settings.loop_id = "loop-s";
  LoopInstance loop(std::move(settings), std::move(node), std::nullopt);
  testing::LogCapture log;
  LoopReport report;
  std::uint64_t k = 0;
  const auto step = [&] {
    (void)loop.OnDisturbance(k, kFixedDisturbance, 0.0, &report);
    const bool answered = loop.OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement,
                                             kNoReadback, 0.0, &report);
    ++k;
    return answered;
  };
  ASSERT_TRUE(step());
  EXPECT_TRUE(report.accepted);
  EXPECT_TRUE(report.learning_paused);
  EXPECT_TRUE(report.learning) << "the operator's switch stays on";
  EXPECT_EQ(report.counters.rollbacks, 1u);
  for (double u : report.u) EXPECT_TRUE(std::isfinite(u));
  for (double u : report.u_network) EXPECT_TRUE(std::isfinite(u));
  ASSERT_TRUE(step());
  ASSERT_TRUE(step());
  EXPECT_TRUE(report.learning_paused);
  EXPECT_EQ(report.counters.rollbacks, 1u);
  EXPECT_EQ(Occurrences(log.text(), "rolled back"), 1u) << log.text();
  EXPECT_TRUE(log.Contains("non_finite_weights")) << log.text();

  loop.OnCommand({1, LoopCommand::Kind::kLearningOn, ""});
  ASSERT_TRUE(step());
  EXPECT_FALSE(report.learning_paused);
  EXPECT_GT(report.training_error, 0.0) << "it learns again";
  EXPECT_EQ(report.counters.rollbacks, 1u);

  // A reset gives the supervisor a fresh start too (here: from a pause it is in).
  ControllerNode other(testing::WoodBerryNeuralDmc(true), true);
  other.mutable_controller().mutable_learner().mutable_network().mutable_weights()[0](0, 0) =
      std::numeric_limits<double>::infinity();
  LoopSettings other_settings;
  other_settings.loop_id = "loop-t";
  LoopInstance reset(std::move(other_settings), std::move(other), std::nullopt);
  (void)reset.OnDisturbance(0, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(reset.OnMeasurement(0, 0.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  EXPECT_TRUE(report.learning_paused);
  reset.OnCommand({1, LoopCommand::Kind::kResetWeights, ""});
  (void)reset.OnDisturbance(1, kFixedDisturbance, 0.0, &report);
  ASSERT_TRUE(reset.OnMeasurement(1, 3.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  EXPECT_FALSE(report.learning_paused);
  EXPECT_EQ(report.counters.rollbacks, 1u);
}

// A network whose outputs sit at ±1 (large weights, no learning step: η = 0), watched over
// windows of 5 samples, without the supervisor: the report carries the warning, the MVs at
// their bound and the scales; the log says it once when it starts and once when it clears;
// the exit line says for how long it was in force.
TEST(LoopInstanceTest, TheLearningWatchIsReportedAndLoggedOnceAtItsStartAndItsEnd) {
  learner::Mlp network({4, 10, 2});
  network.InitializeRandom(1, 5.0);
  learner::LearnerSpec spec;
  spec.learning_rate = 0.0;
  spec.output_scale = Eigen::Vector2d(0.002, 0.004);
  learner::SupervisorSettings supervisor;
  supervisor.enabled = false;
  learner::WatchSettings watch;
  watch.window = 5;
  NeuralDmc saturated(testing::WoodBerryDmc(),
                      learner::DisturbanceErrorLearner(
                          std::move(network),
                          learner::Bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)}), spec),
                      supervisor, watch);
  LoopSettings settings;
  settings.loop_id = "loop-w";
  settings.mv_names = {"reflux", "steam"};
  LoopInstance loop(std::move(settings), ControllerNode(std::move(saturated), true), std::nullopt);
  testing::LogCapture log;
  LoopReport report;
  std::uint64_t k = 0;
  const auto step = [&] {
    (void)loop.OnDisturbance(k, Eigen::VectorXd::Constant(1, 3.0), 0.0, &report);
    ASSERT_TRUE(loop.OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement, kNoReadback,
                                   0.0, &report));
    ++k;
  };
  for (int i = 0; i < 4; ++i) step();
  EXPECT_EQ(report.learning_warnings, 0u) << "judged at the end of a window";
  EXPECT_EQ(report.network_output_scale, (std::vector<double>{0.002, 0.004}));
  EXPECT_EQ(report.network_input_scale, (std::vector<double>{0.5}));
  EXPECT_EQ(report.network_output_at_bound, (std::vector<bool>{false, false}));
  for (int i = 0; i < 11; ++i) step();
  // (ΔU_d rises too in this start-up, with the outputs at their bound: learning_worsens.)
  EXPECT_NE(report.learning_warnings & learner::kOutputAtBound, 0u) << log.text();
  ASSERT_EQ(report.network_output_at_bound.size(), 2u);
  EXPECT_TRUE(report.network_output_at_bound[0] || report.network_output_at_bound[1]);
  EXPECT_EQ(Occurrences(log.text(), "WARNING output_at_bound at sample 4"), 1u) << log.text();
  EXPECT_EQ(Occurrences(log.text(), "WARNING output_at_bound"), 1u) << "not per sample";
  EXPECT_TRUE(log.Contains("sat at its bound")) << log.text();
  EXPECT_TRUE(log.Contains("raise learner.output_scale")) << log.text();

  loop.OnCommand({1, LoopCommand::Kind::kLearningOff, ""});  // a window without learning
  for (int i = 0; i < 5; ++i) step();
  EXPECT_EQ(report.learning_warnings, 0u);
  EXPECT_EQ(Occurrences(log.text(), "output_at_bound cleared"), 1u) << log.text();

  loop.SaveAtExit();
  EXPECT_TRUE(log.Contains("WARNING output_at_bound was in force for 15 of 20 samples (MVs"))
      << log.text();
}

// A rollback inside the watch's first window: the rollback line adds what the window saw at
// the bound (often the cause: a scale so small that the weights run away; on Wood-Berry at
// 0.002 the supervisor rolls back within the first window, LearningWatchLoopTest).
TEST(LoopInstanceTest, ARollbackLineSaysWhatTheWatchSawAtTheBound) {
  learner::Mlp network({4, 10, 2});
  network.InitializeRandom(1, 5.0);  // outputs at ±1
  learner::LearnerSpec spec;
  spec.learning_rate = 0.0;
  spec.output_scale = Eigen::Vector2d(0.002, 0.004);
  learner::SupervisorSettings supervisor;
  supervisor.window = 50;
  NeuralDmc neural(testing::WoodBerryDmc(),
                   learner::DisturbanceErrorLearner(
                       std::move(network),
                       learner::Bpp({{0, 1, 2, 3}, Eigen::VectorXd::Constant(1, 0.5)}), spec),
                   supervisor);
  ControllerNode node(std::move(neural), true);
  // Gone bad after the supervisor took its snapshot: it rolls back at the first step, and
  // the watch sees the output the restored weights make.
  node.mutable_controller().mutable_learner().mutable_network().mutable_weights()[1](0, 3) =
      std::numeric_limits<double>::quiet_NaN();
  LoopSettings settings;
  settings.loop_id = "loop-r";
  settings.mv_names = {"reflux", "steam"};
  LoopInstance loop(std::move(settings), std::move(node), std::nullopt);
  testing::LogCapture log;
  LoopReport report;
  (void)loop.OnDisturbance(0, Eigen::VectorXd::Constant(1, 3.0), 0.0, &report);
  ASSERT_TRUE(loop.OnMeasurement(0, 0.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  EXPECT_EQ(report.counters.rollbacks, 1u);
  EXPECT_EQ(report.learning_warnings, 0u) << "no window was judged";
  EXPECT_TRUE(log.Contains("rolled back to the last good ones: non_finite_weights")) << log.text();
  EXPECT_TRUE(log.Contains("LEARNING_ON resumes; the network's output for MV ")) << log.text();
  EXPECT_TRUE(log.Contains("was at its bound (|tanh| ≥ 0.95) on 1 of the last 1 learning"))
      << log.text();
  EXPECT_TRUE(log.Contains("may be too small")) << log.text();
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

// One sample k of the fixed inputs, disturbance first; whether the loop answered.
bool Offer(LoopInstance& loop, std::uint64_t k, LoopReport* report) {
  (void)loop.OnDisturbance(k, kFixedDisturbance, 0.0, report);
  return loop.OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement, kNoReadback, 0.0,
                            report);
}
void Offer(ControllerNode& node, std::uint64_t k) {
  node.OnDisturbance(k, kFixedDisturbance);
  (void)node.OnMeasurement(k, 3.0 * static_cast<double>(k), kFixedMeasurement);
}

// The checkpoint in @p file is of @p node as it is now: its weights and its memory.
void ExpectCheckpointOf(const std::string& file, const ControllerNode& node) {
  const Checkpoint checkpoint = LoadCheckpoint(file);
  ASSERT_TRUE(checkpoint.memory.has_value());
  EXPECT_EQ(checkpoint.network.weights(), node.controller().learner().network().weights());
  EXPECT_EQ(checkpoint.memory->last_used, node.memory().last_used);
  EXPECT_EQ(checkpoint.memory->u, node.u());
  EXPECT_EQ(checkpoint.memory->dmc.free_response, node.controller().dmc().free_response());
  EXPECT_EQ(checkpoint.memory->counters.samples, node.counters().samples);
}

TEST(LoopInstanceTest, PeriodicCheckpointsAreAskedForOnTheControlPathAndWrittenLater) {
  const std::string folder = testing::TestFolder("loop-instance-checkpoints");
  const std::string file = folder + "/checkpoint.txt";
  auto loop = MakeTestLoop("loop-a", testing::Checkpointed(file, 2));
  ControllerNode twin = Twin();
  LoopReport report;
  for (std::uint64_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(Offer(*loop, k, &report));
    Offer(twin, k);
    EXPECT_EQ(report.checkpoint_due, k % 2 == 1) << "sample " << k;
    if (report.checkpoint_due) loop->QueueCheckpoint();
  }
  EXPECT_FALSE(std::filesystem::exists(file)) << "nothing is written on the control path";
  // Two requests, one write: of the newest state, copied by the main thread.
  ASSERT_TRUE(loop->SavePendingCheckpoint());
  ExpectCheckpointOf(file, twin);
  EXPECT_EQ(LoadCheckpoint(file).loop_id, "loop-a");
  EXPECT_FALSE(loop->SavePendingCheckpoint()) << "nothing asked for";

  ASSERT_TRUE(Offer(*loop, 4, &report));
  Offer(twin, 4);
  loop->StopCheckpoints();
  loop->QueueCheckpoint();
  EXPECT_FALSE(loop->SavePendingCheckpoint()) << "stopped: the exit checkpoint follows";
  loop->SaveAtExit();
  ExpectCheckpointOf(file, twin);
}

// --checkpoint-every 1: each used sample's checkpoint is in the file when the loop hands its
// answer back (before the caller publishes it); a re-offer or a rejection writes none.
TEST(LoopInstanceTest, EveryOneWritesEachSampleBeforeItsAnswerGoesOut) {
  const std::string folder = testing::TestFolder("loop-instance-every-one");
  const std::string file = folder + "/checkpoint.txt";
  auto loop = MakeTestLoop("loop-a", testing::Checkpointed(file, 1));
  ControllerNode twin = Twin();
  LoopReport report;
  for (std::uint64_t k = 0; k < 5; ++k) {
    ASSERT_TRUE(Offer(*loop, k, &report));
    Offer(twin, k);
    EXPECT_FALSE(report.checkpoint_due) << "nothing for the main thread";
    ExpectCheckpointOf(file, twin);
    EXPECT_EQ(LoadCheckpoint(file).memory->u,
              Eigen::Map<const Eigen::VectorXd>(report.u.data(), report.u.size()));
  }
  std::filesystem::remove(file);
  ASSERT_TRUE(Offer(*loop, 4, &report));  // a re-offer: answered again
  EXPECT_FALSE(report.accepted);
  EXPECT_FALSE(std::filesystem::exists(file));
}

// A restored loop goes on after its checkpoint's last sample L: a writer's history (older
// samples, sent to a new reader) is dropped without an answer and counts nowhere, a
// re-offer of L is answered with the same control, and L+1 steps as the original does.
TEST(LoopInstanceTest, ARestoredLoopDropsAWritersHistoryAndGoesOnExactly) {
  ControllerNode original = Twin();
  for (std::uint64_t k = 0; k <= 20; ++k) Offer(original, k);
  ControllerNode node = Twin();
  node.mutable_controller().mutable_learner().mutable_network() =
      original.controller().learner().network();
  node.Restore(original.memory());
  LoopSettings settings;
  settings.loop_id = "loop-r";
  LoopInstance loop(std::move(settings), std::move(node), std::nullopt);
  testing::LogCapture log;
  LoopReport report;
  for (std::uint64_t k = 5; k < 20; ++k) {
    EXPECT_FALSE(Offer(loop, k, &report)) << "stale sample " << k << " answered";
  }
  EXPECT_EQ(Occurrences(log.text(), "older than sample 20"), 1u) << log.text();
  ASSERT_TRUE(Offer(loop, 20, &report));  // the last one used, re-offered
  EXPECT_TRUE(report.publish_control);
  EXPECT_FALSE(report.accepted);
  EXPECT_EQ(report.u, ToVector(original.u()));
  EXPECT_EQ(report.counters.rejected, 0u);
  for (std::uint64_t k = 21; k < 25; ++k) {
    ASSERT_TRUE(Offer(loop, k, &report));
    Offer(original, k);
    EXPECT_TRUE(report.accepted);
    EXPECT_EQ(report.u, ToVector(original.u())) << "sample " << k;
  }
  EXPECT_EQ(report.counters.samples, original.counters().samples);
  EXPECT_EQ(report.counters.rejected, 0u);
  // Once it has used a sample, an old one is the node's: out of order, counted.
  ASSERT_TRUE(loop.OnMeasurement(3, 9.0, kFixedMeasurement, kNoReadback, 0.0, &report));
  EXPECT_FALSE(report.publish_control);
  EXPECT_EQ(report.counters.rejected, 1u);
}

// A fresh loop whose application listened while a burst came (a writer's history, then the
// plant's live sample) takes the newest: the older ones are stale, whatever their order.
TEST(LoopInstanceTest, AFreshLoopTakesTheNewestSampleOfaBurstHeardWhileListening) {
  auto loop = MakeTestLoop("loop-f");
  for (std::uint64_t k : {30, 3, 4, 5, 29, 12}) loop->NoteListening(k);
  LoopReport report;
  for (std::uint64_t k = 10; k < 30; ++k) EXPECT_FALSE(Offer(*loop, k, &report)) << k;
  ControllerNode twin = Twin();
  ASSERT_TRUE(Offer(*loop, 30, &report));
  Offer(twin, 30);
  EXPECT_TRUE(report.accepted);
  EXPECT_EQ(report.u, ToVector(twin.u()));
  EXPECT_EQ(report.counters.samples, 1u);
  EXPECT_EQ(report.counters.rejected, 0u);
}

// Below the floor, sample 0 offered a second time is a plant's new run (it re-offers sample 0
// until answered; a history holds it once): the loop takes it, with its memory.
TEST(LoopInstanceTest, SampleZeroOfferedTwiceBelowTheFloorIsANewRun) {
  ControllerNode original = Twin();
  for (std::uint64_t k = 0; k <= 20; ++k) Offer(original, k);
  ControllerNode node = Twin();
  node.Restore(original.memory());
  LoopSettings settings;
  settings.loop_id = "loop-n";
  LoopInstance loop(std::move(settings), std::move(node), std::nullopt);
  testing::LogCapture log;
  LoopReport report;
  EXPECT_FALSE(Offer(loop, 0, &report)) << "once: it may be a writer's history";
  ASSERT_TRUE(Offer(loop, 0, &report)) << "twice: a new run" << log.text();
  EXPECT_TRUE(report.accepted);
  EXPECT_EQ(report.counters.samples, original.counters().samples + 1);
  EXPECT_TRUE(log.Contains("a new run of the plant")) << log.text();
  ASSERT_TRUE(Offer(loop, 1, &report));
  EXPECT_TRUE(report.accepted);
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
