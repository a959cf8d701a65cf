// kill -9 anywhere: a seeded harness of 30 trials on one running loop (lockstep plant,
// controller with periodic checkpoints, monitor). Each trial waits a random number of
// answered samples, kills one process chosen at random and starts it again on the same
// command line, then checks what that process promises:
// - controller: it resumes from its checkpoint, and the samples answered after the
//   checkpoint it resumed from (the learning lost) are at most one checkpoint period. With
//   --checkpoint-every 1 each sample's checkpoint is written before its answer goes out, so
//   none may be lost. (With a longer period the main thread writes the checkpoints when it
//   gets the CPU: on a loaded machine a fast lockstep loop ran 71 samples past a period of
//   10, which is what the period means there, not a bound.)
// - plant: its new run (sample 0 again, the old one never ended) is answered, not dropped;
// - monitor: its next run records, every row its log held before the kill is still there,
//   and the file passes PRAGMA integrity_check.
// The table of the trials (what was killed, when, what was lost) goes to the test's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "tests/integration/log_database.h"
#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

constexpr int kCheckpointEvery = 1;

// The accepted statuses of the loop as a reader of the test's own sees them, in arrival
// order: the clock of the trials, and what the controller had answered when it was killed.
class AnsweredSamples {
 public:
  AnsweredSamples(int domain, const std::string& loop) : participant_(domain) {
    dds::ReaderOptions<neurodmc::ControllerStatus> options;
    options.on_sample = [this, loop](const neurodmc::ControllerStatus& s, const auto&) {
      if (s.loop_id() != loop || !s.accepted()) return;
      std::lock_guard<std::mutex> lock(mutex_);
      sequence_numbers_.push_back(s.sequence_number());
    };
    reader_.emplace(participant_, std::move(options));
  }
  std::size_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return sequence_numbers_.size();
  }
  // The arrival of the first answer to sample @p sequence_number from arrival @p from on.
  std::optional<std::size_t> FirstSince(std::size_t from, std::uint64_t sequence_number) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = from; i < sequence_numbers_.size(); ++i) {
      if (sequence_numbers_[i] == sequence_number) return i;
    }
    return std::nullopt;
  }
  // The largest sequence number answered from arrival @p from on (none before any).
  std::optional<std::uint64_t> LargestSince(std::size_t from) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (from >= sequence_numbers_.size()) return std::nullopt;
    return *std::max_element(sequence_numbers_.begin() + static_cast<std::ptrdiff_t>(from),
                             sequence_numbers_.end());
  }

 private:
  dds::Participant participant_;
  std::optional<dds::TypedReader<neurodmc::ControllerStatus>> reader_;
  mutable std::mutex mutex_;
  std::vector<std::uint64_t> sequence_numbers_;
};

// The sample after which the controller of @p log says it resumed ("resumed from F after
// sample K"); none while it has not said so.
std::optional<std::uint64_t> ResumedAfter(const std::string& log) {
  const std::string text = ReadFile(log);
  const std::size_t at = text.find(" after sample ", text.find("resumed from "));
  if (text.find("resumed from ") == std::string::npos || at == std::string::npos) {
    return std::nullopt;
  }
  return std::strtoull(text.c_str() + at + 14, nullptr, 10);
}

// What the controller logs when a restarted plant's sample 0 begins a new run.
constexpr char kNewRunLine[] = "the plant restarted without ending its run";

std::size_t Occurrences(const std::string& text, const std::string& fragment) {
  std::size_t count = 0;
  for (std::size_t at = text.find(fragment); at != std::string::npos;
       at = text.find(fragment, at + 1)) {
    ++count;
  }
  return count;
}

struct Trial {
  std::string victim;
  std::size_t after = 0;  // answered samples since the previous trial
  long lost = 0;          // controller: samples answered after its checkpoint; monitor: rows
};

