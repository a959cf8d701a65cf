// A hot-standby controller with the real processes: a plant, a primary controller and a
// standby (--standby) on one loop, and a tap of the test's own on the loop's controls and
// measurements. The primary is killed with SIGKILL (by PID) at a seeded random sample, or
// stopped with SIGSTOP and continued with SIGCONT; the standby must take over within two
// samples, bumplessly, and an old primary that comes back must not fight it.
//
// - Lockstep, 20 seeded trials (UDP only): each run's applied MVs (the readback of every
// measurement)
//   are compared with those of one clean run of a single controller on the same plant
//   (deterministic in lockstep): the largest difference is the bump of the takeover, and
//   anything after it. The samples no controller answered (the plant waited) must be 0.
// - Real time (the plant holds the last MV at each tick): the controls that came after the
//   plant's next tick (stale MVs held) around the kill are counted; at most two samples.
// - SIGSTOP / SIGCONT in real time: the standby takes over; the old primary, continued,
//   hears the greater drive term, stands down and follows, and no control of it is applied.
// The table of the 20 lockstep trials goes to the test's output.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/writer_id.h"
#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// The loop as a reader of the test's own sees it: every control (its writer, when it came)
// and every measurement's readback (the MVs the plant applied), in arrival order.
class StandbyLoopTap {
 public:
  struct Control {
    std::uint64_t sequence_number = 0;
    std::vector<double> u;
    std::string writer;
    Clock::time_point at;
  };
  struct Sample {
    std::uint64_t sequence_number = 0;
    std::vector<double> applied_u;
    Clock::time_point at;
  };

  StandbyLoopTap(int domain, const std::string& loop) : participant_(domain) {
    dds::ReaderOptions<neurodmc::ControlAction> on_control;
    on_control.on_sample = [this, loop](const neurodmc::ControlAction& c,
                                        const eprosima::fastdds::dds::SampleInfo& info) {
      if (c.loop_id() != loop) return;
      const Clock::time_point now = Clock::now();
      std::lock_guard<std::mutex> lock(mutex_);
      controls_.push_back(
          {c.sequence_number(), c.u(), dds::WriterId(info.publication_handle), now});
    };
    dds::ReaderOptions<neurodmc::Measurement> on_measurement;
    on_measurement.on_sample = [this, loop](const neurodmc::Measurement& m, const auto&) {
      if (m.loop_id() != loop) return;
      const Clock::time_point now = Clock::now();
      std::lock_guard<std::mutex> lock(mutex_);
      samples_.push_back({m.sequence_number(), m.applied_u(), now});
    };
    controls_reader_.emplace(participant_, std::move(on_control));
    measurements_reader_.emplace(participant_, std::move(on_measurement));
    // The plant waits for as many disturbance readers as measurement readers.
    disturbances_reader_.emplace(participant_, dds::ReaderOptions<neurodmc::Disturbance>());
  }
  std::vector<Control> controls() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return controls_;
  }
  std::vector<Sample> samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  // The writer of the first control (the primary's); empty before it.
  std::string first_writer() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return controls_.empty() ? std::string() : controls_.front().writer;
  }
  // The newest sample answered by @p writer (none before its first control).
  std::optional<std::uint64_t> NewestOf(const std::string& writer) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<std::uint64_t> newest;
    for (const Control& c : controls_) {
      if (c.writer == writer && (!newest || c.sequence_number > *newest)) {
        newest = c.sequence_number;
      }
    }
    return newest;
  }

 private:
  dds::Participant participant_;
  std::optional<dds::TypedReader<neurodmc::ControlAction>> controls_reader_;
  std::optional<dds::TypedReader<neurodmc::Measurement>> measurements_reader_;
  std::optional<dds::TypedReader<neurodmc::Disturbance>> disturbances_reader_;
  mutable std::mutex mutex_;
  std::vector<Control> controls_;
  std::vector<Sample> samples_;
};

// The first readback of each sample (a re-offer repeats it), by sequence number.
std::map<std::uint64_t, std::vector<double>> StandbyAppliedBySample(const StandbyLoopTap& tap) {
  std::map<std::uint64_t, std::vector<double>> applied;
  for (const StandbyLoopTap::Sample& s : tap.samples())
    applied.emplace(s.sequence_number, s.applied_u);
  return applied;
}

