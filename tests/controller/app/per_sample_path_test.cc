// The controller process's per-sample path, end to end without DDS: a sample handed in
// through the port's receiver is routed to its loop, paired, stepped (DMC + network,
// learning), copied into a report, and filled into the wire's ControlAction and
// ControllerStatus. After a warm-up none of it allocates.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <memory>
#include <vector>

#include "control_action.h"
#include "controller/app/control_adapter.h"
#include "controller/app/controller_application.h"
#include "controller_status.h"
#include "tests/controller/app/app_test_support.h"
#include "tests/support/malloc_counter.h"

namespace neurodmc::controller {
namespace {

using namespace std::chrono_literals;

// Fills the wire messages as the DDS port does, and writes nowhere.
class WirePort : public ControllerPort {
 public:
  void Open(Receiver* receiver) override {
    receiver_ = receiver;
    opened_.set_value();
  }
  void Close() override {}
  void Publish(const LoopReport& report) override {
    if (report.publish_control) FillControlAction(report, &control_);
    FillControllerStatus(report, &status_);
    ++published_;
  }
  bool Flush(std::chrono::nanoseconds) override { return true; }

  Receiver* WaitForOpen() {
    return opened_.get_future().wait_for(10s) == std::future_status::ready ? receiver_ : nullptr;
  }
  const neurodmc::ControlAction& control() const { return control_; }
  const neurodmc::ControllerStatus& status() const { return status_; }
  int published() const { return published_; }

 private:
  std::promise<void> opened_;
  Receiver* receiver_ = nullptr;
  neurodmc::ControlAction control_;
  neurodmc::ControllerStatus status_;
  int published_ = 0;  // the test's thread only: triggered loops answer in the caller
};

TEST(PerSamplePathTest, RoutingSteppingAndFillingTheWireDoNotAllocate) {
  if (!testing::MallocCounter::supported()) GTEST_SKIP() << "no malloc counting here";
  const std::string folder = testing::TestFolder("per-sample-path");
  std::vector<std::unique_ptr<LoopInstance>> loops;
  loops.push_back(testing::MakeTestLoop("a", testing::Checkpointed(folder + "/a.txt", 5)));
  loops.push_back(testing::MakeTestLoop("b"));
  loops.push_back(testing::MakeTestLoop("c"));
  WirePort port;
  ControllerApplication application({}, std::move(loops), port);
  auto done = std::async(std::launch::async, [&] { application.Run(); });
  ControllerPort::Receiver* receiver = port.WaitForOpen();
  ASSERT_NE(receiver, nullptr);

  std::size_t allocations = 0;
  for (std::uint64_t k = 0; k < 60; ++k) {
    testing::MallocCounter counter;
    for (const char* loop : {"a", "b", "c"}) testing::SendPair(*receiver, loop, k);
    testing::SendPair(*receiver, "not-served", k);  // routed nowhere
    if (k >= 10) allocations += counter.count();    // after a warm-up of 10 samples
  }
  EXPECT_EQ(allocations, 0u) << "allocations over 50 samples of 3 loops";
  EXPECT_EQ(port.published(), 3 * 60);
  EXPECT_EQ(port.control().sequence_number(), 59u);
  EXPECT_EQ(port.status().samples(), 60u);
  application.Stop();
  ASSERT_EQ(done.wait_for(10s), std::future_status::ready);
}

}  // namespace
}  // namespace neurodmc::controller
