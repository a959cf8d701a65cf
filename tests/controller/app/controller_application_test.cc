#include "controller/app/controller_application.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "learner/weight_file.h"
#include "tests/controller/app/app_test_support.h"
#include "tests/support/wait_until.h"

namespace neurodmc::controller {
namespace {

using namespace std::chrono_literals;
using testing::FakePort;
using testing::MakeTestLoop;
using testing::OtherStatus;
using testing::Published;
using testing::SendPair;

std::vector<std::unique_ptr<LoopInstance>> Loops(const std::vector<std::string>& ids) {
  std::vector<std::unique_ptr<LoopInstance>> loops;
  loops.reserve(ids.size());
  for (const std::string& id : ids) loops.push_back(MakeTestLoop(id));
  return loops;
}

// An application serving in a thread of its own for the length of a test.
class Running {
 public:
  Running(ApplicationSettings settings, std::vector<std::unique_ptr<LoopInstance>> loops)
      : application_(std::move(settings), std::move(loops), port_),
        done_(std::async(std::launch::async, [this] { application_.Run(); })) {}
  ~Running() {
    application_.Stop();
    done_.wait();
  }

  ControllerPort::Receiver& receiver() {
    ControllerPort::Receiver* receiver = port_.WaitForOpen();
    if (receiver == nullptr) throw std::runtime_error("the application did not open its port");
    return *receiver;
  }
  FakePort& port() { return port_; }
  ControllerApplication& application() { return application_; }
  // Whether Run() has returned, waiting up to @p timeout.
  bool Returned(std::chrono::milliseconds timeout = 10s) {
    return done_.wait_for(timeout) == std::future_status::ready;
  }

