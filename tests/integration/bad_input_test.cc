// A test publisher plays the plant and sends the real controller measurements it must
// reject: wrong lengths, NaN, duplicates and out-of-order sequence numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

// Every control and status the controller sends, in arrival order.
struct Received {
  std::mutex mutex;
  std::condition_variable changed;
  std::map<std::uint64_t, neurodmc::ControlAction> controls;
  std::vector<neurodmc::ControllerStatus> statuses;

  bool WaitFor(const std::function<bool()>& condition, std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(mutex);
    return changed.wait_for(lock, timeout, condition);
  }
};

class BadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = TestFolder("bad_input");
    loop_ = TestLoopId("bad");
    controller_.emplace(
        std::vector<std::string>{Binary("neurodmc-controller"), "--config", WoodBerryScenario(),
                                 "--domain", std::to_string(TestDomain()), "--loop-id", loop_,
                                 "--checkpoint-every", "0"},
        folder_ + "/controller.log");
    participant_.emplace(TestDomain());
    measurements_.emplace(*participant_);
    disturbances_.emplace(*participant_);
    commands_.emplace(*participant_);
    dds::ReaderOptions<neurodmc::ControlAction> on_control;
    on_control.on_sample = [this](const neurodmc::ControlAction& c, const auto&) {
      if (c.loop_id() != loop_) return;
      std::lock_guard<std::mutex> lock(received_.mutex);
      received_.controls[c.sequence_number()] = c;
      received_.changed.notify_all();
    };
    dds::ReaderOptions<neurodmc::ControllerStatus> on_status;
    on_status.on_sample = [this](const neurodmc::ControllerStatus& s, const auto&) {
      if (s.loop_id() != loop_) return;
      std::lock_guard<std::mutex> lock(received_.mutex);
      received_.statuses.push_back(s);
      received_.changed.notify_all();
    };
    controls_.emplace(*participant_, std::move(on_control));
    statuses_.emplace(*participant_, std::move(on_status));
    ASSERT_TRUE(measurements_->WaitForMatch(20s)) << ReadFile(folder_ + "/controller.log");
    ASSERT_TRUE(disturbances_->WaitForMatch(20s));
    ASSERT_TRUE(commands_->WaitForMatch(20s));
    ASSERT_TRUE(controls_->WaitForMatch(20s));
    ASSERT_TRUE(statuses_->WaitForMatch(20s));
    ASSERT_NO_FATAL_FAILURE(Handshake());
  }

  // Sample 0, y = y_op, offered every second until its control comes: our endpoints matching
  // the controller's does not mean that the controller's know ours yet, and a sample (or a
  // control) sent before they do is lost. Every plant does the same (idl/README.md). A
  // re-offer the controller had already used is answered as a duplicate: the tests count
  // only the statuses of samples 1 and later.
  void Handshake() {
    for (int offer = 0; offer < 10; ++offer) {
      Send(0, {0.0, 0.0});
      if (received_.WaitFor([&] { return received_.controls.count(0) > 0; }, 1s)) return;
    }
    FAIL() << "no control answered sample 0 within 10 s\n" << ReadFile(folder_ + "/controller.log");
  }

  void TearDown() override {
    if (controller_) {
      EXPECT_EQ(controller_->Stop(), 0) << ReadFile(folder_ + "/controller.log");
    }
  }

  // @p y and @p d are deviations from the scenario's operating point (the plant file's steady
  // state), sent absolute as a plant does; an entry beyond the plant's sizes is sent as is.
  // Values near 0 sent absolute would be deviations of -96 mol%: the DMC's disturbance moves
  // would then be so large that the learning supervisor rightly rolls learning back.
  void Send(std::uint64_t k, std::vector<double> y, std::vector<double> d = {0.3}) {
    const double y_op[] = {96.25, 0.5};  // x_D, x_B (mol%)
    for (std::size_t i = 0; i < y.size() && i < 2; ++i) y[i] += y_op[i];
    if (d.size() == 1) d[0] += 2.45;  // feed (lb/min)
    neurodmc::Disturbance disturbance;
    disturbance.loop_id(loop_);
    disturbance.sequence_number(k);
    disturbance.values(std::move(d));
    neurodmc::Measurement measurement;
    measurement.loop_id(loop_);
    measurement.sequence_number(k);
    measurement.sample_time(3.0 * static_cast<double>(k));
    measurement.values(std::move(y));
    ASSERT_TRUE(disturbances_->Write(disturbance));
    ASSERT_TRUE(measurements_->Write(measurement));
  }

  // The statuses that reject a sample other than the handshake's. Call with the mutex held
  // (as WaitFor's condition is).
  int RejectedAfterHandshake() const {
    int rejected = 0;
    for (const auto& status : received_.statuses) {
      rejected += status.sequence_number() != 0 && !status.accepted() ? 1 : 0;
    }
    return rejected;
  }

  // Asks the controller to save its weights to `path`, waits until the file is there, and
  // returns its network's part (a checkpoint also holds the node's memory, which every
  // sample changes).
  std::string SaveWeights(const std::string& name, std::uint64_t id) {
    const std::string path = folder_ + "/" + name;
    neurodmc::OperatorCommand command;
    command.loop_id(loop_);
    command.id(id);
    command.command(neurodmc::SAVE_WEIGHTS);
    command.argument(path);
    EXPECT_TRUE(commands_->Write(command));
    EXPECT_TRUE(WaitUntil([&] { return std::filesystem::exists(path); }, 10s));
    const std::string text = ReadFile(path);
    return text.substr(0, text.find("\nnode_memory "));
  }

  std::string folder_, loop_;
  std::optional<process::ChildProcess> controller_;
  std::optional<dds::Participant> participant_;
  std::optional<dds::TypedWriter<neurodmc::Measurement>> measurements_;
  std::optional<dds::TypedWriter<neurodmc::Disturbance>> disturbances_;
  std::optional<dds::TypedWriter<neurodmc::OperatorCommand>> commands_;
  Received received_;
  std::optional<dds::TypedReader<neurodmc::ControlAction>> controls_;
  std::optional<dds::TypedReader<neurodmc::ControllerStatus>> statuses_;
};

