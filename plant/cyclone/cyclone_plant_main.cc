// neurodmc-cyclone-plant: the simulated plant of neurodmc-plant, on Eclipse Cyclone DDS
// instead of Fast DDS, for a loop that spans two DDS vendors.
//
//   SimulatedPlantSource: RunSchedule (d(k), r(k)), Plant::Advance(u, d) → y
//     → PlantRunner (set point on change, handshake, pacing, late, ISE per cycle)
//     → CyclonePlantPorts: Writer<neurodmc_SetPoint>, Writer<neurodmc_Disturbance>,
//                          Writer<neurodmc_Measurement>            (Cyclone, idlc types)
//   Reader<neurodmc_ControlAction> (waitset, this thread) → ControlHold → the held u
//
// Same simulator, schedule, runner and wire convention as neurodmc-plant: absolute
// engineering values on the wire, deviations from the plant file's steady state inside.
// One thread: the controls are taken from a waitset while the runner waits, so there is no
// listener to hand them over from. Every cycle's ISE (the in-process experiments'
// CycleAccumulator on the same y and r) is logged and, with --summary, written as JSON.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/duration.h"
#include "plant/app/plant_run_options.h"
#include "plant/app/plant_runner.h"
#include "plant/app/plant_setup.h"
#include "plant/app/run_clock.h"
#include "plant/app/simulated_plant_source.h"
#include "plant/cyclone/cyclone_entities.h"
#include "plant/cyclone/cyclone_plant_ports.h"
#include "tools/process/process_support.h"

namespace {

using neurodmc::process::kExitFailure;
using neurodmc::process::kExitOk;
using neurodmc::process::kExitTimeout;

struct Options : neurodmc::plant::PlantRunOptions {
  std::string summary;
  std::string security;  // a keystore enclave folder; empty: no DDS Security
};

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

int Run(const Options& options) {
  // Everything that can be wrong with the configuration fails here, before DDS.
  neurodmc::plant::PlantSetup setup = neurodmc::plant::LoadPlantSetup(options);
  neurodmc::plant::SimulatedPlantSource source(*setup.plant, *setup.schedule, setup.steady,
                                               setup.run);
  const std::string& loop_id = options.common.loop_id;

  neurodmc::plant::SteadyRunClock clock;
  const neurodmc::plant::RunTime started = clock.Now();
  // Before the participant: its threads (the control path) inherit the scheduling.
  neurodmc::process::EnterRealTime(options.real_time, "cyclone-plant");
  neurodmc::cyclone::Participant participant(options.common.domain, options.security);
  neurodmc::cyclone::CyclonePlantPorts ports(participant, loop_id, setup.plant->num_outputs(),
                                             setup.plant->num_disturbances(), setup.steady.inputs);

  // Samples written before discovery are lost: wait for the controller (and the monitor).
  spdlog::info("{} on Cyclone DDS ({}{}): waiting for {} reader(s) and a controller on domain {}",
               setup.plant_file.name, options.lockstep ? "lockstep" : "real time",
               options.security.empty() ? "" : ", secured by " + options.security,
               options.wait_readers, options.common.domain);
  if (!ports.WaitForPeers(started + neurodmc::FromSeconds(options.discovery_timeout),
                          options.wait_readers)) {
    spdlog::error("no controller found within {} s on domain {} (matched: {})",
                  options.discovery_timeout, options.common.domain, ports.DescribeMatches());
    return kExitTimeout;
  }
  const double discovery_s = std::chrono::duration<double>(clock.Now() - started).count();
  spdlog::info(
      "controller discovered in {:.3f} s; running {} samples ({} cycles of {}), one every "
      "{:.3f} s of wall clock",
      discovery_s, source.shape().samples, setup.cycles, setup.schedule->cycle_samples(),
      options.lockstep ? 0.0 : setup.run.tick_seconds);

  neurodmc::plant::PlantRunnerOptions run_options;
  run_options.lockstep = options.lockstep;
  run_options.timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.timeout));
  run_options.reoffer_every = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.reoffer));
  run_options.timeout_hint = fmt::format(" (is the controller running on domain {} for loop '{}'?)",
                                         options.common.domain, loop_id);
  run_options.readback = !options.no_readback;
  const neurodmc::plant::ControlFaultSpec fault_spec =
      neurodmc::plant::FaultSpecOf(options, setup.plant->num_inputs());
  neurodmc::plant::ControlFaults faults(fault_spec, setup.plant->num_inputs());
  if (fault_spec.any()) run_options.faults = &faults;
  neurodmc::plant::PlantRunner runner(source, ports, clock, run_options);
  const neurodmc::plant::PlantRunResult& result = runner.Run();
  const bool stopped = result.status == neurodmc::plant::PlantRunStatus::kStopped;
  if (result.status != neurodmc::plant::PlantRunStatus::kDone && !stopped) {
    return neurodmc::plant::ExitCodeOf(result.status);
  }
  // A normal end lets the readers take the last samples and the end of the run; a stop
  // request waits less.
  if (!ports.WaitSamplesAcknowledged(std::chrono::seconds(stopped ? 1 : 5))) {
    spdlog::warn("not every measurement was acknowledged before exit");
  }
  spdlog::info("done: {} samples, {} late controls, {} malformed controls", result.applied,
               result.late, ports.hold().malformed());
  if (!options.summary.empty()) {
    nlohmann::json ise_per_cycle = nlohmann::json::array();
    for (const Eigen::VectorXd& ise : result.ise_per_cycle) ise_per_cycle.push_back(ToJson(ise));
    // y and r of the last sample the controller saw, in engineering units.
    const neurodmc::plant::PlantSample& last = runner.sample();
    const nlohmann::json summary = {{"plant", setup.plant_file.name},
                                    {"dds", "cyclone"},
                                    {"secured", !options.security.empty()},
                                    {"samples", result.applied},
                                    {"cycle_samples", setup.schedule->cycle_samples()},
                                    {"ise_per_cycle", ise_per_cycle},
                                    {"late", result.late},
                                    {"malformed_controls", ports.hold().malformed()},
                                    {"discovery_seconds", discovery_s},
                                    {"final_output", ToJson(last.measurement)},
                                    {"final_setpoint", ToJson(last.setpoint)},
                                    {"final_control", ToJson(ports.hold().u())}};
    std::ofstream out(options.summary);
    out << summary.dump(2) << '\n';
    if (!out) {
      spdlog::error("cannot write the summary to {}", options.summary);
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-cyclone-plant: neurodmc-plant's simulation on Eclipse Cyclone DDS. It "
      "publishes the scenario's measurements and disturbances (absolute engineering "
      "values) to a neurodmc-controller on Fast DDS, and holds the last control received. "
      "Cyclone's own settings come from CYCLONEDDS_URI."};
  Options options;
  neurodmc::plant::AddPlantRunOptions(app, &options);
  app.add_option(
      "--summary", options.summary,
      "write the run's figures (ISE per cycle, final CVs, discovery time) to this JSON file");
  app.add_option("--security", options.security,
                 "DDS Security (authentication, access control, encryption) from this "
                 "neurodmc-keystore enclave folder; only secured peers of the same CA see the "
                 "plant")
      ->envname("NEURODMC_SECURITY");
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  return neurodmc::process::RunProcess("neurodmc-cyclone-plant", [&] {
    neurodmc::process::SetUpLogging("cyclone-plant", options.common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    return Run(options);
  });
}
