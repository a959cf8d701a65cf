// A lossy network between the real plant and the real controller: neurodmc-relay joins the
// plant's domain to the controller's and loses, duplicates, reorders and delays (by two
// samples) the control path's samples, seeded.
// - Lockstep: the plant re-offers what goes unanswered, so every sample is used once and in
//   order whatever the network did: the ISE per cycle and the final weights equal the direct
//   loop's to round-off, with the faults counted on both sides (the relay's counters, the
//   controller's rejected duplicates and out-of-order samples).
// - Real time: nothing is waited for, so a sample lost on the way is a sample the controller
//   never sees and a control lost is one the plant never applies (about half of the samples
//   with the faults above): the DMC plans for the loss it sees, and the loop stays stable,
//   within a stated factor of the clean run's ISE in every cycle.
// - A blackout (the relay forwards nothing): the controller reports the silent plant within
//   two sample periods, and the plant counts the controls that did not come.
// The ISE figures of every run go to the test's output.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

// 10 % loss on each of the three topics of the control path, and duplicates, reorders and
// two-sample delays beside it: together a quarter of the samples meet a fault.
const std::vector<std::string> kLossy{"--loss",          "0.1",  "--duplicate",         "0.05",
                                      "--reorder",       "0.05", "--delay-probability", "0.05",
                                      "--delay-samples", "2"};

struct LoopRun {
  int plant_exit = -1;
  nlohmann::json plant;  // the plant's --summary
  nlohmann::json relay;  // the relay's --summary (empty for a direct run)
  std::string controller_log, plant_log, relay_log;
  std::vector<double> weights;
};

// The controller (and, unless @p relay_args is empty, the relay) started, then the plant run
// to its end; everything started is stopped by its PID.
LoopRun RunLoop(const std::string& name, int offset, const std::vector<std::string>* relay_args,
                const std::vector<std::string>& plant_args, std::chrono::seconds timeout) {
  const std::string folder = TestFolder("lossy_" + name);
  const std::string loop = TestLoopId(name);
  const int plant_domain = TestDomain(offset);
  const int controller_domain = relay_args != nullptr ? TestDomain(offset + 1) : plant_domain;
  LoopRun run;
  const std::string weights = folder + "/weights.txt";
  process::ChildProcess controller(
      LoopCommand(controller_domain, loop)("neurodmc-controller",
                                           {"--checkpoint", weights, "--checkpoint-every", "0"}),
      folder + "/controller.log");
  std::optional<process::ChildProcess> relay;
  if (relay_args != nullptr) {
    std::vector<std::string> argv{Binary("neurodmc-relay"),
                                  "--plant-domain",
                                  std::to_string(plant_domain),
                                  "--controller-domain",
                                  std::to_string(controller_domain),
                                  "--summary",
                                  folder + "/relay.json"};
    argv.insert(argv.end(), relay_args->begin(), relay_args->end());
    relay.emplace(argv, folder + "/relay.log");
  }
  std::vector<std::string> plant_extra{"--summary", folder + "/plant.json"};
  plant_extra.insert(plant_extra.end(), plant_args.begin(), plant_args.end());
  process::ChildProcess plant(LoopCommand(plant_domain, loop)("neurodmc-plant", plant_extra),
                              folder + "/plant.log");
  const std::optional<int> plant_exit = plant.Wait(timeout);
  run.plant_exit = plant_exit ? *plant_exit : plant.Stop();
  if (relay) {
    EXPECT_EQ(relay->Stop(), 0) << ReadFile(folder + "/relay.log");
  }
  EXPECT_EQ(controller.Stop(), 0) << ReadFile(folder + "/controller.log");
  run.plant = ReadJson(folder + "/plant.json");
  if (relay) run.relay = ReadJson(folder + "/relay.json");
  run.controller_log = ReadFile(folder + "/controller.log");
  run.plant_log = ReadFile(folder + "/plant.log");
  run.relay_log = ReadFile(folder + "/relay.log");
  run.weights = NumbersAfterHeader(weights);
  return run;
}

std::string Logs(const LoopRun& run) { return run.plant_log + run.relay_log + run.controller_log; }

std::string Totals(const LoopRun& run) {
  std::string text;
  for (double total : CycleTotals(run.plant))
    text += (text.empty() ? "" : " → ") + std::to_string(total);
  return text;
}

// How many lines of @p log hold @p fragment.
int CountLines(const std::string& log, const std::string& fragment) {
  int count = 0;
  for (std::size_t at = log.find(fragment); at != std::string::npos;
       at = log.find(fragment, at + 1)) {
    ++count;
  }
  return count;
}

