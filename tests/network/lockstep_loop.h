#pragma once

// One lockstep run of the Wood-Berry loop made of separate processes (monitor, controller,
// plant), each placed where the test says (a namespace, or here) and with the transport
// arguments it says, and the in-process reference to compare it with.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tests/integration/process_test_support.h"

namespace neurodmc::testing {

// Where each process runs: an argv prefix (e.g. `ip netns exec NAME`; empty: here), the
// arguments every process gets on top of the loop's (e.g. --udp, --discovery-server), and
// those of one process alone (e.g. its --security identity).
struct LoopPlacement {
  std::vector<std::string> plant;
  std::vector<std::string> controller;
  std::vector<std::string> monitor;
  std::vector<std::string> transport;
  std::vector<std::string> plant_args;
  std::vector<std::string> controller_args;
  std::vector<std::string> monitor_args;
};

// What a run left: the exit codes, the monitor's summary, and every log for messages.
struct LoopResult {
  std::optional<int> plant_exit;  // nothing: it did not end within the bound
  std::optional<int> monitor_exit;
  int controller_exit = -1;       // after SIGTERM: it saves its weights, then exits 0
  bool controller_heard = false;  // the monitor heard the controller before the plant started
  nlohmann::json summary;         // the monitor's plots/summary.json
  std::string logs;
};

// The command of one process: its placement prefix, then the binary and its arguments.
inline std::vector<std::string> Placed(std::vector<std::string> prefix,
                                       const std::vector<std::string>& command) {
  prefix.insert(prefix.end(), command.begin(), command.end());
  return prefix;
}

// Runs `cycles` cycles in lockstep: the monitor and the controller first, the plant once the
// monitor hears the controller (no sample lost to discovery), then waits, bounded, for the
// plant and the monitor to end by themselves. Every process is ended by PID on return.
// @p check_started runs on each started process (e.g. that it runs in its namespace).
inline LoopResult RunLockstepLoop(
    const std::string& folder, int domain, const std::string& loop_id, int cycles,
    const LoopPlacement& where, std::chrono::seconds discovery_timeout = std::chrono::seconds(30),
    const std::function<void(const std::string& name, process::ChildProcess&)>& check_started =
        {}) {
  using namespace std::chrono_literals;
  const LoopCommand command(domain, loop_id);
  const int cycle_samples = 300;  // wood_berry.yaml: 15 h cycles of 3 min
  const std::string ready = folder + "/monitor.ready";
  auto with_transport = [&](std::vector<std::string> args, const std::vector<std::string>& own) {
    args.insert(args.end(), where.transport.begin(), where.transport.end());
    args.insert(args.end(), own.begin(), own.end());
    return args;
  };
  LoopResult result;
  auto logs = [&] {
    return "--- monitor\n" + ReadFile(folder + "/monitor.log") + "--- controller\n" +
           ReadFile(folder + "/controller.log") + "--- plant\n" + ReadFile(folder + "/plant.log");
  };
  process::ChildProcess monitor(
      Placed(where.monitor,
             command("neurodmc-monitor",
                     with_transport(
                         {"--db", folder + "/log.sqlite", "--out", folder + "/plots", "--samples",
                          std::to_string(cycles * cycle_samples), "--cycle-samples",
                          std::to_string(cycle_samples), "--ready-file", ready, "--view", "none"},
                         where.monitor_args))),
      folder + "/monitor.log");
  process::ChildProcess controller(
      Placed(where.controller, command("neurodmc-controller",
                                       with_transport({"--checkpoint", folder + "/weights.txt"},
                                                      where.controller_args))),
      folder + "/controller.log");
  if (check_started) {
    check_started("neurodmc-monitor", monitor);
    check_started("neurodmc-controller", controller);
  }
  result.controller_heard =
      WaitUntil(
          [&] {
            return std::filesystem::exists(ready) || monitor.Finished() || controller.Finished();
          },
          discovery_timeout) &&
      std::filesystem::exists(ready);
  if (!result.controller_heard) {
    result.logs = logs();
    return result;
  }
  process::ChildProcess plant(
      Placed(where.plant, command("neurodmc-plant",
                                  with_transport({"--lockstep", "--cycles", std::to_string(cycles),
                                                  "--wait-readers", "2"},
                                                 where.plant_args))),
      folder + "/plant.log");
  if (check_started) check_started("neurodmc-plant", plant);
  result.plant_exit = plant.Wait(120s);
  if (result.plant_exit) result.monitor_exit = monitor.Wait(30s);
  const std::string stuck = result.plant_exit ? std::string() : DescribeStuckProcess(plant.pid());
  plant.Stop();
  monitor.Stop();
  result.controller_exit = controller.Stop();
  result.summary = ReadJson(folder + "/plots/summary.json");
  result.logs = logs() + stuck;
  return result;
}

// The loop ran to its end and equals the in-process reference to the wire's round-off
// (kWireRoundOff: the ISE of every cycle and CV, and every learned weight; a lost, repeated
// or reordered sample changes the ISE in the third digit or earlier), no sample was lost or
// rejected, and the ISE fell.
inline void ExpectEqualsInProcess(const LoopResult& run, const std::string& folder, int cycles) {
  ASSERT_TRUE(run.controller_heard) << "the monitor never heard the controller\n" << run.logs;
  ASSERT_EQ(run.plant_exit, 0) << run.logs;
  ASSERT_EQ(run.monitor_exit, 0) << run.logs;
  ASSERT_EQ(run.controller_exit, 0) << run.logs;
  const nlohmann::json reference = InProcessTraining(folder + "/in_process", cycles);
  const nlohmann::json& ise = run.summary["ise_per_cycle"];
  ASSERT_EQ(ise.size(), static_cast<std::size_t>(cycles)) << run.summary << "\n" << run.logs;
  ASSERT_EQ(IsePerCycle(reference).size(), static_cast<std::size_t>(cycles) * 2) << reference;
  EXPECT_LE(MaxRelativeDifference(IsePerCycle(run.summary), IsePerCycle(reference)), kWireRoundOff)
      << run.summary << "\n"
      << reference;
  EXPECT_EQ(run.summary["samples"].get<long>(), cycles * 300L);
  EXPECT_EQ(run.summary["rejected"].get<long>(), 0);
  const std::vector<double> weights = NumbersAfterHeader(folder + "/weights.txt");
  EXPECT_GT(weights.size(), 10u);
  EXPECT_LE(MaxRelativeDifference(
                weights, NumbersAfterHeader(folder + "/in_process/wb_train/final_weights.txt")),
            kWireRoundOff);
  EXPECT_LT(CycleTotal(ise[cycles - 1]), CycleTotal(ise[0]))
      << "learning did not lower the ISE: " << ise;
}

}  // namespace neurodmc::testing
