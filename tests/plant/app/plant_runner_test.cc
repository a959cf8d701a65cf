// The PlantRunner fed by fake ports, a fake source and a fake clock: no DDS, no real time,
// no sleeps. A scripted controller answers each publication after a delay of fake time.
#include "plant/app/plant_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "plant/app/control_hold.h"

namespace neurodmc::plant {
namespace {

using namespace std::chrono_literals;
using Duration = std::chrono::steady_clock::duration;

class FakeClock final : public RunClock {
 public:
  RunTime Now() override { return now_; }
  void SleepUntil(RunTime until) override { now_ = std::max(now_, until); }
  bool StopRequested() override { return stop_; }
  void Set(RunTime t) { now_ = std::max(now_, t); }
  void RequestStop() { stop_ = true; }
  // Seconds since the start of fake time.
  double seconds(RunTime t) const { return std::chrono::duration<double>(t - RunTime{}).count(); }

 private:
  RunTime now_{};
  bool stop_ = false;
};

// What went out, in order.
struct Publication {
  enum Kind { kSetPoint, kSample, kEnd } kind;
  std::uint64_t sequence_number;
  RunTime at;
  Eigen::VectorXd values;
  Eigen::VectorXd applied_u{};  ///< a sample's readback
};

// A controller on fake ports: `answer(sequence, offer)` gives the delay after which a
// publication of that sample is answered (offer 0 is the first publication), or nothing.
// The answer's u is 100 + sequence in every MV.
class FakePorts final : public PlantPorts {
 public:
  using Policy = std::function<std::optional<Duration>(std::uint64_t sequence, int offer)>;
  FakePorts(FakeClock& clock, int num_inputs, Policy answer)
      : clock_(clock), hold_(Eigen::VectorXd::Zero(num_inputs)), answer_(std::move(answer)) {}

  bool PublishSetPoint(const PlantSample& sample) override {
    published.push_back(
        {Publication::kSetPoint, sample.sequence_number, clock_.Now(), sample.setpoint});
    return true;
  }
  bool WaitSetPointAcknowledged(std::chrono::nanoseconds) override {
    ++acknowledgment_waits;
    return true;
  }
  bool PublishSample(const PlantSample& sample) override {
    if (fail_sample && *fail_sample == sample.sequence_number) return false;
    published.push_back({Publication::kSample, sample.sequence_number, clock_.Now(),
                         sample.measurement, sample.applied_u});
    const int offer = offers_[sample.sequence_number]++;
    if (const std::optional<Duration> delay = answer_(sample.sequence_number, offer)) {
      const Eigen::VectorXd u =
          Eigen::VectorXd::Constant(hold_.u().size(), 100.0 + sample.sequence_number);
      pending_.push_back({clock_.Now() + *delay, sample.sequence_number, u});
      std::stable_sort(pending_.begin(), pending_.end(),
                       [](const Answer& a, const Answer& b) { return a.at < b.at; });
    }
    return true;
  }
  bool WaitForAnswer(const PlantSample& sample, RunTime deadline) override {
    while (!pending_.empty() && pending_.front().at <= deadline) {
      clock_.Set(pending_.front().at);
      Deliver();
      if (hold_.Answers(sample.sequence_number)) return true;
    }
    if (hold_.Answers(sample.sequence_number)) return true;
    clock_.Set(deadline);
    return false;
  }
  bool TakeHeldControl(std::uint64_t sequence_number, Eigen::VectorXd* u) override {
    while (!pending_.empty() && pending_.front().at <= clock_.Now()) Deliver();
    *u = hold_.u();
    return hold_.Answers(sequence_number);
  }

  bool AnnounceEnd() override {
    published.push_back({Publication::kEnd, 0, clock_.Now(), {}});
    return true;
  }

  int offers(std::uint64_t sequence) { return offers_[sequence]; }
  std::vector<Publication> Only(Publication::Kind kind) const {
    std::vector<Publication> out;
    for (const Publication& p : published) {
      if (p.kind == kind) out.push_back(p);
    }
    return out;
  }

  std::vector<Publication> published;
  int acknowledgment_waits = 0;
  std::optional<std::uint64_t> fail_sample;