void ExpectEveryFaultOnEveryControlPath(const nlohmann::json& relay) {
  for (const char* path : {"measurement", "disturbance", "control_action"}) {
    const auto& c = relay["paths"][path];
    for (const char* fault : {"dropped", "duplicated", "reordered", "delayed"}) {
      EXPECT_GT(c[fault].get<long>(), 0) << path << ": nothing " << fault << "\n" << relay;
    }
  }
}

TEST(LossyNetworkTest, LockstepThroughALossyRelayLearnsExactlyAsTheDirectLoop) {
  const int cycles = 3;
  // The plant re-offers an unanswered sample after 20 ms, not 1 s: a fault costs a re-offer.
  const std::vector<std::string> lockstep{"--lockstep", "--cycles", std::to_string(cycles),
                                          "--reoffer", "0.02"};
  const std::vector<std::string> clean;
  const LoopRun direct = RunLoop("direct", 0, nullptr, lockstep, 120s);
  ASSERT_EQ(direct.plant_exit, 0) << Logs(direct);
  const LoopRun relayed = RunLoop("clean", 2, &clean, lockstep, 120s);
  ASSERT_EQ(relayed.plant_exit, 0) << Logs(relayed);
  const LoopRun lossy = RunLoop("lossy", 4, &kLossy, lockstep, 240s);
  ASSERT_EQ(lossy.plant_exit, 0) << Logs(lossy);

  std::cout << "lockstep ISE per cycle: direct " << Totals(direct) << "; clean relay "
            << Totals(relayed) << "; lossy relay " << Totals(lossy) << "\n"
            << "lossy relay: " << lossy.relay["paths"].dump() << "\n";
  ASSERT_EQ(direct.plant["ise_per_cycle"].size(), static_cast<std::size_t>(cycles));
  const std::vector<double> reference = IsePerCycle(direct.plant);
  EXPECT_LE(MaxRelativeDifference(IsePerCycle(relayed.plant), reference), kWireRoundOff);
  EXPECT_LE(MaxRelativeDifference(IsePerCycle(lossy.plant), reference), kWireRoundOff);
  ASSERT_FALSE(direct.weights.empty());
  EXPECT_LE(MaxRelativeDifference(relayed.weights, direct.weights), kWireRoundOff);
  EXPECT_LE(MaxRelativeDifference(lossy.weights, direct.weights), kWireRoundOff)
      << "the faults changed what the network learned";
  for (double w : lossy.weights) EXPECT_TRUE(std::isfinite(w));

  // The clean relay forwarded everything once; the lossy one did every fault on every path.
  for (const char* path : {"measurement", "disturbance", "control_action"}) {
    const auto& c = relayed.relay["paths"][path];
    EXPECT_EQ(c["sent"].get<long>(), c["received"].get<long>()) << path;
    EXPECT_EQ(c["dropped"].get<long>(), 0) << path;
  }
  ExpectEveryFaultOnEveryControlPath(lossy.relay);
  // What reached the controller twice or late was answered again or dropped, never used: it
  // used each of the plant's samples exactly once.
  const std::string samples = "stopped after " + std::to_string(300 * cycles) + " samples";
  EXPECT_NE(lossy.controller_log.find(samples), std::string::npos) << lossy.controller_log;
  EXPECT_GT(CountLines(lossy.controller_log, "duplicate sequence number"), 0);
  EXPECT_GT(CountLines(lossy.controller_log, "out-of-order sequence number"), 0);
  EXPECT_GT(lossy.relay["last_controller_status"].begin()->at("rejected").get<long>(), 0);
  EXPECT_EQ(relayed.relay["last_controller_status"].begin()->at("rejected").get<long>(), 0);
}