// The largest |difference| of the applied MVs of two runs over the samples both have.
double LargestAppliedDifference(const std::map<std::uint64_t, std::vector<double>>& a,
                                const std::map<std::uint64_t, std::vector<double>>& b,
                                std::size_t* compared) {
  double worst = 0.0;
  *compared = 0;
  for (const auto& [k, u] : a) {
    const auto other = b.find(k);
    if (other == b.end()) continue;
    if (other->second.size() != u.size()) return INFINITY;
    for (std::size_t j = 0; j < u.size(); ++j) {
      worst = std::max(worst, std::abs(u[j] - other->second[j]));
    }
    ++*compared;
  }
  return worst;
}

// The number in a standby's exit line "... steps compared ..., largest difference X".
std::optional<double> StandbyFollowError(const std::string& log) {
  const std::string text = ReadFile(log);
  const std::string key = "largest difference ";
  const std::size_t at = text.rfind(key);
  if (at == std::string::npos) return std::nullopt;
  return std::strtod(text.c_str() + at + key.size(), nullptr);
}

// The controls of the failover: the primary's newest, the standby's first, and when the
// standby's first came after the measurement it answers (ms).
struct Failover {
  std::uint64_t primary_last = 0;
  std::uint64_t standby_first = 0;
  double answer_ms = 0.0;
};

std::optional<Failover> FindTakeover(const StandbyLoopTap& tap, const std::string& primary) {
  const std::vector<StandbyLoopTap::Control> controls = tap.controls();
  const std::vector<StandbyLoopTap::Sample> samples = tap.samples();
  std::optional<Failover> found;
  for (const StandbyLoopTap::Control& c : controls) {
    if (c.writer == primary) continue;
    Failover f;
    f.primary_last = tap.NewestOf(primary).value_or(0);
    f.standby_first = c.sequence_number;
    for (const StandbyLoopTap::Sample& s : samples) {
      if (s.sequence_number == c.sequence_number) {
        f.answer_ms = std::chrono::duration<double, std::milli>(c.at - s.at).count();
        break;
      }
    }
    found = f;
    break;
  }
  return found;
}

struct FailoverTrial {
  std::uint64_t kill_at = 0;
  Failover failover;
  long unanswered = 0;  // samples between the primary's last answer and the standby's first
  double bump = 0.0;    // largest |applied MV difference| against the clean run
  double follow = 0.0;  // the standby's largest step difference while it followed
  std::size_t compared = 0;
};

// Round-off of the wire's absolute values: bumpless means below this (MVs of order 1).
constexpr double kBumpBound = 1e-9;

constexpr int kLockstepSamples = 200;