 private:
  struct Answer {
    RunTime at;
    std::uint64_t sequence_number;
    Eigen::VectorXd u;
  };
  void Deliver() {
    (void)hold_.Put(pending_.front().sequence_number, pending_.front().u);
    pending_.erase(pending_.begin());
  }

  FakeClock& clock_;
  ControlHold hold_;
  Policy answer_;
  std::map<std::uint64_t, int> offers_;
  std::vector<Answer> pending_;
};

// A source of `samples` samples: y(k) = (k, -k/2) as deviations (the wire adds 10), the set
// point r steps where `setpoint_changes` says, ticks every `tick_s`; it records what was
// applied.
class FakeSource final : public SampleSource {
 public:
  FakeSource(long samples, int cycle_length, double tick_s)
      : samples_(samples), cycle_length_(cycle_length), tick_s_(tick_s) {}
  SourceShape shape() const override { return {samples_, cycle_length_, 2, 2, 0.5}; }
  void Fill(long k, PlantSample* sample) override {
    sample->sequence_number = static_cast<std::uint64_t>(k);
    sample->sample_time = 0.5 * static_cast<double>(k);
    sample->output_deviation = Y(k);
    sample->setpoint_deviation = R(k);
    sample->measurement = Eigen::VectorXd::Constant(2, 10.0) + Y(k);
    sample->disturbance = Eigen::VectorXd::Constant(1, static_cast<double>(k));
    sample->setpoint = Eigen::VectorXd::Constant(2, 10.0) + R(k);
    sample->control_due = control_due;
  }
  AdvanceStatus Apply(long k, const Eigen::VectorXd& u) override {
    applied.push_back(u);
    if (on_apply) on_apply(k);
    return fail_at && *fail_at == k ? AdvanceStatus::kSolverFailure : AdvanceStatus::kOk;
  }
  double TickSeconds(long k) const override { return static_cast<double>(k) * tick_s_; }

  static Eigen::VectorXd Y(long k) {
    return (Eigen::VectorXd(2) << static_cast<double>(k), -0.5 * static_cast<double>(k)).finished();
  }
  Eigen::VectorXd R(long k) const {
    double level = 0.0;
    for (long change : setpoint_changes) {
      if (k >= change) level = static_cast<double>(change);
    }
    return Eigen::VectorXd::Constant(2, level);
  }

  std::vector<long> setpoint_changes{0};
  bool control_due = true;
  std::optional<long> fail_at;
  std::function<void(long)> on_apply;
  std::vector<Eigen::VectorXd> applied;