TEST(KillAnywhereTest, ThirtyKillsOfARandomProcessAtARandomMomentAreEachSurvived) {
  const std::string folder = TestFolder("kill_anywhere");
  const std::string checkpoint = folder + "/checkpoint.txt";
  const std::string db = folder + "/log.sqlite";
  const int domain = TestDomain();
  const std::string loop = TestLoopId("kill9");
  const LoopCommand argv(domain, loop);
  AnsweredSamples answered(domain, loop);

  const std::vector<std::string> controller_command =
      argv("neurodmc-controller",
           {"--checkpoint", checkpoint, "--checkpoint-every", std::to_string(kCheckpointEvery)});
  // Lockstep: the plant waits (re-offering its sample every second) while no controller
  // answers; far longer than the test, it is ended by PID.
  const std::vector<std::string> plant_command =
      argv("neurodmc-plant", {"--lockstep", "--cycles", "1000", "--timeout", "60"});
  const std::vector<std::string> monitor_command =
      argv("neurodmc-monitor", {"--db", db, "--view", "none", "--no-plots"});
  int starts[3] = {1, 1, 1};
  auto log_of = [&](int which) {
    static const char* const kNames[] = {"controller", "plant", "monitor"};
    return folder + "/" + kNames[which] + "_" + std::to_string(starts[which]) + ".log";
  };
  std::optional<process::ChildProcess> processes[3];
  processes[0].emplace(controller_command, log_of(0));
  processes[2].emplace(monitor_command, log_of(2));
  processes[1].emplace(plant_command, log_of(1));
  const std::vector<std::string>* commands[3] = {&controller_command, &plant_command,
                                                 &monitor_command};
  auto restart = [&](int which) {
    ++starts[which];
    processes[which].emplace(*commands[which], log_of(which));
  };
  auto logs = [&] { return ReadFile(log_of(0)) + ReadFile(log_of(1)) + ReadFile(log_of(2)); };

  std::mt19937 random(20261225);
  std::uniform_int_distribution<int> victim(0, 2);
  std::uniform_int_distribution<std::size_t> samples_before_kill(1, 300);
  std::vector<Trial> trials;
  std::size_t run_start = 0;  // the first arrival of the plant's current run
  for (int t = 0; t < 30; ++t) {
    SCOPED_TRACE("trial " + std::to_string(t + 1));
    const int which = victim(random);
    Trial trial{which == 0   ? "controller"
                : which == 1 ? "plant"
                             : "monitor",
                samples_before_kill(random), 0};
    const std::size_t from = answered.count();
    ASSERT_TRUE(WaitUntil([&] { return answered.count() >= from + trial.after; }, 60s))
        << "the loop stopped answering\n"
        << logs();
    long rows_before = 0;
    int monitor_run = 0;
    if (which == 2) {
      const LogDatabase log(db);
      monitor_run = static_cast<int>(log.Number("SELECT MAX(id) FROM run"));
      rows_before = log.MeasurementsOfRun(monitor_run);
    }
    const std::size_t new_runs_before = Occurrences(ReadFile(log_of(0)), kNewRunLine);
    EXPECT_EQ(processes[which]->Kill(), 128 + 9);
    const std::uint64_t last_at_kill = answered.LargestSince(run_start).value_or(0);
    restart(which);

    if (which == 0) {
      std::optional<std::uint64_t> resumed;
      ASSERT_TRUE(WaitUntil([&] { return (resumed = ResumedAfter(log_of(0))).has_value(); }, 30s))
          << ReadFile(log_of(0));
      // Statuses of the killed controller still on their way have come by the time the new
      // one has started; what it answered last is the largest of the plant's current run.
      const std::uint64_t last = answered.LargestSince(run_start).value_or(0);
      trial.lost = static_cast<long>(last) - static_cast<long>(*resumed);
      EXPECT_LE(trial.lost, 0) << "a sample was answered after the checkpoint it resumed from";
    }
    // Whatever was restarted, the loop goes on: new samples are answered.
    const std::size_t resumed_at = answered.count();
    ASSERT_TRUE(WaitUntil([&] { return answered.count() >= resumed_at + 5; }, 30s))
        << "no answer after the restart of the " << trial.victim << "\n"
        << logs();
    if (which == 1) {
      // The plant's new run begins with the answer to its sample 0: the old run's last
      // answers can still reach this reader after the restart (seen in CI, 54 samples past
      // the new run's on a loaded machine), and one writer's answers arrive in order.
      run_start = answered.FirstSince(resumed_at, 0).value_or(resumed_at);
    }
    if (which == 1 && last_at_kill > 0) {
      // Its sample 0 came after later ones: the controller took it for a new run.
      EXPECT_GT(Occurrences(ReadFile(log_of(0)), kNewRunLine), new_runs_before) << logs();
    }
    if (which == 2) {
      ASSERT_TRUE(
          WaitUntil([&] { return LogDatabase(db).MeasurementsOfRun(monitor_run + 1) >= 1; }, 30s))
          << "the restarted monitor records nothing\n"
          << ReadFile(log_of(2));
      const LogDatabase log(db);
      const long rows_after = log.MeasurementsOfRun(monitor_run);
      EXPECT_GE(rows_after, rows_before) << "rows of the killed run were lost";
      EXPECT_EQ(log.Column("PRAGMA integrity_check"), std::vector<std::string>{"ok"});
      // What it had not committed when it died: the samples answered up to the kill that
      // are past the newest one of its log (its write batch).
      const std::string run = std::to_string(monitor_run);
      const long newest = log.Number(
          "SELECT MAX(seq) FROM measurement WHERE rx >= (SELECT first_rx FROM run WHERE id = " +
          run + ") AND rx < (SELECT first_rx FROM run WHERE id = " + run + " + 1)");
      trial.lost = std::max(0L, static_cast<long>(last_at_kill) - newest);
    }
    trials.push_back(trial);
  }

  for (int which : {1, 0, 2}) EXPECT_EQ(processes[which]->Stop(), 0) << ReadFile(log_of(which));
  const LogDatabase log(db);
  EXPECT_EQ(log.Column("PRAGMA integrity_check"), std::vector<std::string>{"ok"});
  std::cout << "trial | killed | after (answered samples) | lost (controller: samples answered "
               "after its checkpoint; monitor: samples answered before the kill past the newest "
               "in its log)\n";
  for (std::size_t i = 0; i < trials.size(); ++i) {
    std::cout << i + 1 << " | " << trials[i].victim << " | " << trials[i].after << " | "
              << (trials[i].victim == "plant" ? std::string("-") : std::to_string(trials[i].lost))
              << "\n";
  }
}

}  // namespace
}  // namespace neurodmc::testing