TEST(LossyNetworkTest, RealTimeThroughALossyRelayStaysBoundedAndCountsWhatHappened) {
  // Four cycles: the fourth is where the plain DMC diverged with these faults (below).
  const int cycles = 4;
  // 3-min samples at ×18000: 10 ms each.
  const std::vector<std::string> real_time{"--time-scale", "18000", "--cycles",
                                           std::to_string(cycles)};
  const std::vector<std::string> clean;
  const LoopRun relayed = RunLoop("rt_clean", 0, &clean, real_time, 120s);
  ASSERT_EQ(relayed.plant_exit, 0) << Logs(relayed);
  const LoopRun lossy = RunLoop("rt_lossy", 2, &kLossy, real_time, 120s);
  ASSERT_EQ(lossy.plant_exit, 0) << Logs(lossy);

  const std::vector<double> clean_totals = CycleTotals(relayed.plant);
  const std::vector<double> lossy_totals = CycleTotals(lossy.plant);
  std::cout << "real-time ISE per cycle: clean relay " << Totals(relayed) << " ("
            << relayed.plant["late"] << " late); lossy relay " << Totals(lossy) << " ("
            << lossy.plant["late"] << " late)\n"
            << "lossy relay: " << lossy.relay["paths"].dump() << "\n"
            << "controller's last status: " << lossy.relay["last_controller_status"].dump() << "\n";
  ASSERT_EQ(lossy_totals.size(), static_cast<std::size_t>(cycles));
  ASSERT_EQ(clean_totals.size(), static_cast<std::size_t>(cycles));
  // Each sample's three messages must all come through for the plant to get its control on
  // time: about half of them do not. Stable, and within a stated factor of the clean run in
  // every cycle: measured 55.2 → 24.1 → 67.6 → 62.7 against 11.2 → 4.3 → 3.9 → 4.0 (5-17 ×;
  // 66.3 → 15.1 → 40.1 → 46.7 with --seed 2). Before the DMC planned for the loss it sees
  // (idl/README.md), the same faults made the loop ring in the fourth cycle: 3043, 760 ×.
  for (std::size_t c = 0; c < lossy_totals.size(); ++c) {
    EXPECT_TRUE(std::isfinite(lossy_totals[c]));
    EXPECT_LE(lossy_totals[c], 30.0 * clean_totals[c]) << "cycle " << c + 1;
  }
  for (double w : lossy.weights) EXPECT_TRUE(std::isfinite(w));
  ExpectEveryFaultOnEveryControlPath(lossy.relay);
  // The plant counted the controls that did not come in time, and the controller the
  // samples it did not use and those that never came.
  EXPECT_GT(lossy.plant["late"].get<long>(), 0);
  const auto& status = *lossy.relay["last_controller_status"].begin();
  EXPECT_GT(status["rejected"].get<long>(), 0);
  EXPECT_GT(status["held"].get<long>(), 0) << "no readback showed a lost control";
  std::smatch never_came;
  ASSERT_TRUE(
      std::regex_search(lossy.controller_log, never_came, std::regex(R"(([0-9]+) never came\))")))
      << lossy.controller_log;
  EXPECT_GT(std::stol(never_came[1]), 0) << "no lost measurement was passed over";
}

TEST(LossyNetworkTest, ABlackoutIsReportedWithinTwoSamplePeriods) {
  // Samples of half a second (×360): two periods are the silence watch's one-second floor,
  // so what it reports is the two periods. Sixteen samples first, so that the watch's
  // estimate of the period has forgotten the start-up (sample 0's re-offer after a second).
  const double period = 0.5;
  const std::vector<std::string> blackout{"--blackout-after", "16", "--blackout-for", "3"};
  const LoopRun run =
      RunLoop("blackout", 0, &blackout, {"--time-scale", "360", "--samples", "30"}, 120s);
  ASSERT_EQ(run.plant_exit, 0) << Logs(run);
  EXPECT_EQ(run.relay["blackouts"].get<long>(), 1) << run.relay;
  // The 17th measurement received: sample 16, or 15 when sample 0 was re-offered once.
  EXPECT_GE(run.relay["blackout_from_sequence"].get<long>(), 14) << run.relay;
  EXPECT_LE(run.relay["blackout_from_sequence"].get<long>(), 16) << run.relay;
  EXPECT_GT(run.relay["paths"]["measurement"]["blacked_out"].get<long>(), 0);

  const std::regex silent(
      R"(no measurement for ([0-9.]+) s \(its sample period is about ([0-9.]+) s\))");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(run.controller_log, match, silent)) << run.controller_log;
  const double silence = std::stod(match[1]);
  const double estimated = std::stod(match[2]);
  std::cout << "blackout: the controller reported the plant silent after " << silence
            << " s (its estimate of the period " << estimated << " s, the period " << period
            << " s); the plant counted " << run.plant["late"] << " late controls\n";
  // Two periods, and the main thread's wake-up on a loaded machine beside them.
  EXPECT_LE(silence, 2.0 * period + 0.5) << run.controller_log;
  EXPECT_NE(run.controller_log.find("measurements again after"), std::string::npos)
      << "the loop did not come back after the blackout";
  // Three seconds without controls are six sample periods: the plant counted them late.
  EXPECT_GE(run.plant["late"].get<long>(), 4) << run.plant_log;
  EXPECT_GT(run.relay["paths"]["measurement"]["sent"].get<long>(), 16) << "nothing after it";
}

}  // namespace
}  // namespace neurodmc::testing