 private:
  long samples_;
  int cycle_length_;
  double tick_s_;
};

PlantRunnerOptions Lockstep() {
  PlantRunnerOptions options;
  options.lockstep = true;
  options.timeout = 10s;
  options.log_progress = false;
  return options;
}

PlantRunnerOptions RealTime() {
  PlantRunnerOptions options = Lockstep();
  options.lockstep = false;
  return options;
}

FakePorts::Policy AnswerAfter(Duration delay) {
  return [delay](std::uint64_t, int) { return std::optional<Duration>(delay); };
}

// Whether the end of the run was announced once, as the last thing published.
bool EndsOnceLast(const FakePorts& ports) {
  return ports.Only(Publication::kEnd).size() == 1 && !ports.published.empty() &&
         ports.published.back().kind == Publication::kEnd;
}

TEST(PlantRunnerTest, LockstepAppliesTheControlAnsweringEachSample) {
  FakeClock clock;
  FakeSource source(10, 0, 0.0);
  FakePorts ports(clock, 2, AnswerAfter(5ms));
  PlantRunner runner(source, ports, clock, Lockstep());
  const PlantRunResult& result = runner.Run();
  EXPECT_EQ(result.status, PlantRunStatus::kDone);
  EXPECT_EQ(ExitCodeOf(result.status), 0);
  EXPECT_EQ(result.published, 10);
  EXPECT_EQ(result.applied, 10);
  EXPECT_EQ(result.reoffers, 0);
  EXPECT_EQ(result.late, 0);
  ASSERT_EQ(source.applied.size(), 10u);
  for (long k = 0; k < 10; ++k) {
    EXPECT_EQ(source.applied[k], Eigen::VectorXd::Constant(2, 100.0 + k)) << "sample " << k;
  }
  // Each sample waited for its answer and nothing longer: 10 × 5 ms of fake time.
  EXPECT_DOUBLE_EQ(clock.seconds(clock.Now()), 0.05);
}

TEST(PlantRunnerTest, AnUnansweredSampleIsOfferedAgainEverySecondUntilItIsAnswered) {
  FakeClock clock;
  FakeSource source(6, 0, 0.0);
  // A controller that restarts while sample 3 is out: it misses the first two offers.
  FakePorts ports(clock, 2, [](std::uint64_t k, int offer) {
    return k == 3 && offer < 2 ? std::nullopt : std::optional<Duration>(1ms);
  });
  PlantRunner runner(source, ports, clock, Lockstep());
  EXPECT_EQ(runner.Run().status, PlantRunStatus::kDone);
  EXPECT_EQ(ports.offers(3), 3);
  EXPECT_EQ(runner.result().reoffers, 2);
  std::vector<double> offered_at;
  for (const Publication& p : ports.Only(Publication::kSample)) {
    if (p.sequence_number == 3) offered_at.push_back(clock.seconds(p.at));
  }
  ASSERT_EQ(offered_at.size(), 3u);
  EXPECT_NEAR(offered_at[1] - offered_at[0], 1.0, 1e-9);
  EXPECT_NEAR(offered_at[2] - offered_at[1], 1.0, 1e-9);
  // The set point is not offered again with it.
  EXPECT_EQ(ports.Only(Publication::kSetPoint).size(), 1u);
  EXPECT_EQ(source.applied[3], Eigen::VectorXd::Constant(2, 103.0));
}

TEST(PlantRunnerTest, ASampleUnansweredWithinTheTimeoutEndsTheRunWithTheTimeoutCode) {
  FakeClock clock;
  FakeSource source(10, 0, 0.0);
  FakePorts ports(clock, 2, [](std::uint64_t k, int) {
    return k == 2 ? std::nullopt : std::optional<Duration>(1ms);
  });
  PlantRunnerOptions options = Lockstep();
  options.timeout = 5s;
  PlantRunner runner(source, ports, clock, options);
  const PlantRunResult& result = runner.Run();
  EXPECT_EQ(result.status, PlantRunStatus::kTimeout);
  EXPECT_EQ(ExitCodeOf(result.status), 3);
  EXPECT_EQ(result.applied, 2);
  EXPECT_EQ(source.applied.size(), 2u);
  EXPECT_EQ(ports.offers(2), 5);  // at 0, 1, 2, 3 and 4 s of the 5 s
  EXPECT_GE(clock.seconds(clock.Now()), 5.0);
  EXPECT_EQ(runner.Step(), PlantRunStatus::kTimeout);  // an ended run stays ended
}

TEST(PlantRunnerTest, TheSetPointIsPublishedOnChangeOnlyAndBeforeItsSample) {
  for (const bool lockstep : {true, false}) {
    FakeClock clock;
    FakeSource source(10, 0, 0.01);
    source.setpoint_changes = {0, 4, 7};
    FakePorts ports(clock, 2, AnswerAfter(1ms));
    PlantRunner runner(source, ports, clock, lockstep ? Lockstep() : RealTime());
    ASSERT_EQ(runner.Run().status, PlantRunStatus::kDone);
    std::vector<std::uint64_t> at;
    for (std::size_t i = 0; i < ports.published.size(); ++i) {
      const Publication& p = ports.published[i];
      if (p.kind != Publication::kSetPoint) continue;
      at.push_back(p.sequence_number);
      ASSERT_LT(i + 1, ports.published.size());
      EXPECT_EQ(ports.published[i + 1].kind, Publication::kSample);
      EXPECT_EQ(ports.published[i + 1].sequence_number, p.sequence_number);
      EXPECT_EQ(p.values, Eigen::VectorXd::Constant(2, 10.0) + source.R(p.sequence_number));
    }
    EXPECT_EQ(at, (std::vector<std::uint64_t>{0, 4, 7})) << (lockstep ? "lockstep" : "real time");
    // Lockstep: each is acknowledged before its sample goes out; real time does not wait.
    EXPECT_EQ(ports.acknowledgment_waits, lockstep ? 3 : 0);
  }
}

TEST(PlantRunnerTest, RealTimeStartsItsScheduleAtTheAnswerToSampleZero) {
  FakeClock clock;
  FakeSource source(5, 0, 0.01);
  // Sample 0 is answered only 2.5 s after its first offer (a controller that matched late).
  FakePorts ports(clock, 2, [](std::uint64_t k, int offer) {
    if (k == 0) return offer < 2 ? std::nullopt : std::optional<Duration>(500ms);
    return std::optional<Duration>(1ms);
  });
  PlantRunner runner(source, ports, clock, RealTime());
  ASSERT_EQ(runner.Run().status, PlantRunStatus::kDone);
  EXPECT_EQ(ports.offers(0), 3);
  const std::vector<Publication> samples = ports.Only(Publication::kSample);
  ASSERT_EQ(samples.size(), 7u);  // sample 0 three times, then 1..4
  const double start = clock.seconds(samples[2].at) + 0.5;
  // Sample k + 1 goes out at sample k's tick: start + k · 10 ms.
  for (std::size_t k = 1; k < 5; ++k) {
    EXPECT_NEAR(clock.seconds(samples[2 + k].at) - start, 0.01 * (k - 1), 1e-9) << "sample " << k;
  }
  EXPECT_EQ(runner.result().late, 0);
}

TEST(PlantRunnerTest, RealTimeCountsALateControlAndHoldsThePreviousOne) {
  FakeClock clock;
  FakeSource source(8, 0, 0.01);
  // Sample k is answered 5 ms after it goes out; samples 3 and 6 only after 15 ms, past
  // their tick (10 ms after they went out).
  FakePorts ports(clock, 2, [](std::uint64_t k, int) {
    return std::optional<Duration>(k == 3 || k == 6 ? 15ms : 5ms);
  });
  PlantRunner runner(source, ports, clock, RealTime());
  const PlantRunResult& result = runner.Run();
  ASSERT_EQ(result.status, PlantRunStatus::kDone);
  EXPECT_EQ(result.late, 2);
  ASSERT_EQ(source.applied.size(), 8u);
  EXPECT_EQ(source.applied[2], Eigen::VectorXd::Constant(2, 102.0));
  EXPECT_EQ(source.applied[3], Eigen::VectorXd::Constant(2, 102.0));  // 3's was late: 2's held
  EXPECT_EQ(source.applied[4], Eigen::VectorXd::Constant(2, 104.0));
  EXPECT_EQ(source.applied[6], Eigen::VectorXd::Constant(2, 105.0));
  // The schedule is absolute: the late answers did not shift it.
  const std::vector<Publication> samples = ports.Only(Publication::kSample);
  const double start = clock.seconds(samples[1].at);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    EXPECT_NEAR(clock.seconds(samples[k].at) - start, 0.01 * (k - 1), 1e-9) << "sample " << k;
  }
}

// A control that comes after its sample's tick is stale, also when no control for a later
// sample comes to replace it (lost, or its measurement lost on the way): applied at a later
// tick it would be a move where the controller's record does not have it, and the readback
// of that tick may never reach the controller. The MVs in force stay until a control comes
// in time, and each sample's readback says so.
TEST(PlantRunnerTest, AControlThatComesAfterItsTickIsNeverAppliedAtALaterTick) {
  FakeClock clock;
  FakeSource source(8, 0, 0.01);
  // Sample 3 is answered 15 ms after it goes out (5 ms past its tick); 4 and 5 never.
  FakePorts ports(clock, 2, [](std::uint64_t k, int) {
    if (k == 4 || k == 5) return std::optional<Duration>();
    return std::optional<Duration>(k == 3 ? 15ms : 5ms);
  });
  PlantRunner runner(source, ports, clock, RealTime());
  const PlantRunResult& result = runner.Run();
  ASSERT_EQ(result.status, PlantRunStatus::kDone);
  EXPECT_EQ(result.late, 3);
  ASSERT_EQ(source.applied.size(), 8u);
  for (std::size_t k = 3; k <= 5; ++k) {
    EXPECT_EQ(source.applied[k], Eigen::VectorXd::Constant(2, 102.0)) << "tick " << k;
  }
  EXPECT_EQ(source.applied[6], Eigen::VectorXd::Constant(2, 106.0));
  const std::vector<Publication> samples = ports.Only(Publication::kSample);
  ASSERT_EQ(samples.size(), 8u);
  EXPECT_EQ(samples[5].applied_u, Eigen::VectorXd::Constant(2, 102.0));
  EXPECT_EQ(samples[6].applied_u, Eigen::VectorXd::Constant(2, 102.0));
}

TEST(PlantRunnerTest, SamplesBetweenTheControllersSamplesAreNeverLate) {
  FakeClock clock;
  FakeSource source(6, 0, 0.01);
  source.control_due = false;  // --substeps: a control is not due at every publication
  FakePorts ports(clock, 2, [](std::uint64_t k, int) {
    return k == 0 ? std::optional<Duration>(1ms) : std::nullopt;
  });
  PlantRunner runner(source, ports, clock, RealTime());
  ASSERT_EQ(runner.Run().status, PlantRunStatus::kDone);
  EXPECT_EQ(runner.result().late, 0);
  EXPECT_EQ(source.applied.back(), Eigen::VectorXd::Constant(2, 100.0));  // sample 0's, held
}

TEST(PlantRunnerTest, TheIsePerCycleIsTheSumOverEachCyclesSamples) {
  FakeClock clock;
  const int cycle = 4, cycles = 3;
  FakeSource source(cycle * cycles, cycle, 0.0);
  source.setpoint_changes = {0, 3, 9};
  FakePorts ports(clock, 2, AnswerAfter(1ms));
  PlantRunner runner(source, ports, clock, Lockstep());
  const PlantRunResult& result = runner.Run();
  ASSERT_EQ(result.status, PlantRunStatus::kDone);
  ASSERT_EQ(result.ise_per_cycle.size(), static_cast<std::size_t>(cycles));
  for (int c = 0; c < cycles; ++c) {
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(2);
    for (long k = c * cycle; k < (c + 1) * cycle; ++k) {
      const Eigen::VectorXd e = source.R(k) - FakeSource::Y(k);
      for (int i = 0; i < 2; ++i) expected[i] += 0.5 * e[i] * e[i];  // T (r - y)², T = 0.5
    }
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(result.ise_per_cycle[c][i], expected[i], 1e-12 * expected[i])
          << "cycle " << c << " CV " << i;
    }
  }
}

