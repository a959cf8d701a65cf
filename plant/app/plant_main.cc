// neurodmc-plant: a simulated plant on the DDS contract.
//
//   SimulatedPlantSource: RunSchedule (d(k), r(k)), Plant::Advance(u, d) → y
//     → PlantRunner (set point on change, handshake, pacing, late, ISE per cycle)
//     → FastDdsPlantPorts: Writer<SetPoint>, Writer<Disturbance>, Writer<Measurement>
//   Reader<ControlAction> → ControlMailbox → the held u (zero-order hold) → Plant::Advance
//
// --lockstep: sample k+1 is computed only once the control answering sample k has come (a
// bounded wait; exit 3 on a timeout). Otherwise real time: one sample per
// sample_time / time-scale of wall clock; a control that misses its sample is counted as
// late and the plant goes on with the last one it has.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/duration.h"
#include "idl/participant.h"
#include "plant/app/fast_dds_plant_ports.h"
#include "plant/app/measurement_noise.h"
#include "plant/app/plant_run_options.h"
#include "plant/app/plant_runner.h"
#include "plant/app/plant_setup.h"
#include "plant/app/run_clock.h"
#include "plant/app/simulated_plant_source.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"

namespace {

using neurodmc::process::kExitOk;
using neurodmc::process::kExitTimeout;

struct Options : neurodmc::plant::PlantRunOptions {
  std::vector<double> measurement_noise;
  int substeps = 1;
  std::string summary;
  std::uint64_t noise_seed = 1;
  std::vector<std::string> bad_readings;
  neurodmc::process::TransportOptions transport;
};

std::vector<std::vector<double>> ToVectors(const std::vector<Eigen::VectorXd>& rows) {
  std::vector<std::vector<double>> out;
  for (const Eigen::VectorXd& row : rows) out.emplace_back(row.data(), row.data() + row.size());
  return out;
}

int Run(const Options& options) {
  neurodmc::plant::PlantSetup setup = neurodmc::plant::LoadPlantSetup(options, options.substeps);
  neurodmc::plant::MeasurementNoise noise(options.measurement_noise, setup.plant->num_outputs(),
                                          options.noise_seed);
  std::vector<std::string> cv_names;
  for (const auto& cv : setup.plant_file.outputs) cv_names.push_back(cv.name);
  const neurodmc::plant::SensorFaults sensor_faults(options.bad_readings, cv_names);
  neurodmc::plant::SimulatedPlantSource source(*setup.plant, *setup.schedule, setup.steady,
                                               setup.run, &noise, &sensor_faults);
  const long total = source.shape().samples;

  // Before the participant: its threads (the control path) inherit the scheduling.
  neurodmc::process::EnterRealTime(options.real_time, "plant");
  neurodmc::dds::Participant participant(
      options.common.domain,
      neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-plant"));
  neurodmc::plant::FastDdsPlantPorts ports(participant, options.common.loop_id,
                                           setup.steady.inputs);
  participant.Enable();  // every endpoint exists: discovery may start

  // Samples written before discovery are lost: wait for the controller (and the monitor).
  spdlog::info("{} ({}): waiting for {} reader(s) and a controller on domain {}",
               setup.plant_file.name, options.lockstep ? "lockstep" : "real time",
               options.wait_readers, options.common.domain);
  neurodmc::plant::SteadyRunClock clock;
  if (!ports.WaitForPeers(clock.Now() + neurodmc::FromSeconds(options.discovery_timeout),
                          options.wait_readers)) {
    spdlog::error("no controller found within {} s on domain {}", options.discovery_timeout,
                  options.common.domain);
    return kExitTimeout;
  }
  const int readers =
      ports.writers().SettleReaders(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::duration<double>(options.settle)),
                                    clock.Now() + neurodmc::FromSeconds(options.discovery_timeout));
  spdlog::info("{} reader(s) of the measurements", readers);
  spdlog::info("running {} samples ({} cycles of {}), one every {:.3f} s of wall clock", total,
               setup.cycles, setup.schedule->cycle_samples(),
               options.lockstep ? 0.0 : setup.run.tick_seconds);

  neurodmc::plant::PlantRunnerOptions run_options;
  run_options.lockstep = options.lockstep;
  run_options.timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.timeout));
  run_options.reoffer_every = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.reoffer));
  run_options.timeout_hint = fmt::format(" (is the controller running on domain {} for loop '{}'?)",
                                         options.common.domain, options.common.loop_id);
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
  if (!ports.writers().WaitSamplesAcknowledged(std::chrono::seconds(stopped ? 1 : 5))) {
    spdlog::warn("not every measurement was acknowledged before exit");
  }
  const long malformed = ports.mailbox().malformed();
  spdlog::info("done: {} samples, {} late controls, {} malformed controls, {} slips",
               result.applied, result.late, malformed, result.slips);
  if (fault_spec.any()) {
    spdlog::info("faults on purpose: {} controls held, {} clipped", faults.held(),
                 faults.clipped());
  }
  if (!options.summary.empty()) {
    const nlohmann::json summary = {{"plant", setup.plant_file.name},
                                    {"publications", total},
                                    {"substeps", options.substeps},
                                    {"late", result.late},
                                    {"malformed", malformed},
                                    {"ise_per_cycle", ToVectors(result.ise_per_cycle)},
                                    {"held_on_purpose", faults.held()},
                                    {"clipped_on_purpose", faults.clipped()},
                                    {"slips", result.slips}};
    std::ofstream out(options.summary);
    out << summary.dump(2) << '\n';
    if (!out) spdlog::error("cannot write the summary to {}", options.summary);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-plant: simulates the scenario's plant and publishes its measurements and "
      "disturbances every sample; holds the last control received."};
  Options options;
  neurodmc::plant::AddPlantRunOptions(app, &options);
  app.add_option("--measurement-noise", options.measurement_noise,
                 "Gaussian noise on the published CVs: one standard deviation (CV units) for "
                 "all, or one per CV")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--noise-seed", options.noise_seed, "seed of the measurement noise")
      ->capture_default_str();
  app.add_option("--bad-reading", options.bad_readings,
                 "a fault on purpose: CV:FROM:TO makes the published CV (by name or 1-based "
                 "index) read NaN over samples [FROM, TO), as a broken transmitter's would; "
                 "repeatable");
  app.add_option(
         "--substeps", options.substeps,
         "real time: advance and publish this many times per sample (a plant that "
         "publishes faster than the controller's period; see neurodmc-controller --clocked)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option(
      "--summary", options.summary,
      "write a JSON summary at exit: ISE per cycle (deviation from the set point at every "
      "publication), late and malformed controls");
  neurodmc::process::AddTransportOptions(app, &options.transport);
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  return neurodmc::process::RunProcess("neurodmc-plant", [&] {
    neurodmc::process::SetUpLogging("plant", options.common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    return Run(options);
  });
}
