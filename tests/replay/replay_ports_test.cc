// neurodmc-replay's ports against a fake controller in this process: a status answers a
// sample recorded without a control, and every control is kept for the comparison.
#include "tools/replay/app/replay_ports.h"

#include <gtest/gtest.h>

#include <chrono>

#include "idl/typed_writer.h"
#include "tests/idl/test_support.h"
#include "tests/support/test_domain.h"

namespace neurodmc::replay {
namespace {

using namespace std::chrono_literals;

plant::PlantSample Sample(std::uint64_t k, bool status_answers) {
  plant::PlantSample s;
  s.sequence_number = k;
  s.measurement = Eigen::VectorXd::Constant(2, 1.0);
  s.status_answers = status_answers;
  return s;
}

TEST(ReplayPortsTest, AStatusAnswersOnlyWhereTheSampleSaysSoAndControlsAreKept) {
  const int domain = neurodmc::testing::TestDomain();
  const std::string loop = neurodmc::testing::TestLoopId("replay-ports");
  dds::Participant controller(domain);
  dds::TypedWriter<neurodmc::ControlAction> controls(controller);
  dds::TypedWriter<neurodmc::ControllerStatus> statuses(controller);
  dds::Participant participant(domain);
  ReplayPorts ports(participant, loop);
  ASSERT_TRUE(controls.WaitForMatch(20s));
  ASSERT_TRUE(statuses.WaitForMatch(20s));

  neurodmc::ControllerStatus status;
  status.loop_id(loop);
  status.sequence_number(7);
  ASSERT_TRUE(statuses.Write(status));
  const auto soon = [] { return std::chrono::steady_clock::now() + 20s; };
  ASSERT_TRUE(ports.WaitForAnswer(Sample(7, true), soon()));  // recorded without a control
  EXPECT_FALSE(ports.WaitForAnswer(Sample(7, false), std::chrono::steady_clock::now() + 10ms));
  EXPECT_FALSE(ports.TakeHeldControl(7, nullptr));

  neurodmc::ControlAction control;
  control.loop_id(loop);
  control.sequence_number(7);
  control.u({1.0, 2.0, 3.0});  // whatever it is, the comparison judges it
  ASSERT_TRUE(controls.Write(control));
  ASSERT_TRUE(ports.WaitForAnswer(Sample(7, false), soon()));
  EXPECT_TRUE(ports.TakeHeldControl(7, nullptr));
  ASSERT_TRUE(ports.inbox().Control(7));
  EXPECT_EQ(*ports.inbox().Control(7), (std::vector<double>{1.0, 2.0, 3.0}));

  control.loop_id(loop + "-other");
  control.sequence_number(8);
  ASSERT_TRUE(controls.Write(control));
  EXPECT_FALSE(ports.WaitForAnswer(Sample(8, false), std::chrono::steady_clock::now() + 200ms));
}

}  // namespace
}  // namespace neurodmc::replay