TEST(HotStandbyTest, TwentySeededKillsOfThePrimaryInLockstepAreTakenOverBumplessly) {
  const std::string folder = TestFolder("hot_standby_lockstep");
  const int domain = TestDomain();
  // UDP only: a process killed while it writes into a peer's shared-memory port can stall
  // that port for about a second (Fast DDS's port health check); seen once in 20 kills.
  const std::vector<std::string> plant_args{
      "--lockstep", "--samples", std::to_string(kLockstepSamples), "--timeout", "30", "--udp"};

  // The clean run: one controller alone.
  std::map<std::uint64_t, std::vector<double>> reference;
  {
    const std::string loop = TestLoopId("hs-clean");
    const LoopCommand argv(domain, loop);
    StandbyLoopTap tap(domain, loop);
    process::ChildProcess controller(argv("neurodmc-controller", {"--udp"}),
                                     folder + "/clean-controller.log");
    std::vector<std::string> args = plant_args;
    args.insert(args.end(), {"--wait-readers", "2"});
    process::ChildProcess plant(argv("neurodmc-plant", args), folder + "/clean-plant.log");
    const auto code = plant.Wait(120s);
    ASSERT_TRUE(code.has_value()) << ReadFile(folder + "/clean-plant.log");
    ASSERT_EQ(*code, 0) << ReadFile(folder + "/clean-plant.log");
    EXPECT_EQ(controller.Stop(), 0);
    reference = StandbyAppliedBySample(tap);
    ASSERT_EQ(reference.size(), static_cast<std::size_t>(kLockstepSamples));
  }

  std::mt19937_64 random(20261225);
  std::uniform_int_distribution<std::uint64_t> kill_sample(20, 150);
  std::vector<FailoverTrial> trials;
  for (int i = 0; i < 20; ++i) {
    SCOPED_TRACE("trial " + std::to_string(i));
    FailoverTrial trial;
    trial.kill_at = kill_sample(random);
    const std::string loop = TestLoopId("hs-" + std::to_string(i));
    const std::string prefix = folder + "/trial" + std::to_string(i);
    const LoopCommand argv(domain, loop);
    StandbyLoopTap tap(domain, loop);
    process::ChildProcess primary(argv("neurodmc-controller", {"--udp"}), prefix + "-primary.log");
    process::ChildProcess standby(
        argv("neurodmc-controller", {"--standby", "--takeover-timeout", "0.02", "--udp"}),
        prefix + "-standby.log");
    ASSERT_TRUE(WaitUntil(
        [&] { return FileContains(prefix + "-standby.log", "waiting for measurements"); }, 30s));
    std::vector<std::string> args = plant_args;
    args.insert(args.end(), {"--wait-readers", "3"});
    process::ChildProcess plant(argv("neurodmc-plant", args), prefix + "-plant.log");
    ASSERT_TRUE(WaitUntil(
        [&] {
          const std::string first = tap.first_writer();
          const auto newest = first.empty() ? std::nullopt : tap.NewestOf(first);
          return newest && *newest >= trial.kill_at;
        },
        60s))
        << ReadFile(prefix + "-plant.log");
    const std::string primary_writer = tap.first_writer();
    primary.Kill();
    const auto code = plant.Wait(120s);
    ASSERT_TRUE(code.has_value()) << ReadFile(prefix + "-plant.log");
    EXPECT_EQ(*code, 0) << ReadFile(prefix + "-plant.log") << ReadFile(prefix + "-standby.log");
    EXPECT_EQ(standby.Stop(), 0) << ReadFile(prefix + "-standby.log");
    EXPECT_TRUE(FileContains(prefix + "-standby.log", "took over from controller"))
        << ReadFile(prefix + "-standby.log");

    const std::optional<Failover> failover = FindTakeover(tap, primary_writer);
    ASSERT_TRUE(failover) << "no control of the standby\n" << ReadFile(prefix + "-standby.log");
    trial.failover = *failover;
    trial.unanswered =
        static_cast<long>(failover->standby_first) - static_cast<long>(failover->primary_last) - 1;
    const auto applied = StandbyAppliedBySample(tap);
    EXPECT_EQ(applied.size(), static_cast<std::size_t>(kLockstepSamples));
    trial.bump = LargestAppliedDifference(applied, reference, &trial.compared);
    trial.follow = StandbyFollowError(prefix + "-standby.log").value_or(INFINITY);
    // The standby's first answer is to the sample after the last answer of the primary the
    // tap saw (or that one again: the kill fell between the primary's control and its status;
    // or one later: the primary's last control reached the plant, not the tap). The plant
    // ran every sample, each with the clean run's MVs: none went unanswered.
    EXPECT_LE(trial.unanswered, 1) << "the standby took over more than two samples late";
    EXPECT_GE(trial.unanswered, -1);
    EXPECT_LE(trial.bump, kBumpBound);
    EXPECT_LE(trial.follow, kBumpBound);
    EXPECT_EQ(trial.compared, static_cast<std::size_t>(kLockstepSamples));
    trials.push_back(trial);
  }

  std::cout << "\nhot standby, lockstep, " << kLockstepSamples
            << " samples a run, takeover timeout 20 ms; bump = largest |applied MV - clean run|"
               " over the run\n"
            << "trial  kill at  primary's last  standby's first  skipped     answer (ms)  "
               "bump        standby's step difference\n";
  double worst_bump = 0.0;
  long worst_unanswered = 0;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const FailoverTrial& t = trials[i];
    worst_bump = std::max(worst_bump, t.bump);
    worst_unanswered = std::max(worst_unanswered, std::max(0L, t.unanswered));
    std::cout << std::setw(5) << i << std::setw(9) << t.kill_at << std::setw(16)
              << t.failover.primary_last << std::setw(17) << t.failover.standby_first
              << std::setw(12) << std::max(0L, t.unanswered) << std::setw(13) << std::fixed
              << std::setprecision(1) << t.failover.answer_ms << "  " << std::scientific
              << std::setprecision(2) << std::setw(10) << t.bump << "  " << t.follow << "\n"
              << std::defaultfloat;
  }
  std::cout << "largest bump " << worst_bump << ", most samples unanswered " << worst_unanswered
            << " (of 20 trials)\n";
}

