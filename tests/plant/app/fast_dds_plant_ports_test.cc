// The plant's Fast DDS ports against a fake controller in this process (its own
// participant on the same domain): what goes out, and the controls that come back.
#include "plant/app/fast_dds_plant_ports.h"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>

#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/wire_vector.h"
#include "tests/idl/test_support.h"
#include "tests/support/eigen_vectors.h"
#include "tests/support/log_capture.h"
#include "tests/support/test_domain.h"

namespace neurodmc::plant {
namespace {

using namespace std::chrono_literals;
using dds::testing::Inbox;

using neurodmc::testing::Vec;

// A controller that answers each measurement of its loop with u = (k, -k), from inside the
// listener as neurodmc-controller does, and records what it received.
class FakeController {
 public:
  FakeController(int domain, const std::string& loop)
      : participant_(domain), loop_(loop), control_writer_(participant_) {
    dds::ReaderOptions<neurodmc::Measurement> on_measurement;
    on_measurement.on_sample = [this](const neurodmc::Measurement& m, const auto&) {
      measurements.Push(m);
      if (!answer) return;
      neurodmc::ControlAction c;
      c.loop_id(loop_);
      c.sequence_number(m.sequence_number());
      const double k = static_cast<double>(m.sequence_number());
      c.u({k, -k});
      (void)control_writer_.Write(c);
    };
    dds::ReaderOptions<neurodmc::Disturbance> on_disturbance;
    on_disturbance.on_sample = [this](const neurodmc::Disturbance& d, const auto&) {
      disturbances.Push(d);
    };
    dds::ReaderOptions<neurodmc::SetPoint> on_setpoint;
    on_setpoint.on_sample = [this](const neurodmc::SetPoint& p, const auto&) { setpoints.Push(p); };
    measurement_reader_.emplace(participant_, std::move(on_measurement));
    disturbance_reader_.emplace(participant_, std::move(on_disturbance));
    setpoint_reader_.emplace(participant_, std::move(on_setpoint));
  }
  // Whether its control writer knows the plant's reader (or a control written now could
  // be lost: discovery is not symmetric).
  bool WaitForPlant() { return control_writer_.WaitForMatch(20s); }
  // Writes a control of its own choosing.
  bool Send(const std::string& loop, std::uint64_t k, std::vector<double> u) {
    neurodmc::ControlAction c;
    c.loop_id(loop);
    c.sequence_number(k);
    c.u(std::move(u));
    return control_writer_.Write(c);
  }

  bool answer = true;
  Inbox<neurodmc::Measurement> measurements;
  Inbox<neurodmc::Disturbance> disturbances;
  Inbox<neurodmc::SetPoint> setpoints;