TEST_F(BadInputTest, RejectsEachBadSampleHoldsTheMvsAndLearnsNothingFromThem) {
  // Twenty good samples of a disturbance the network learns from (sample 0 was the
  // handshake's).
  for (std::uint64_t k = 1; k < 20; ++k) {
    Send(k, {0.05 * static_cast<double>(k), -0.02 * static_cast<double>(k)});
    ASSERT_TRUE(received_.WaitFor([&] { return received_.controls.count(k) > 0; }, 10s)) << k;
  }
  const std::string before = SaveWeights("before.txt", 1);
  const neurodmc::ControlAction last_good = received_.controls.at(19);

  const double nan = std::nan("");
  Send(20, {0.1, 0.2, 0.3});  // wrong length
  Send(21, {nan, 0.2});       // NaN
  Send(22, {0.1, INFINITY});  // infinity
  Send(23, {0.1, 0.2}, {});   // a disturbance of the wrong length
  Send(19, {0.1, 0.2});       // duplicate of the last used sequence number
  Send(5, {0.1, 0.2});        // out of order
  ASSERT_TRUE(received_.WaitFor([&] { return RejectedAfterHandshake() == 6; }, 10s))
      << ReadFile(folder_ + "/controller.log");
  const std::string after = SaveWeights("after.txt", 2);

  EXPECT_EQ(before, after) << "a rejected sample changed the weights";
  std::lock_guard<std::mutex> lock(received_.mutex);
  for (std::uint64_t k : {20, 21, 22, 23}) {
    ASSERT_TRUE(received_.controls.count(k)) << "no held control for sample " << k;
    EXPECT_EQ(received_.controls.at(k).u(), last_good.u()) << "sample " << k << " did not hold";
  }
  for (const auto& [k, control] : received_.controls) {
    for (double u : control.u()) EXPECT_TRUE(std::isfinite(u)) << "sample " << k;
  }
  EXPECT_EQ(RejectedAfterHandshake(), 6);
  const std::string log = ReadFile(folder_ + "/controller.log");
  for (const char* reason : {"wrong vector length", "NaN or infinity", "duplicate sequence number",
                             "out-of-order sequence number"}) {
    EXPECT_NE(log.find(reason), std::string::npos) << reason;
  }
}

}  // namespace
}  // namespace neurodmc::testing

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

