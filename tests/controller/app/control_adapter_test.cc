#include "controller/app/control_adapter.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "idl/learning_warnings.h"
#include "learner/learning_watch.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::controller {
namespace {

LoopReport MakeReport(std::uint64_t k) {
  LoopReport report;
  report.loop_id = "loop-a";
  report.publish_control = true;
  report.sequence_number = k;
  report.sample_time = 3.0 * static_cast<double>(k);
  report.u = {96.1, 0.52};
  report.u_dmc = {0.1, 0.02};
  report.u_network = {-0.01, 0.0};
  report.delta_u_model = {0.001, -0.002};
  report.delta_u_disturbance = {0.003, 0.004};
  report.disturbance_estimate = {0.5, -0.5};
  report.setpoint = {96.25, 0.5};
  report.accepted = true;
  report.learning = true;
  report.auto_mode = false;
  report.training_error = 0.25;
  report.compute_time_us = 1.5;
  report.counters = {10, 2, 1};
  report.learning_warnings = learner::kOutputAtBound | learner::kLearningWorsens;
  report.network_output_at_bound = {true, false};
  report.network_output_scale = {0.002, 0.3};
  report.network_input_scale = {0.5};
  return report;
}

TEST(ControlAdapterTest, FillsTheControlFromTheReport) {
  neurodmc::ControlAction control;
  FillControlAction(MakeReport(7), &control);
  EXPECT_EQ(control.loop_id().to_string(), "loop-a");
  EXPECT_EQ(control.sequence_number(), 7u);
  EXPECT_EQ(control.sample_time(), 21.0);
  EXPECT_EQ(control.u(), (std::vector<double>{96.1, 0.52}));
  EXPECT_EQ(control.u_dmc(), (std::vector<double>{0.1, 0.02}));
  EXPECT_EQ(control.u_network(), (std::vector<double>{-0.01, 0.0}));
}

// One message is reused for every loop a controller hosts. A shorter id after a longer one
// must not keep the longer one's tail: "bench-0" after "bench-11" once went out as
// "bench-01", and loops bench-0..9 of a 12-loop controller got no control after sample 0.
TEST(ControlAdapterTest, AShorterLoopIdAfterALongerOneIsSentWhole) {
  neurodmc::ControlAction control;
  neurodmc::ControllerStatus status;
  LoopReport report = MakeReport(1);
  const std::string longest(64, 'x');
  for (const char* id : {"bench-11", "bench-0", "", "b"}) {
    for (const std::string& before : {std::string("bench-11"), longest}) {
      report.loop_id = before;
      FillControlAction(report, &control);
      FillControllerStatus(report, &status);
      ASSERT_EQ(control.loop_id().to_string(), before);
      report.loop_id = id;
      FillControlAction(report, &control);
      FillControllerStatus(report, &status);
      EXPECT_EQ(control.loop_id().to_string(), id) << "after " << before;
      EXPECT_EQ(control.loop_id().size(), std::string(id).size());
      EXPECT_EQ(status.loop_id().to_string(), id) << "after " << before;
    }
  }
}

TEST(ControlAdapterTest, FillsTheStatusFromTheReport) {
  neurodmc::ControllerStatus status;
  FillControllerStatus(MakeReport(7), &status);
  EXPECT_EQ(status.loop_id().to_string(), "loop-a");
  EXPECT_EQ(status.sequence_number(), 7u);
  EXPECT_EQ(status.sample_time(), 21.0);
  EXPECT_EQ(status.delta_u_model(), (std::vector<double>{0.001, -0.002}));
  EXPECT_EQ(status.delta_u_disturbance(), (std::vector<double>{0.003, 0.004}));
  EXPECT_EQ(status.disturbance_estimate(), (std::vector<double>{0.5, -0.5}));
  EXPECT_EQ(status.setpoint(), (std::vector<double>{96.25, 0.5}));
  EXPECT_TRUE(status.accepted());
  EXPECT_TRUE(status.learning());
  EXPECT_FALSE(status.auto_mode());
  EXPECT_EQ(status.training_error(), 0.25);
  EXPECT_EQ(status.compute_time_us(), 1.5);
  EXPECT_EQ(status.samples(), 10u);
  EXPECT_EQ(status.rejected(), 2u);
  EXPECT_EQ(status.late(), 1u);
  // The learning watch's bits as they are (idl/learning_warnings.h names them), and the scales.
  EXPECT_EQ(status.learning_warnings(), dds::kOutputAtBoundWarning | dds::kLearningWorsensWarning);
  EXPECT_EQ(status.network_output_at_bound(), (std::vector<bool>{true, false}));
  EXPECT_EQ(status.network_output_scale(), (std::vector<double>{0.002, 0.3}));
  EXPECT_EQ(status.network_input_scale(), (std::vector<double>{0.5}));
}

TEST(ControlAdapterTest, ConvertsEveryCommandKind) {
  const std::pair<neurodmc::CommandKind, LoopCommand::Kind> kinds[] = {
      {neurodmc::LEARNING_ON, LoopCommand::Kind::kLearningOn},
      {neurodmc::LEARNING_OFF, LoopCommand::Kind::kLearningOff},
      {neurodmc::RESET_WEIGHTS, LoopCommand::Kind::kResetWeights},
      {neurodmc::SAVE_WEIGHTS, LoopCommand::Kind::kSaveWeights},
      {neurodmc::AUTO, LoopCommand::Kind::kAuto},
      {neurodmc::MANUAL, LoopCommand::Kind::kManual}};
  for (const auto& [wire_kind, kind] : kinds) {
    neurodmc::OperatorCommand wire;
    wire.id(42);
    wire.command(wire_kind);
    wire.argument("out/w.txt");
    const auto command = ToLoopCommand(wire);
    ASSERT_TRUE(command.has_value());
    EXPECT_EQ(command->kind, kind);
    EXPECT_EQ(command->id, 42u);
    EXPECT_EQ(command->argument, "out/w.txt");
  }
  neurodmc::OperatorCommand unknown;
  unknown.command(static_cast<neurodmc::CommandKind>(99));  // from a newer sender
  EXPECT_FALSE(ToLoopCommand(unknown).has_value());
}

TEST(ControlAdapterTest, FillingReusedMessagesDoesNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  const LoopReport report = MakeReport(1);
  neurodmc::ControlAction control;
  neurodmc::ControllerStatus status;
  FillControlAction(report, &control);
  FillControllerStatus(report, &status);
  testing::MallocCounter counter;
  for (int k = 0; k < 20; ++k) {
    FillControlAction(report, &control);
    FillControllerStatus(report, &status);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace neurodmc::controller