 private:
  dds::Participant participant_;
  const std::string loop_;
  dds::TypedWriter<neurodmc::ControlAction> control_writer_;
  std::optional<dds::TypedReader<neurodmc::Measurement>> measurement_reader_;
  std::optional<dds::TypedReader<neurodmc::Disturbance>> disturbance_reader_;
  std::optional<dds::TypedReader<neurodmc::SetPoint>> setpoint_reader_;
};

PlantSample Sample(std::uint64_t k) {
  PlantSample s;
  s.sequence_number = k;
  s.sample_time = 3.0 * static_cast<double>(k);
  s.measurement = Vec(96.25 + 0.1 * static_cast<double>(k), 1.0 / 3.0);
  s.disturbance = Eigen::VectorXd::Constant(1, 2.45);
  s.setpoint = Vec(96.25, 0.5);
  s.applied_u = Vec(1.95, 1.0 / 7.0);  // the readback: bit for bit on the wire
  return s;
}

TEST(FastDdsPlantPortsTest, PublishesTheSampleAndHoldsTheControlThatAnswersIt) {
  const int domain = neurodmc::testing::TestDomain();
  const std::string loop = neurodmc::testing::TestLoopId("ports");
  FakeController controller(domain, loop);
  dds::Participant participant(domain);
  FastDdsPlantPorts ports(participant, loop, Vec(1.95, 1.71));
  ASSERT_TRUE(ports.WaitForPeers(std::chrono::steady_clock::now() + 20s, 1, 1));
  ASSERT_TRUE(controller.WaitForPlant());
  EXPECT_TRUE(ports.Matched(1, 1));

  const PlantSample s = Sample(4);
  ASSERT_TRUE(ports.PublishSetPoint(s));
  ASSERT_TRUE(ports.WaitSetPointAcknowledged(10s));
  ASSERT_TRUE(controller.setpoints.WaitFor(1, 10s));
  EXPECT_EQ(controller.setpoints.items()[0].values(), (std::vector<double>{96.25, 0.5}));
  EXPECT_EQ(controller.setpoints.items()[0].sample_time(), 12.0);

  Eigen::VectorXd u;
  EXPECT_FALSE(ports.TakeHeldControl(4, &u));
  EXPECT_EQ(u, Vec(1.95, 1.71));  // the initial control, until one comes
  ASSERT_TRUE(ports.PublishSample(s));
  ASSERT_TRUE(ports.WaitForAnswer(s, std::chrono::steady_clock::now() + 20s));
  EXPECT_TRUE(ports.TakeHeldControl(4, &u));
  EXPECT_EQ(u, Vec(4.0, -4.0));
  // The round trip starts before the measurement went out and ends at the answer.
  EXPECT_LE(ports.writers().first_offer_time(), ports.mailbox().arrival());

  ASSERT_TRUE(controller.measurements.WaitFor(1, 10s));
  ASSERT_TRUE(controller.disturbances.WaitFor(1, 10s));
  const neurodmc::Measurement m = controller.measurements.items()[0];
  EXPECT_EQ(m.loop_id(), loop);
  EXPECT_EQ(m.sequence_number(), 4u);
  EXPECT_EQ(m.sample_time(), 12.0);
  EXPECT_EQ(dds::FromWire(m.values()), s.measurement);
  EXPECT_EQ(dds::FromWire(m.applied_u()), s.applied_u);
  EXPECT_EQ(dds::FromWire(controller.disturbances.items()[0].values()), s.disturbance);
  EXPECT_TRUE(ports.writers().WaitSamplesAcknowledged(10s));
}

TEST(FastDdsPlantPortsTest, OnlyAWellFormedControlOfItsLoopAnswers) {
  const int domain = neurodmc::testing::TestDomain();
  const std::string loop = neurodmc::testing::TestLoopId("ports-bad");
  FakeController controller(domain, loop);
  controller.answer = false;
  dds::Participant participant(domain);
  FastDdsPlantPorts ports(participant, loop, Vec(1.95, 1.71));
  ASSERT_TRUE(ports.WaitForPeers(std::chrono::steady_clock::now() + 20s, 1, 1));
  ASSERT_TRUE(controller.WaitForPlant());

  const PlantSample s = Sample(0);
  ASSERT_TRUE(ports.PublishSample(s));
  ASSERT_TRUE(controller.Send(loop + "-other", 0, {1.0, 1.0}));
  ASSERT_TRUE(controller.Send(loop, 0, {1.0, std::numeric_limits<double>::quiet_NaN()}));
  ASSERT_TRUE(controller.Send(loop, 0, {1.0, 2.0, 3.0}));
  ASSERT_TRUE(controller.Send(loop, 0, {5.0, 6.0}));  // the one that answers
  ASSERT_TRUE(ports.WaitForAnswer(s, std::chrono::steady_clock::now() + 20s));
  Eigen::VectorXd u;
  EXPECT_TRUE(ports.TakeHeldControl(0, &u));
  EXPECT_EQ(u, Vec(5.0, 6.0));
  EXPECT_EQ(ports.mailbox().malformed(), 2);
  EXPECT_FALSE(ports.WaitForAnswer(Sample(1), std::chrono::steady_clock::now() + 10ms));
}

// One controller per loop: a second one's controls are reported, once, by their writers.
TEST(FastDdsPlantPortsTest, ASecondControllerAnsweringTheLoopIsReportedOnce) {
  const int domain = neurodmc::testing::TestDomain();
  const std::string loop = neurodmc::testing::TestLoopId("ports-two");
  FakeController first(domain, loop), second(domain, loop);
  first.answer = second.answer = false;
  neurodmc::testing::LogCapture log;
  dds::Participant participant(domain);
  FastDdsPlantPorts ports(participant, loop, Vec(1.95, 1.71));
  ASSERT_TRUE(ports.WaitForPeers(std::chrono::steady_clock::now() + 20s, 2, 2));
  ASSERT_TRUE(first.WaitForPlant() && second.WaitForPlant());
  ASSERT_TRUE(ports.PublishSample(Sample(0)));
  ASSERT_TRUE(first.Send(loop, 0, {1.0, 2.0}));
  ASSERT_TRUE(ports.WaitForAnswer(Sample(0), std::chrono::steady_clock::now() + 20s));
  ASSERT_TRUE(first.Send(loop, 1, {1.0, 2.0}));
  ASSERT_TRUE(ports.WaitForAnswer(Sample(1), std::chrono::steady_clock::now() + 20s));
  EXPECT_FALSE(log.Contains("second controller")) << "one controller's controls";
  ASSERT_TRUE(second.Send(loop, 2, {3.0, 4.0}));
  ASSERT_TRUE(second.Send(loop, 3, {3.0, 4.0}));
  ASSERT_TRUE(ports.WaitForAnswer(Sample(3), std::chrono::steady_clock::now() + 20s));
  const std::string text = log.text();
  const std::size_t at = text.find("controls from a second controller (writers ");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_NE(text.find("from sample 2)", at), std::string::npos) << text;
  EXPECT_EQ(text.find("second controller", text.find('\n', at)), std::string::npos)
      << "said once: " << text;
}

}  // namespace
}  // namespace neurodmc::plant