TEST_F(BadInputTest, ObeysOperatorCommands) {
  std::uint64_t next = 1;  // 0 was the handshake's
  // One good sample; returns its status once its control has come.
  auto step = [&]() {
    const std::uint64_t k = next++;
    Send(k, {0.05 * static_cast<double>(k % 7), -0.03 * static_cast<double>(k % 5)});
    EXPECT_TRUE(received_.WaitFor(
        [&] {
          return received_.controls.count(k) > 0 && !received_.statuses.empty() &&
                 received_.statuses.back().sequence_number() >= k;
        },
        10s))
        << k;
    std::lock_guard<std::mutex> lock(received_.mutex);
    return received_.statuses.back();
  };
  // Sends a command, then samples until a status shows it took effect (commands travel on
  // their own topic, so they need not overtake the next measurement).
  auto command = [&](neurodmc::CommandKind kind, std::uint64_t id,
                     const std::function<bool(const neurodmc::ControllerStatus&)>& took_effect) {
    neurodmc::OperatorCommand c;
    c.loop_id(loop_);
    c.id(id);
    c.command(kind);
    EXPECT_TRUE(commands_->Write(c));
    for (int i = 0; i < 100; ++i) {
      if (took_effect(step())) return true;
    }
    return false;
  };
  const std::string initial = SaveWeights("initial.txt", 1);
  ASSERT_TRUE(command(neurodmc::LEARNING_OFF, 2, [](const auto& s) { return !s.learning(); }));
  const std::string off_start = SaveWeights("off_start.txt", 3);
  for (int i = 0; i < 10; ++i) step();
  EXPECT_EQ(SaveWeights("off_end.txt", 4), off_start) << "the weights moved with learning off";

  ASSERT_TRUE(command(neurodmc::LEARNING_ON, 5, [](const auto& s) { return s.learning(); }));
  for (int i = 0; i < 10; ++i) step();
  EXPECT_NE(SaveWeights("on.txt", 6), off_start) << "learning on did not learn";

  neurodmc::OperatorCommand reset;
  reset.loop_id(loop_);
  reset.id(7);
  reset.command(neurodmc::RESET_WEIGHTS);
  ASSERT_TRUE(commands_->Write(reset));
  ASSERT_TRUE(
      WaitUntil([&] { return FileContains(folder_ + "/controller.log", "weights reset"); }, 10s));
  EXPECT_EQ(SaveWeights("reset.txt", 8), initial) << "reset did not restore the seeded weights";

  ASSERT_TRUE(command(neurodmc::MANUAL, 9, [](const auto& s) { return !s.auto_mode(); }));
  const neurodmc::ControlAction held = received_.controls.rbegin()->second;
  for (int i = 0; i < 5; ++i) step();
  EXPECT_EQ(received_.controls.rbegin()->second.u(), held.u()) << "manual did not hold the MVs";
  ASSERT_TRUE(command(neurodmc::AUTO, 10, [](const auto& s) { return s.auto_mode(); }));
}

}  // namespace
}  // namespace neurodmc::testing

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

// A plant engineer's transmitter gone wild: magnitudes no reading can have, in y and in d.
// Each is rejected like a NaN (outside the plant file's valid range, by default the steady
// state ± 1000 spans), the MVs hold, every control stays finite, the weights do not move.
// 1e-300 is a reading of 0 to every digit a plant has: it is accepted, and stays harmless.
TEST_F(BadInputTest, WildMagnitudesAreRejectedAndNeverReachTheWeights) {
  for (std::uint64_t k = 1; k < 20; ++k) {
    Send(k, {0.05 * static_cast<double>(k), -0.02 * static_cast<double>(k)});
    ASSERT_TRUE(received_.WaitFor([&] { return received_.controls.count(k) > 0; }, 10s)) << k;
  }
  const std::string before = SaveWeights("before.txt", 1);
  const neurodmc::ControlAction last_good = received_.controls.at(19);
  const double largest = std::numeric_limits<double>::max();
  std::uint64_t k = 20;
  for (double wild : {1e300, -1e300, largest}) Send(k++, {wild, 0.2});
  for (double wild : {1e300, -1e300, largest}) Send(k++, {0.1, 0.2}, {wild});
  ASSERT_TRUE(received_.WaitFor([&] { return RejectedAfterHandshake() == 6; }, 10s))
      << ReadFile(folder_ + "/controller.log");
  const std::string after = SaveWeights("after.txt", 2);
  EXPECT_EQ(before, after) << "a wild sample changed the weights";
  {
    std::lock_guard<std::mutex> lock(received_.mutex);
    for (std::uint64_t held = 20; held < 26; ++held) {
      ASSERT_TRUE(received_.controls.count(held)) << "no held control for sample " << held;
      EXPECT_EQ(received_.controls.at(held).u(), last_good.u()) << "sample " << held;
    }
  }
  Send(26, {1e-300, 0.2});
  Send(27, {0.1, 0.2}, {1e-300});
  ASSERT_TRUE(received_.WaitFor([&] { return received_.controls.count(27) > 0; }, 10s));
  std::lock_guard<std::mutex> lock(received_.mutex);
  EXPECT_EQ(RejectedAfterHandshake(), 6) << "1e-300 is a reading";
  for (const auto& [sample, control] : received_.controls) {
    for (double u : control.u()) EXPECT_TRUE(std::isfinite(u)) << "sample " << sample;
  }
  const std::string log = ReadFile(folder_ + "/controller.log");
  EXPECT_NE(log.find("outside its valid range"), std::string::npos);
}

}  // namespace
}  // namespace neurodmc::testing
