// neurodmc-launch SCENARIO: the whole closed loop in one command.
//
//   neurodmc-monitor ──┐ (started first, so it records from sample 0; its live view is yours)
//   neurodmc-controller├─ one fresh DDS domain, one loop id
//   neurodmc-plant ────┘ (waits for the controller and the monitor, then runs the pattern)
//
//   LaunchOptions + Scenario → MakeLaunchPlan → LaunchSupervisor::Run → exit code
//
// When the plant is done the monitor exports its log and plots, the controller saves its
// weights, and every process is ended by PID — also on Ctrl-C.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <utility>

#include "tools/config/scenario.h"
#include "tools/keystore/throwaway_keystore.h"
#include "tools/launch/launch_plan.h"
#include "tools/launch/launch_supervisor.h"
#include "tools/process/process_support.h"

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-launch: starts the monitor, the controller and the plant of a scenario "
      "on a fresh DDS domain, shows the run, and stops them cleanly by PID."};
  neurodmc::launch::LaunchOptions options;
  // One scenario, given either way (the other processes take --config): neither option is
  // required on its own, so --help marks neither; a run without one is refused below.
  CLI::Option* positional =
      app.add_option("scenario", options.scenario, "the scenario YAML (required; or --config)")
          ->check(CLI::ExistingFile);
  app.add_option("--config", options.scenario, "the scenario YAML, as the other processes take it")
      ->check(CLI::ExistingFile)
      ->excludes(positional);
  app.add_option("--domain", options.domain, "DDS domain id (default: from the PID)")
      ->check(CLI::Range(0, 232));
  app.add_option("--loop-id", options.loop_id, "loop id")->capture_default_str();
  app.add_flag("--lockstep", options.lockstep, "deterministic: the plant waits for each control");
  app.add_option("--time-scale", options.time_scale, "real time: simulated seconds per second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--cycles", options.cycles, "cycles of the pattern (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--pattern", options.pattern, "training, generalization or random")
      ->capture_default_str();
  app.add_option("--kind", options.kind, "neural, dmc or ffdmc")->capture_default_str();
  app.add_option("--weights", options.weights, "start the network from this weight file")
      ->check(CLI::ExistingFile);
  app.add_option("--dmc-alone-summary", options.dmc_alone_summary,
                 "a DMC-alone run's plots/summary.json (a launch with --kind dmc, the same "
                 "scenario and pattern): the reference line of the monitor's ISE plot")
      ->check(CLI::ExistingFile);
  app.add_option("--http", options.http,
                 "the monitor serves the operator's web page on [ADDR:]PORT (e.g. 8080; it "
                 "prints the URL and the operator token; OUT/http.json has both)");
  app.add_option("--out", options.out, "folder for the log, plots and weights")
      ->capture_default_str();
  app.add_option("--timeout", options.timeout,
                 "seconds the whole run may take (default: from its length)");
  app.add_option("--hold-controls", options.hold_controls,
                 "the plant keeps the previous control on this share of the samples (a fault on "
                 "purpose, seeded; see neurodmc-plant --help)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--bad-reading", options.bad_readings,
                 "the plant's CV reads NaN over samples [FROM, TO) (CV:FROM:TO; a fault on "
                 "purpose, see neurodmc-plant --help); repeatable");
  app.add_flag("--no-readback", options.no_readback,
               "the plant sends no applied MVs (for a comparison)");
  app.add_flag("--realtime", options.realtime,
               "the plant and the controller run with real-time scheduling (SCHED_FIFO, memory "
               "locked; a warning and normal scheduling where the system refuses)");
  app.add_flag("--secure", options.secure,
               "run the loop under DDS Security: a throwaway keystore in OUT/keystore with one "
               "identity per process (authenticated, access-controlled, encrypted)");
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  if (options.scenario.empty()) {
    std::cerr << "neurodmc-launch: a scenario is required: neurodmc-launch SCENARIO.yaml (or "
                 "--config SCENARIO.yaml); see --help\n";
    return static_cast<int>(neurodmc::process::kExitBadConfig);
  }
  return neurodmc::process::RunProcess("neurodmc-launch", [&] {
    neurodmc::process::ShutdownSignal::Install();
    // Check the scenario before starting anything.
    const neurodmc::config::Scenario scenario = neurodmc::config::LoadScenario(options.scenario);
    const std::string binaries = std::filesystem::read_symlink("/proc/self/exe").parent_path();
    neurodmc::launch::LaunchPlan plan =
        neurodmc::launch::MakeLaunchPlan(options, scenario, binaries, getpid());
    // Each launch is a run of its own: the controller resumes from a checkpoint that exists,
    // and a previous launch's (its weights and the DMC's memory of another plant run) is
    // kept aside, not resumed (--weights starts from given weights).
    if (std::filesystem::exists(plan.weights)) {
      const std::string previous = plan.weights + ".previous";
      std::filesystem::rename(plan.weights, previous);
      std::cout << "the previous launch's checkpoint is now " << previous << "\n";
    }
    if (!plan.keystore.empty()) {
      neurodmc::keystore::MakeFreshKeystore(
          plan.keystore,
          {{"plant", "plant"}, {"controller", "controller"}, {"monitor", plan.monitor_role}});
      std::cout << "DDS Security: a throwaway keystore in " << plan.keystore
                << " (one identity per process)\n";
    }
    neurodmc::launch::LaunchSupervisor supervisor(
        std::move(plan), neurodmc::process::ShutdownSignal::WaitFor, std::cout, std::cerr);
    return supervisor.Run();
  });
}