// Real time: the plant applies at each tick the control it holds. Around the kill, a
// control that came after the plant's next tick left a stale MV in force: at most 2.
TEST(HotStandbyTest, InRealTimeTheStandbyTakesOverWithinTwoSamples) {
  const std::string folder = TestFolder("hot_standby_real_time");
  const int domain = TestDomain();
  std::mt19937_64 random(7);
  std::uniform_int_distribution<std::uint64_t> kill_sample(60, 140);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("trial " + std::to_string(i));
    const std::uint64_t kill_at = kill_sample(random);
    const std::string loop = TestLoopId("hs-rt-" + std::to_string(i));
    const std::string prefix = folder + "/trial" + std::to_string(i);
    const LoopCommand argv(domain, loop);
    StandbyLoopTap tap(domain, loop);
    // 20 ms a sample (3 min at ×9000); the standby waits half of it.
    process::ChildProcess primary(argv("neurodmc-controller"), prefix + "-primary.log");
    process::ChildProcess standby(
        argv("neurodmc-controller", {"--standby", "--time-scale", "9000"}),
        prefix + "-standby.log");
    ASSERT_TRUE(WaitUntil(
        [&] { return FileContains(prefix + "-standby.log", "waiting for measurements"); }, 30s));
    process::ChildProcess plant(
        argv("neurodmc-plant", {"--time-scale", "9000", "--samples", "250", "--wait-readers", "3"}),
        prefix + "-plant.log");
    ASSERT_TRUE(WaitUntil(
        [&] {
          const std::string first = tap.first_writer();
          const auto newest = first.empty() ? std::nullopt : tap.NewestOf(first);
          return newest && *newest >= kill_at;
        },
        60s))
        << ReadFile(prefix + "-plant.log");
    const std::string primary_writer = tap.first_writer();
    primary.Kill();
    const auto code = plant.Wait(60s);
    ASSERT_TRUE(code.has_value()) << ReadFile(prefix + "-plant.log");
    EXPECT_EQ(*code, 0) << ReadFile(prefix + "-plant.log");
    EXPECT_EQ(standby.Stop(), 0) << ReadFile(prefix + "-standby.log");
    const std::optional<Failover> failover = FindTakeover(tap, primary_writer);
    ASSERT_TRUE(failover) << ReadFile(prefix + "-standby.log");
    // Stale samples at the takeover: from the first sample the primary left unanswered to
    // the standby's first answer, each sample whose control came after the next tick.
    const auto samples = tap.samples();
    std::map<std::uint64_t, Clock::time_point> published;
    for (const auto& s : samples) published.emplace(s.sequence_number, s.at);
    std::map<std::uint64_t, Clock::time_point> answered;
    for (const auto& c : tap.controls()) answered.emplace(c.sequence_number, c.at);
    int stale = 0;
    for (std::uint64_t k = failover->primary_last + 1; k <= failover->standby_first + 2; ++k) {
      const auto next_tick = published.find(k + 1);
      const auto answer = answered.find(k);
      if (next_tick == published.end()) break;
      if (answer == answered.end() || answer->second > next_tick->second) ++stale;
    }
    std::cout << "real time trial " << i << ": killed after sample " << failover->primary_last
              << ", standby's first answer to sample " << failover->standby_first << " after "
              << failover->answer_ms << " ms, stale MVs held " << stale << " sample(s), the "
              << "standby's step difference while it followed "
              << StandbyFollowError(prefix + "-standby.log").value_or(INFINITY) << "\n";
    EXPECT_LE(stale, 2);
    EXPECT_LE(failover->standby_first, failover->primary_last + 2);
    EXPECT_LE(StandbyFollowError(prefix + "-standby.log").value_or(INFINITY), kBumpBound);
  }
}

