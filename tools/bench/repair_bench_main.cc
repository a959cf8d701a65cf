// neurodmc-bench-repair: how long the reliable protocol, with the shipped QoS profiles,
// takes to repair what a lossy link loses from a burst of many loops.
//
//   Writer<Measurement> (shipped profile) ──UDPv4, drops --loss of the data packets──→
//   Reader<Measurement> (shipped profile), both in this process
//
// Each trial writes --loops × --rounds samples back to back and waits up to --timeout for
// the last of them (RunRepairTrial, tools/bench/lossy_repair.h). Compare another QoS file
// with NEURODMC_QOS_FILE. stdout: one JSON object; stderr: one line per trial.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "idl/participant.h"
#include "tools/bench/lossy_repair.h"
#include "tools/process/process_support.h"

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-bench-repair: the time from the last write of a burst of many loops to the "
      "arrival of its last sample, through a link that drops a share of the data packets."};
  neurodmc::bench::RepairTrialOptions options;
  options.domain = 10 + static_cast<int>(getpid() % 200);
  int trials = 10;
  double timeout_s = 10.0;
  app.add_option("--loops", options.loops, "loops sampled together")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--rounds", options.rounds, "samples of each loop, written back to back")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--loss", options.loss, "share of the data packets the link drops")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_option("--trials", trials, "bursts, each with its own seed (1, 2, ...)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for the last sample of a burst")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--domain", options.domain, "the DDS domain (default: from the PID)")
      ->check(CLI::Range(0, neurodmc::dds::kMaxDomainId));
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  options.timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000.0));

  return neurodmc::process::RunProcess("neurodmc-bench-repair", [&] {
    nlohmann::json report = {{"benchmark", "repair"},    {"loops", options.loops},
                             {"rounds", options.rounds}, {"loss", options.loss},
                             {"timeout_s", timeout_s},   {"trials", nlohmann::json::array()}};
    std::vector<double> repaired;  // seconds, of the complete trials
    int incomplete = 0;
    for (int t = 1; t <= trials; ++t) {
      options.seed = static_cast<std::uint32_t>(t);
      const neurodmc::bench::RepairTrial trial = neurodmc::bench::RunRepairTrial(options);
      std::fprintf(stderr, "trial %d/%d: %d packets dropped, %d of %d samples after %.3f s\n", t,
                   trials, trial.dropped, trial.received, options.loops * options.rounds,
                   trial.seconds);
      report["trials"].push_back({{"dropped", trial.dropped},
                                  {"received", trial.received},
                                  {"complete", trial.complete},
                                  {"seconds", trial.seconds}});
      if (trial.complete) {
        repaired.push_back(trial.seconds);
      } else {
        ++incomplete;
      }
    }
    std::sort(repaired.begin(), repaired.end());
    report["incomplete"] = incomplete;
    if (!repaired.empty()) {
      report["complete_seconds_p50"] = repaired[repaired.size() / 2];
      report["complete_seconds_max"] = repaired.back();
    }
    std::cout << report.dump(2) << '\n';
    return 0;
  });
}