TEST(PlantRunnerTest, AStopRequestEndsTheRunAsStopped) {
  FakeClock clock;
  FakeSource source(10, 0, 0.01);
  source.on_apply = [&](long k) {
    if (k == 3) clock.RequestStop();
  };
  FakePorts ports(clock, 2, AnswerAfter(1ms));
  PlantRunner runner(source, ports, clock, RealTime());
  const PlantRunResult& result = runner.Run();
  EXPECT_EQ(result.status, PlantRunStatus::kStopped);
  EXPECT_EQ(ExitCodeOf(result.status), 0);
  EXPECT_EQ(result.applied, 4);
}

TEST(PlantRunnerTest, AFailedWriteOrPlantEndsTheRunWithTheFailureCode) {
  {
    FakeClock clock;
    FakeSource source(10, 0, 0.0);
    FakePorts ports(clock, 2, AnswerAfter(1ms));
    ports.fail_sample = 2;
    PlantRunner runner(source, ports, clock, Lockstep());
    EXPECT_EQ(runner.Run().status, PlantRunStatus::kWriteFailed);
    EXPECT_EQ(ExitCodeOf(runner.result().status), 1);
    EXPECT_EQ(runner.result().applied, 2);
    EXPECT_TRUE(EndsOnceLast(ports));
  }
  {
    FakeClock clock;
    FakeSource source(10, 0, 0.0);
    source.fail_at = 1;
    FakePorts ports(clock, 2, AnswerAfter(1ms));
    PlantRunner runner(source, ports, clock, Lockstep());
    EXPECT_EQ(runner.Run().status, PlantRunStatus::kPlantFailed);
    EXPECT_EQ(ExitCodeOf(runner.result().status), 1);
    EXPECT_EQ(runner.result().applied, 1);
    EXPECT_TRUE(EndsOnceLast(ports));
  }
}