 private:
  FakePort port_;
  ControllerApplication application_;
  std::future<void> done_;
};

std::size_t PublishedFor(Running& running, const std::string& loop_id) {
  std::size_t n = 0;
  for (const Published& p : running.port().published()) n += p.loop_id == loop_id ? 1 : 0;
  return n;
}

// One controller per loop: the one that has answered fewer samples stops driving it (on a
// tie, the one with the greater writer id); once it drives no loop, it stops and says so.
TEST(ControllerApplicationTest, ASecondControllerOfALoopStopsDrivingItAndTheFirstGoesOn) {
  Running running({}, Loops({"a", "b"}));
  auto& receiver = running.receiver();
  SendPair(receiver, "a", 0);
  SendPair(receiver, "b", 0);
  ASSERT_EQ(running.port().published().size(), 2u);
  receiver.OnOtherController("a", OtherStatus("ffff", 10),
                             "0000");  // it has answered 10, we 1: we yield
  SendPair(receiver, "a", 1);
  EXPECT_EQ(PublishedFor(running, "a"), 1u) << "a loop another controller drives was answered";
  receiver.OnOtherController("b", OtherStatus("0001", 0),
                             "0000");  // a newcomer: it should yield, we go on
  SendPair(receiver, "b", 1);
  EXPECT_EQ(PublishedFor(running, "b"), 2u);
  EXPECT_FALSE(running.Returned(0ms));
  EXPECT_FALSE(running.application().refused());
  receiver.OnOtherController("b", OtherStatus("0002", 2),
                             "0003");  // a tie: the greater id (ours) yields
  ASSERT_TRUE(running.Returned());
  EXPECT_TRUE(running.application().refused());
}

// A hot standby steps every sample and publishes nothing while the primary's answers come;
// its answers are the primary's own (the same loop, the same inputs).
TEST(ControllerApplicationTest, AStandbyAnswersNothingWhileThePrimaryAnswers) {
  std::vector<std::unique_ptr<LoopInstance>> loops;
  testing::TestLoopOptions standby;
  standby.standby = true;
  standby.takeover_timeout = 10s;  // never overdue here
  loops.push_back(MakeTestLoop("a", standby));
  Running running({}, std::move(loops));
  auto& receiver = running.receiver();
  for (std::uint64_t k = 0; k < 5; ++k) {
    SendPair(receiver, "a", k);
    receiver.OnOtherController("a", OtherStatus("ffff", k + 1, k), "0000");
  }
  EXPECT_EQ(running.port().published().size(), 0u);
  EXPECT_TRUE(running.application().loop("a")->standby());
  EXPECT_FALSE(running.application().loop("a")->drives());
  EXPECT_EQ(running.application().loop("a")->handled(), 5u) << "a hot standby steps every sample";
  EXPECT_FALSE(running.Returned(0ms));
  EXPECT_FALSE(running.application().refused());
}

// When the primary's answer to a sample does not come within the timeout, the standby
// publishes its own answer to that sample and drives from then on, at term 1.
TEST(ControllerApplicationTest, AStandbyTakesOverASampleThePrimaryLeavesUnanswered) {
  std::vector<std::unique_ptr<LoopInstance>> loops;
  testing::TestLoopOptions standby;
  standby.standby = true;
  standby.takeover_timeout = 20ms;
  loops.push_back(MakeTestLoop("a", standby));
  Running running({}, std::move(loops));
  auto& receiver = running.receiver();
  for (std::uint64_t k = 0; k < 3; ++k) {
    SendPair(receiver, "a", k);
    receiver.OnOtherController("a", OtherStatus("ffff", k + 1, k), "0000");
  }
  SendPair(receiver, "a", 3);  // the primary is silent from here on
  const std::optional<Published> taken =
      running.port().WaitFor([](const Published&) { return true; });
  ASSERT_TRUE(taken) << "the standby did not take over";
  const Published& first = *taken;
  EXPECT_EQ(first.report.sequence_number, 3u);
  EXPECT_EQ(first.report.drive_term, 1u);
  EXPECT_EQ(first.report.took_over_at, 3u);
  EXPECT_TRUE(first.report.publish_control);
  EXPECT_TRUE(running.application().loop("a")->drives());
  EXPECT_FALSE(running.application().loop("a")->standby());
  SendPair(receiver, "a", 4);  // it drives: answered at once
  ASSERT_EQ(running.port().published().size(), 2u);
  EXPECT_EQ(running.port().published()[1].report.sequence_number, 4u);
  EXPECT_EQ(running.port().published()[1].report.drive_term, 1u);
  // The old primary comes back (its status of term 0): ignored, the standby goes on.
  receiver.OnOtherController("a", OtherStatus("ffff", 100, 4), "0000");
  EXPECT_TRUE(running.application().loop("a")->drives());
}

// An old primary that was only stalled hears the status of the standby that took over (a
// greater term): it stands down and follows, answering nothing, not even at equal samples.
TEST(ControllerApplicationTest, APrimaryStandsDownToAGreaterTermAndFollows) {
  Running running({}, Loops({"a"}));
  auto& receiver = running.receiver();
  SendPair(receiver, "a", 0);
  ASSERT_EQ(running.port().published().size(), 1u);
  receiver.OnOtherController("a", OtherStatus("0001", 0, 1, 1), "ffff");
  EXPECT_FALSE(running.application().loop("a")->drives());
  EXPECT_TRUE(running.application().loop("a")->standby());
  SendPair(receiver, "a", 1);
  receiver.OnOtherController("a", OtherStatus("0001", 1, 1, 1), "ffff");
  SendPair(receiver, "a", 2);
  receiver.OnOtherController("a", OtherStatus("0001", 2, 2, 1), "ffff");
  EXPECT_EQ(running.port().published().size(), 1u) << "it fought the controller that took over";
  EXPECT_FALSE(running.Returned(0ms)) << "it follows: it does not exit";
  EXPECT_FALSE(running.application().refused());
}

TEST(ControllerApplicationTest, RoutesEachSampleToItsLoopAndIgnoresOtherLoops) {
  // Ids that share prefixes, given unsorted: the search must match them exactly.
  Running running({}, Loops({"loop10", "loop", "loop1"}));
  auto& receiver = running.receiver();
  SendPair(receiver, "loop1", 0);
  SendPair(receiver, "loop2", 0);    // not ours
  SendPair(receiver, "loop100", 0);  // not ours either
  SendPair(receiver, "loop10", 0);
  SendPair(receiver, "loop1", 1);
  receiver.OnSetPoint("nobody", Eigen::Vector2d(1, 2));
  receiver.OnCommand("nobody", {1, LoopCommand::Kind::kManual, ""});
  // Triggered loops answer inside the transport's call, so the answers are in by now.
  const std::vector<Published> published = running.port().published();
  ASSERT_EQ(published.size(), 3u);
  EXPECT_EQ(published[0].loop_id, "loop1");
  EXPECT_EQ(published[1].loop_id, "loop10");
  EXPECT_EQ(published[1].report.sequence_number, 0u);
  EXPECT_EQ(published[1].report.handled, 1u) << "loop10 saw its own sample only";
  EXPECT_EQ(published[2].loop_id, "loop1");
  EXPECT_EQ(published[2].report.handled, 2u);
}

TEST(ControllerApplicationTest, SetPointsAndCommandsReachTheirLoop) {
  Running running({}, Loops({"a", "b"}));
  auto& receiver = running.receiver();
  receiver.OnSetPoint("b", Eigen::Vector2d(0.5, -0.5));
  receiver.OnSetPoint("b", Eigen::Vector3d(1, 2, 3));  // wrong length: ignored
  receiver.OnCommand("b", {7, LoopCommand::Kind::kLearningOff, ""});
  SendPair(receiver, "a", 0);
  SendPair(receiver, "b", 0);
  const auto published = running.port().published();
  ASSERT_EQ(published.size(), 2u);
  EXPECT_EQ(published[0].report.setpoint, (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(published[0].report.learning);
  EXPECT_EQ(published[1].report.setpoint, (std::vector<double>{0.5, -0.5}));
  EXPECT_FALSE(published[1].report.learning);
}

TEST(ControllerApplicationTest, ReturnsOnceEveryLoopHasAnsweredTheSamplesAskedFor) {
  ApplicationSettings settings;
  settings.samples = 3;
  Running running(settings, Loops({"a", "b"}));
  auto& receiver = running.receiver();
  for (std::uint64_t k = 0; k < 3; ++k) SendPair(receiver, "a", k);
  EXPECT_EQ(running.port().closed(), 0) << "loop b has not answered yet";
  for (std::uint64_t k = 0; k < 3; ++k) SendPair(receiver, "b", k);
  ASSERT_TRUE(running.Returned());
  EXPECT_EQ(running.port().closed(), 1);
  EXPECT_EQ(running.port().flushed(), 1);
}

TEST(ControllerApplicationTest, StopEndsTheRunAndWritesEachLoopsExitCheckpoint) {
  const std::string folder = testing::TestFolder("application-stop");
  std::vector<std::unique_ptr<LoopInstance>> loops;
  loops.push_back(MakeTestLoop("a", testing::Checkpointed(folder + "/a.txt", 0)));
  loops.push_back(MakeTestLoop("b", testing::Checkpointed(folder + "/b.txt", 0)));
  Running running({}, std::move(loops));
  SendPair(running.receiver(), "a", 0);
  running.application().Stop();
  ASSERT_TRUE(running.Returned());
  EXPECT_TRUE(std::filesystem::exists(folder + "/a.txt"));
  EXPECT_TRUE(std::filesystem::exists(folder + "/b.txt"));
  EXPECT_EQ(running.port().closed(), 1);
}

TEST(ControllerApplicationTest, StopBeforeRunMakesRunReturnAtOnce) {
  FakePort port;
  ControllerApplication application({}, Loops({"a"}), port);
  application.Stop();
  auto done = std::async(std::launch::async, [&] { application.Run(); });
  ASSERT_EQ(done.wait_for(10s), std::future_status::ready);
  EXPECT_EQ(port.opened(), 1);
  EXPECT_EQ(port.closed(), 1);
}

TEST(ControllerApplicationTest, PeriodicCheckpointsAreWrittenWhileItRuns) {
  const std::string folder = testing::TestFolder("application-checkpoint");
  const std::string file = folder + "/a.txt";
  std::vector<std::unique_ptr<LoopInstance>> loops;
  loops.push_back(MakeTestLoop("a", testing::Checkpointed(file, 2)));
  Running running({}, std::move(loops));
  SendPair(running.receiver(), "a", 0);
  SendPair(running.receiver(), "a", 1);
  // Written by the thread in Run(), woken by the queued checkpoint.
  EXPECT_TRUE(neurodmc::testing::WaitUntil([&] { return std::filesystem::exists(file); }, 10s));
  EXPECT_EQ(running.port().closed(), 0) << "still running";
}

TEST(ControllerApplicationTest, ReturnsWhenNoMeasurementHasComeForTheIdleTime) {
  ApplicationSettings settings;
  settings.idle_exit_s = 0.05;
  Running running(settings, Loops({"a"}));
  SendPair(running.receiver(), "a", 0);
  ASSERT_TRUE(running.Returned());
  EXPECT_EQ(running.port().closed(), 1);
}

// A plant that stops sending is noticed by the main thread (SilenceWatch): a loop sampled
// every 50 ms counts as silent after SilenceWatch::kMinimumSilence, once; a loop whose run
// ended is not silent.
TEST(ControllerApplicationTest, TheMainThreadNoticesALoopWhosePlantWentSilent) {
  Running running({}, Loops({"a", "b"}));
  ControllerPort::Receiver& receiver = running.receiver();
  auto next = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < 6; ++k) {  // the plants' own pace
    SendPair(receiver, "a", k);
    SendPair(receiver, "b", k);
    std::this_thread::sleep_until(next += 50ms);
  }
  receiver.OnRunEnded("b");
  const LoopInstance* a = running.application().loop("a");
  const LoopInstance* b = running.application().loop("b");
  ASSERT_NE(a, nullptr);
  ASSERT_TRUE(neurodmc::testing::WaitUntil([&] { return a->silences() == 1; }, 10s));
  EXPECT_EQ(b->silences(), 0u);
  SendPair(receiver, "a", 6);  // back: the next silence is a new one
  ASSERT_TRUE(neurodmc::testing::WaitUntil([&] { return a->silences() == 2; }, 10s));
  EXPECT_EQ(b->silences(), 0u);
}

TEST(ControllerApplicationTest, ClockedLoopTicksOnTheNewestSampleOfItsMailbox) {
  ApplicationSettings settings;
  settings.period_s = 0.005;
  std::vector<std::unique_ptr<LoopInstance>> loops;
  loops.push_back(MakeTestLoop("c", testing::Clocked(10.0)));
  Running running(settings, std::move(loops));
  auto& receiver = running.receiver();
  // Before any sample, the ticks hold the MVs.
  const auto held = running.port().WaitFor([](const Published& p) { return p.loop_id == "c"; });
  ASSERT_TRUE(held.has_value());
  EXPECT_FALSE(held->report.accepted);
  EXPECT_EQ(held->report.counters.late, held->report.handled);
  receiver.OnDisturbance("c", 3, testing::kFixedDisturbance);
  receiver.OnMeasurement("c", 7, 21.0, testing::kFixedMeasurement, testing::kNoReadback);
  const auto stepped = running.port().WaitFor(
      [](const Published& p) { return p.report.accepted && p.report.sequence_number == 7; });
  ASSERT_TRUE(stepped.has_value());
  EXPECT_EQ(stepped->report.sample_time, 21.0);
  EXPECT_EQ(stepped->report.counters.samples, 1u);
  EXPECT_TRUE(stepped->report.publish_control);
}

TEST(ControllerApplicationTest, RefusesNoLoopsAndALoopGivenTwice) {
  FakePort port;
  EXPECT_THROW(ControllerApplication({}, {}, port), std::invalid_argument);
  EXPECT_THROW(ControllerApplication({}, Loops({"a", "b", "a"}), port), std::invalid_argument);
}

}  // namespace
}  // namespace neurodmc::controller