// The primary stalls (SIGSTOP) and comes back (SIGCONT): the standby takes over; the old
// primary hears the greater drive term, stands down and follows, and the plant applies no
// control of it for a sample after the takeover.
TEST(HotStandbyTest, AStalledPrimaryThatComesBackStandsDownAndDoesNotFight) {
  const std::string folder = TestFolder("hot_standby_stall");
  const int domain = TestDomain();
  const std::string loop = TestLoopId("hs-stall");
  const LoopCommand argv(domain, loop);
  StandbyLoopTap tap(domain, loop);
  // The same timeout for both (half of the plant's 20 ms sample): the old primary follows
  // with it once it stands down.
  process::ChildProcess primary(argv("neurodmc-controller", {"--time-scale", "9000"}),
                                folder + "/primary.log");
  process::ChildProcess standby(argv("neurodmc-controller", {"--standby", "--time-scale", "9000"}),
                                folder + "/standby.log");
  ASSERT_TRUE(WaitUntil(
      [&] { return FileContains(folder + "/standby.log", "waiting for measurements"); }, 30s));
  process::ChildProcess plant(
      argv("neurodmc-plant", {"--time-scale", "9000", "--samples", "300", "--wait-readers", "3"}),
      folder + "/plant.log");
  ASSERT_TRUE(WaitUntil(
      [&] {
        const std::string first = tap.first_writer();
        return !first.empty() && tap.NewestOf(first).value_or(0) >= 80;
      },
      60s))
      << ReadFile(folder + "/plant.log");
  const std::string primary_writer = tap.first_writer();
  ASSERT_EQ(::kill(primary.pid(), SIGSTOP), 0);
  // The standby drives: 40 samples of its own (0.8 s), then the primary continues.
  ASSERT_TRUE(WaitUntil(
      [&] {
        const auto failover = FindTakeover(tap, primary_writer);
        if (!failover) return false;
        for (const auto& c : tap.controls()) {
          if (c.writer != primary_writer && c.sequence_number >= failover->standby_first + 40) {
            return true;
          }
        }
        return false;
      },
      30s))
      << ReadFile(folder + "/standby.log");
  const std::uint64_t resumed_at = tap.NewestOf(tap.controls().back().writer).value_or(0);
  ASSERT_EQ(::kill(primary.pid(), SIGCONT), 0);
  EXPECT_TRUE(WaitUntil([&] { return FileContains(folder + "/primary.log", "stands down"); }, 30s))
      << ReadFile(folder + "/primary.log");
  const auto code = plant.Wait(60s);
  ASSERT_TRUE(code.has_value()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(*code, 0) << ReadFile(folder + "/plant.log");
  EXPECT_FALSE(primary.Finished()) << "the old primary follows; it does not exit";
  EXPECT_EQ(primary.Stop(), 0) << ReadFile(folder + "/primary.log");
  EXPECT_EQ(standby.Stop(), 0) << ReadFile(folder + "/standby.log");

  // Who answered each sample first (what the plant applied), and what the old primary sent
  // after it was continued.
  const std::optional<Failover> failover = FindTakeover(tap, primary_writer);
  ASSERT_TRUE(failover);
  std::map<std::uint64_t, std::string> first_answer;
  long old_primary_after = 0, old_primary_first = 0;
  for (const auto& c : tap.controls()) {
    const bool first = first_answer.emplace(c.sequence_number, c.writer).second;
    if (c.writer == primary_writer && c.sequence_number >= failover->standby_first) {
      ++old_primary_after;
      if (first) ++old_primary_first;
    }
  }
  std::cout << "stall: primary stopped after sample " << failover->primary_last
            << ", the standby's first answer: sample " << failover->standby_first << " after "
            << failover->answer_ms << " ms; continued at about sample " << resumed_at
            << "; controls the old primary sent for samples after the takeover: "
            << old_primary_after
            << ", of them applied (first for their sample): " << old_primary_first << "\n";
  EXPECT_LE(failover->standby_first, failover->primary_last + 2);
  EXPECT_EQ(old_primary_first, 0) << "the old primary's control was applied: it fought";
  EXPECT_TRUE(FileContains(folder + "/primary.log", "follows it as a hot standby"));
}

}  // namespace
}  // namespace neurodmc::testing