// The end of the run is announced once, after its last sample, however it ended (the
// failures are in AFailedWriteOrPlantEndsTheRunWithTheFailureCode).
TEST(PlantRunnerTest, EveryEndOfARunIsAnnouncedOnceAfterItsLastSample) {
  {
    FakeClock clock;
    FakeSource source(5, 0, 0.0);
    FakePorts ports(clock, 2, AnswerAfter(1ms));
    PlantRunner runner(source, ports, clock, Lockstep());
    EXPECT_EQ(runner.Run().status, PlantRunStatus::kDone);
    EXPECT_TRUE(EndsOnceLast(ports));
    EXPECT_EQ(runner.Step(), PlantRunStatus::kDone);  // asked again: not announced again
    EXPECT_TRUE(EndsOnceLast(ports));
  }
  {
    FakeClock clock;
    FakeSource source(10, 0, 0.0);
    FakePorts ports(clock, 2, [](std::uint64_t, int) { return std::nullopt; });
    PlantRunner runner(source, ports, clock, Lockstep());
    EXPECT_EQ(runner.Run().status, PlantRunStatus::kTimeout);
    EXPECT_TRUE(EndsOnceLast(ports));
  }
}

TEST(PlantRunnerTest, StepRunsOneSampleAtATime) {
  FakeClock clock;
  FakeSource source(3, 0, 0.0);
  FakePorts ports(clock, 2, AnswerAfter(1ms));
  PlantRunner runner(source, ports, clock, Lockstep());
  EXPECT_EQ(runner.Step(), PlantRunStatus::kRunning);
  EXPECT_EQ(runner.sample().sequence_number, 0u);
  EXPECT_EQ(runner.Step(), PlantRunStatus::kRunning);
  EXPECT_EQ(runner.Step(), PlantRunStatus::kDone);
  EXPECT_EQ(runner.sample().sequence_number, 2u);
  EXPECT_EQ(runner.result().applied, 3);
  EXPECT_EQ(runner.Step(), PlantRunStatus::kDone);
  EXPECT_EQ(runner.result().applied, 3);
}

