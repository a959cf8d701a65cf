// A Cyclone DDS reader receives the ControlActions of our Fast DDS neurodmc-controller, and
// they are the very ones the in-process controller computes for the same samples.
#include <gtest/gtest.h>

#include <filesystem>

#include "plant/cyclone/cyclone_entities.h"
#include "plant/cyclone/cyclone_wire.h"
#include "tests/integration/process_test_support.h"
#include "tests/support/test_domain.h"
#include "tools/config/operating_point_reader.h"
#include "tools/config/scenario.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct ReceivedControl {
  std::uint64_t sequence_number = 0;
  double sample_time = 0;
  Eigen::VectorXd u, u_dmc, u_network;
};

// Takes controls of `loop` until the one answering `sequence` is in, or `until`.
std::optional<ReceivedControl> WaitForControl(cyclone::Reader<neurodmc_ControlAction>& reader,
                                              const std::string& loop, std::uint64_t sequence,
                                              Clock::time_point until) {
  std::optional<ReceivedControl> answer;
  while (!answer && Clock::now() < until) {
    reader.WaitForData(until - Clock::now());
    reader.Take([&](const neurodmc_ControlAction& action) {
      if (loop != action.loop_id || action.sequence_number != sequence) return;
      answer = ReceivedControl{action.sequence_number, action.sample_time,
                               cyclone::ViewSequence(action.u), cyclone::ViewSequence(action.u_dmc),
                               cyclone::ViewSequence(action.u_network)};
    });
  }
  return answer;
}

TEST(CycloneControlReaderTest, ReceivesTheFastDdsControllersActionsAsComputedInProcess) {
  const int domain = TestDomain();
  const std::string loop = TestLoopId("cyclone-reader");
  const std::string folder = TestFolder("cyclone_reader");
  const config::Scenario scenario = config::LoadScenario(WoodBerryScenario());
  const controller::OperatingPoint steady = config::SteadyStateOperatingPoint(scenario.plant);
  // The independent truth: the same controller in-process, in deviation variables.
  controller::NeuralDmc reference = config::BuildController(scenario, config::BuildModel(scenario),
                                                            config::ControllerKind::kNeuralDmc);
  controller::ControlStep expected = reference.MakeControlStep();

  const Clock::time_point started = Clock::now();
  cyclone::Participant participant(domain);
  cyclone::Writer<neurodmc_SetPoint> setpoints(participant);
  cyclone::Writer<neurodmc_Disturbance> disturbances(participant);
  cyclone::Writer<neurodmc_Measurement> measurements(participant);
  cyclone::Reader<neurodmc_ControlAction> controls(participant);
  process::ChildProcess controller(
      LoopCommand(domain, loop)("neurodmc-controller", {"--checkpoint-every", "0"}),
      folder + "/controller.log");
  ASSERT_TRUE(setpoints.WaitForMatch(15s) && disturbances.WaitForMatch(15s) &&
              measurements.WaitForMatch(15s) && controls.WaitForMatch(15s))
      << "matched: set point " << setpoints.matched_readers() << ", disturbance "
      << disturbances.matched_readers() << ", measurement " << measurements.matched_readers()
      << ", control " << controls.matched_writers() << "\n"
      << ReadFile(folder + "/controller.log");
  std::cout << "discovery (controller started after the Cyclone participant): "
            << std::chrono::duration<double>(Clock::now() - started).count() << " s\n";

  // A set point off the steady state, so that the controller must have received it.
  Eigen::VectorXd r_deviation(2);
  r_deviation << 0.2, -0.1;
  const Eigen::VectorXd r_wire = steady.outputs + r_deviation;
  neurodmc_SetPoint setpoint{};
  cyclone::CopyBoundedString(loop, setpoint.loop_id);
  setpoint.values = cyclone::LendSequence(r_wire);
  ASSERT_TRUE(setpoints.Write(setpoint)) << setpoints.error();
  ASSERT_TRUE(setpoints.WaitForAcknowledgments(10s));  // held before the first measurement

  neurodmc_Measurement measurement{};
  neurodmc_Disturbance disturbance{};
  cyclone::CopyBoundedString(loop, measurement.loop_id);
  cyclone::CopyBoundedString(loop, disturbance.loop_id);
  Eigen::VectorXd y_wire(2), d_wire(1);
  measurement.values = cyclone::LendSequence(y_wire);
  disturbance.values = cyclone::LendSequence(d_wire);
  constexpr int kSamples = 20;
  for (int k = 0; k < kSamples; ++k) {
    // CVs that wander and a feed step at k = 5: every part of the control moves.
    // (Dynamic sizes throughout: GCC 12 misreads fixed + dynamic Eigen sums as out of bounds.)
    Eigen::VectorXd y(2);
    y << 0.05 * std::sin(0.3 * k), -0.03 * std::cos(0.2 * k);
    const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, k >= 5 ? 0.3 : 0.0);
    ASSERT_EQ(reference.Step(y, d, r_deviation, true, &expected), controller::DmcStatus::kOk);
    y_wire = steady.outputs + y;
    d_wire = steady.disturbances + d;
    measurement.sequence_number = disturbance.sequence_number = static_cast<std::uint64_t>(k);
    measurement.sample_time = disturbance.sample_time = 3.0 * k;

    // A reader of the controller's that had not matched our writer yet misses a sample:
    // offer it again every second, as the plants do (the controller answers it once).
    std::optional<ReceivedControl> control;
    const Clock::time_point give_up = Clock::now() + 10s;
    while (!control && Clock::now() < give_up) {
      ASSERT_TRUE(disturbances.Write(disturbance) && measurements.Write(measurement));
      control = WaitForControl(controls, loop, static_cast<std::uint64_t>(k),
                               std::min(give_up, Clock::now() + 1s));
    }
    ASSERT_TRUE(control) << "no control for sample " << k << "\n"
                         << ReadFile(folder + "/controller.log");
    EXPECT_EQ(control->sample_time, 3.0 * k);
    ASSERT_EQ(control->u.size(), 2);
    ASSERT_EQ(control->u_dmc.size(), 2);
    ASSERT_EQ(control->u_network.size(), 2);
    // u is absolute (operating point + deviation); u_dmc and u_network are deviations.
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(control->u_dmc[i], expected.dmc.u_dmc[i], 1e-9) << "sample " << k << " MV " << i;
      EXPECT_NEAR(control->u_network[i], expected.u_network[i], 1e-9)
          << "sample " << k << " MV " << i;
      EXPECT_NEAR(control->u[i], steady.inputs[i] + expected.u[i], 1e-9)
          << "sample " << k << " MV " << i;
    }
  }
  // The controls did move: the comparison above is not of zeros.
  EXPECT_GT(expected.dmc.u_dmc.norm(), 1e-3);
  EXPECT_GT(expected.u_network.norm(), 1e-6);
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");
}

}  // namespace
}  // namespace neurodmc::testing
