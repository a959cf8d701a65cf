// The plant's Cyclone DDS ports against a fake controller (Cyclone too) in this process:
// what goes out, and the controls taken from the waitset while the runner waits.
#include "plant/cyclone/cyclone_plant_ports.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <limits>
#include <vector>

#include "plant/cyclone/cyclone_wire.h"
#include "tests/support/eigen_vectors.h"

namespace neurodmc::cyclone {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

using neurodmc::testing::Vec;

plant::PlantSample Sample(std::uint64_t k) {
  plant::PlantSample s;
  s.sequence_number = k;
  s.sample_time = 3.0 * static_cast<double>(k);
  s.measurement = Vec(96.25, 0.5 + 0.01 * static_cast<double>(k));
  s.disturbance = Eigen::VectorXd::Constant(1, 2.45);
  s.setpoint = Vec(96.25, 0.5);
  s.applied_u = Vec(1.95, 1.0 / 7.0);  // the readback
  return s;
}

class CyclonePlantPortsTest : public ::testing::Test {
 protected:
  // Domains 200-229: apart from the Fast DDS tests' ones.
  CyclonePlantPortsTest()
      : domain_(200 + static_cast<int>(getpid() % 30)),
        loop_("cyclone-ports-" + std::to_string(getpid())),
        controller_(domain_),
        measurements_(controller_),
        disturbances_(controller_),
        controls_(controller_),
        plant_(domain_),
        ports_(plant_, loop_, 2, 1, Vec(1.95, 1.71)) {}

  bool Send(const std::string& loop, std::uint64_t k, const Eigen::VectorXd& u) {
    neurodmc_ControlAction action{};
    CopyBoundedString(loop, action.loop_id);
    action.sequence_number = k;
    action.u = LendSequence(u);
    action.u_dmc = LendSequence(u);
    action.u_network = LendSequence(u);
    return controls_.Write(action);
  }
  // The measurements of our loop that reach the controller, until `until`.
  std::vector<plant::PlantSample> TakeMeasurements(std::size_t n, Clock::time_point until) {
    std::vector<plant::PlantSample> got;
    while (got.size() < n && Clock::now() < until) {
      measurements_.WaitForData(10ms);
      measurements_.Take([&](const neurodmc_Measurement& m) {
        if (loop_ != m.loop_id) return;
        plant::PlantSample s;
        s.sequence_number = m.sequence_number;
        s.sample_time = m.sample_time;
        s.measurement = ViewSequence(m.values);
        s.applied_u = ViewSequence(m.applied_u);
        got.push_back(s);
      });
    }
    return got;
  }

  const int domain_;
  const std::string loop_;
  Participant controller_;
  Reader<neurodmc_Measurement> measurements_;
  Reader<neurodmc_Disturbance> disturbances_;
  Writer<neurodmc_ControlAction> controls_;
  Participant plant_;
  CyclonePlantPorts ports_;
};

TEST_F(CyclonePlantPortsTest, PublishesTheSampleAndHoldsTheControlThatAnswersIt) {
  ASSERT_TRUE(ports_.WaitForPeers(Clock::now() + 20s, 1)) << ports_.DescribeMatches();
  ASSERT_TRUE(controls_.WaitForMatch(20s));
  const plant::PlantSample s = Sample(3);
  ASSERT_TRUE(ports_.PublishSample(s));
  const std::vector<plant::PlantSample> got = TakeMeasurements(1, Clock::now() + 20s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].sequence_number, 3u);
  EXPECT_EQ(got[0].sample_time, 9.0);
  EXPECT_EQ(got[0].measurement, s.measurement);
  EXPECT_EQ(got[0].applied_u, s.applied_u) << "the readback, bit for bit";

  Eigen::VectorXd u;
  EXPECT_FALSE(ports_.TakeHeldControl(3, &u));
  EXPECT_EQ(u, Vec(1.95, 1.71));
  ASSERT_TRUE(Send(loop_ + "-other", 3, Vec(9, 9)));
  ASSERT_TRUE(Send(loop_, 3, Vec(1, std::numeric_limits<double>::quiet_NaN())));
  ASSERT_TRUE(Send(loop_, 3, Vec(0.5, -0.5)));
  ASSERT_TRUE(ports_.WaitForAnswer(s, Clock::now() + 20s));
  EXPECT_TRUE(ports_.TakeHeldControl(3, &u));
  EXPECT_EQ(u, Vec(0.5, -0.5));
  EXPECT_EQ(ports_.hold().malformed(), 1);
  EXPECT_FALSE(ports_.WaitForAnswer(Sample(4), Clock::now() + 10ms));
}

TEST_F(CyclonePlantPortsTest, ASampleOfAnotherSizeIsNotWritten) {
  plant::PlantSample s = Sample(0);
  s.measurement = Eigen::VectorXd::Zero(3);  // the lent buffer has 2
  EXPECT_FALSE(ports_.PublishSample(s));
  s = Sample(0);
  s.setpoint = Eigen::VectorXd::Zero(1);
  EXPECT_FALSE(ports_.PublishSetPoint(s));
}

}  // namespace
}  // namespace neurodmc::cyclone