// Each sample carries, as its readback, what the source applied over the interval before it
// (sample 0: the MVs held before the run), after the faults; none without readback.
TEST(PlantRunnerTest, EachSampleCarriesTheMvsAppliedBeforeIt) {
  for (const bool readback : {true, false}) {
    FakeClock clock;
    FakeSource source(40, 0, 0.01);
    FakePorts ports(clock, 2, AnswerAfter(1ms));
    ControlFaults faults({0.3, 7, {}, {}}, 2);
    PlantRunnerOptions options = Lockstep();
    options.readback = readback;
    options.faults = &faults;
    PlantRunner runner(source, ports, clock, options);
    ASSERT_EQ(runner.Run().status, PlantRunStatus::kDone);
    const std::vector<Publication> samples = ports.Only(Publication::kSample);
    ASSERT_EQ(samples.size(), 40u);
    ASSERT_EQ(source.applied.size(), 40u);
    EXPECT_GT(faults.held(), 5);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (!readback) {
        EXPECT_EQ(samples[k].applied_u.size(), 0) << k;
        continue;
      }
      const Eigen::VectorXd before = k == 0 ? Eigen::VectorXd::Zero(2) : source.applied[k - 1];
      EXPECT_EQ(samples[k].applied_u, before) << "sample " << k;
    }
  }
}

// A simulator whose own process stalls (here for 5 ticks, after sample 3) does not count the
// controls of the samples it then publishes at once as late: its schedule slips instead.
TEST(PlantRunnerTest, ASimulatorThatFellBehindSlipsItsScheduleInsteadOfCountingLate) {
  FakeClock clock;
  FakeSource source(12, 0, 0.01);
  source.on_apply = [&](long k) {
    if (k == 3) clock.Set(clock.Now() + 50ms);
  };
  FakePorts ports(clock, 2, AnswerAfter(2ms));
  PlantRunner runner(source, ports, clock, RealTime());
  const PlantRunResult& result = runner.Run();
  ASSERT_EQ(result.status, PlantRunStatus::kDone);
  EXPECT_EQ(result.late, 0);
  EXPECT_GE(result.slips, 1);
  // Every sample after the stall had at least half a period before its tick.
  const std::vector<Publication> samples = ports.Only(Publication::kSample);
  for (std::size_t k = 1; k + 1 < samples.size(); ++k) {
    EXPECT_GE(clock.seconds(samples[k + 1].at) - clock.seconds(samples[k].at), 0.005 - 1e-9)
        << "sample " << k;
  }
}

}  // namespace
}  // namespace neurodmc::plant
