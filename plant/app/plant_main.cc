// neurodmc-plant: a simulated plant on the DDS contract.
//
//   RunSchedule (d(k), r(k)) ──→ Writer<SetPoint>, Writer<Disturbance>
//   Plant::Advance(u, d) → y ──→ Writer<Measurement>
//   Reader<ControlAction> → the held u (zero-order hold)
//
// --lockstep: sample k+1 is computed only once the control answering sample k has come (a
// bounded wait; exit 3 on a timeout). Otherwise real time: one sample per
// sample_time / time-scale of wall clock; a control that misses its sample is counted as
// late and the plant goes on with the last one it has.
#include <chrono>
#include <cmath>
#include <fstream>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "idl/wire_vector.h"
#include "plant/app/plant_run_options.h"
#include "plant/app/run_schedule.h"
#include "plant/app/measurement_noise.h"
#include "tools/config/config_node.h"
#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"
#include "tools/metrics/cycle_accumulator.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"

namespace {

using Clock = std::chrono::steady_clock;
using neurodmc::process::kExitFailure;
using neurodmc::process::kExitOk;
using neurodmc::process::kExitTimeout;

struct Options : neurodmc::plant::PlantRunOptions {
  std::vector<double> measurement_noise;
  int substeps = 1;
  std::string summary;
  std::uint64_t noise_seed = 1;
  neurodmc::process::TransportOptions transport;
};

// The latest control received, and a wait for the one answering a given sample.
class ControlMailbox {
 public:
  // @p initial: the absolute MVs held until the first control comes.
  explicit ControlMailbox(Eigen::VectorXd initial) : u_(std::move(initial)) {}

  void Put(const neurodmc::ControlAction& action) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (static_cast<Eigen::Index>(action.u().size()) != u_.size()) {
        ++bad_;
        return;
      }
      const Eigen::Map<const Eigen::VectorXd> u = neurodmc::dds::FromWire(action.u());
      if (!u.allFinite()) {
        ++bad_;
        return;
      }
      if (latest_ && action.sequence_number() < *latest_) return;  // an older one, overtaken
      u_ = u;
      latest_ = action.sequence_number();
    }
    arrived_.notify_all();
  }

  // Waits until the control answering `sequence` (or a later one) is in. False on timeout.
  bool WaitFor(std::uint64_t sequence, std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return arrived_.wait_for(lock, timeout, [&] {
      return (latest_ && *latest_ >= sequence) || neurodmc::process::ShutdownSignal::requested();
    }) && latest_ && *latest_ >= sequence;
  }

  // The held (absolute) u, and whether it answers `sequence`.
  bool Current(std::uint64_t sequence, Eigen::VectorXd* u) {
    std::lock_guard<std::mutex> lock(mutex_);
    *u = u_;
    return latest_ && *latest_ >= sequence;
  }
  long bad() const { return bad_; }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  Eigen::VectorXd u_;
  std::optional<std::uint64_t> latest_;
  long bad_ = 0;
};

int Run(const Options& options) {
  const neurodmc::config::PlantScenario scenario = neurodmc::config::LoadPlantScenario(options.common.config);
  const neurodmc::config::PlantFile plant_file =
      options.plant_file.empty() ? scenario.plant : neurodmc::config::LoadPlantFile(options.plant_file);
  if (options.substeps > 1 && options.lockstep) {
    throw neurodmc::config::ConfigError("--substeps", "", "publishing between control samples needs real time, not --lockstep");
  }
  // --substeps N: the simulator advances, and publishes, N times per sample of the scenario
  // (a process that publishes faster than its controller's period).
  neurodmc::config::PlantFile simulated = plant_file;
  simulated.sample_time = plant_file.sample_time / options.substeps;
  auto plant = neurodmc::config::MakePlant(simulated);
  neurodmc::plant::RunSchedule schedule(
      scenario, neurodmc::plant::ParsePatternKind(options.pattern), options.pattern_csv);
  const int cycles = options.cycles > 0 ? options.cycles : scenario.training.cycles;
  const long substeps = options.substeps;
  const long total = (options.samples > 0 ? options.samples
                                          : static_cast<long>(cycles) * schedule.cycle_samples()) *
                     substeps;
  const double period_s = simulated.sample_time *
                          neurodmc::process::SecondsPerTimeUnit(plant_file.time_unit) /
                          options.time_scale;
  neurodmc::metrics::CycleAccumulator cycle_cost(plant->num_outputs(), plant->num_inputs(),
                                                    simulated.sample_time);
  std::vector<std::vector<double>> ise_per_cycle;
  const Eigen::VectorXd no_delta_u = Eigen::VectorXd::Zero(plant->num_inputs());

  neurodmc::dds::Participant participant(
      options.common.domain,
      neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-plant"));
  neurodmc::dds::TypedWriter<neurodmc::Measurement> measurement_writer(participant);
  neurodmc::dds::TypedWriter<neurodmc::Disturbance> disturbance_writer(participant);
  neurodmc::dds::TypedWriter<neurodmc::SetPoint> setpoint_writer(participant);
  // The wire carries absolute engineering values; the simulator works in deviations from
  // the plant file's steady state.
  const neurodmc::config::SteadyState steady = neurodmc::config::SteadyStateOf(plant_file);
  neurodmc::plant::MeasurementNoise noise(options.measurement_noise, plant->num_outputs(), options.noise_seed);
  ControlMailbox mailbox(steady.inputs);
  neurodmc::dds::ReaderOptions<neurodmc::ControlAction> on_control;
  const std::string loop_id = options.common.loop_id;
  on_control.on_sample = [&](const neurodmc::ControlAction& action, const auto&) {
    if (action.loop_id() == loop_id) mailbox.Put(action);
  };
  neurodmc::dds::TypedReader<neurodmc::ControlAction> control_reader(participant, std::move(on_control));

  // Samples written before discovery are lost: wait for the controller (and the monitor).
  spdlog::info("{} ({}): waiting for {} reader(s) and a controller on domain {}", plant_file.name,
               options.lockstep ? "lockstep" : "real time", options.wait_readers,
               options.common.domain);
  const auto discovery = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.discovery_timeout));
  if (!measurement_writer.WaitForMatch(discovery, options.wait_readers) ||
      !disturbance_writer.WaitForMatch(discovery, options.wait_readers) ||
      !control_reader.WaitForMatch(discovery, 1)) {
    spdlog::error("no controller found within {} s on domain {}", options.discovery_timeout,
                  options.common.domain);
    return kExitTimeout;
  }
  spdlog::info("running {} samples ({} cycles of {}), one every {:.3f} s of wall clock", total,
               cycles, schedule.cycle_samples(), options.lockstep ? 0.0 : period_s);

  neurodmc::Measurement measurement;
  neurodmc::Disturbance disturbance;
  neurodmc::SetPoint setpoint;
  measurement.loop_id(loop_id);
  disturbance.loop_id(loop_id);
  setpoint.loop_id(loop_id);
  Eigen::VectorXd u = steady.inputs;
  Eigen::VectorXd last_setpoint;
  long late = 0;
  const auto control_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.timeout));
  Clock::time_point next_tick = Clock::now();
  const double sample_time = plant->sample_time();

  for (long k = 0; k < total && !neurodmc::process::ShutdownSignal::requested(); ++k) {
    const long scheduled = k / substeps;  // the scenario's sample this publication falls in
    const int cycle = static_cast<int>(scheduled / schedule.cycle_samples());
    const neurodmc::plant::SignalSchedule& now = schedule.Cycle(cycle);
    const int row = static_cast<int>(scheduled % schedule.cycle_samples());
    const Eigen::VectorXd r = now.setpoint.row(row).transpose();
    const Eigen::VectorXd d = now.disturbance.row(row).transpose();
    const double t = k * sample_time;
    const auto sequence = static_cast<std::uint64_t>(k);

    if (last_setpoint.size() == 0 || r != last_setpoint) {
      setpoint.sample_time(t);
      neurodmc::dds::ToWire(steady.outputs + r, &setpoint.values());
      if (!setpoint_writer.Write(setpoint)) spdlog::error("set point write failed");
      // In lockstep the controller must hold the new set point before this sample's
      // measurement reaches it.
      if (options.lockstep && !setpoint_writer.WaitForAcknowledgments(control_timeout)) {
        spdlog::warn("set point at sample {} not acknowledged", k);
      }
      last_setpoint = r;
    }
    disturbance.sequence_number(sequence);
    disturbance.sample_time(t);
    neurodmc::dds::ToWire(steady.disturbances + d, &disturbance.values());
    measurement.sequence_number(sequence);
    measurement.sample_time(t);
    neurodmc::dds::ToWire(noise.Add(steady.outputs + plant->output()), &measurement.values());
    if (!disturbance_writer.Write(disturbance) || !measurement_writer.Write(measurement)) {
      spdlog::error("write failed at sample {}", k);
      return kExitFailure;
    }

    // Sample 0 is a handshake in both modes: discovery is not symmetric, and the first
    // samples can reach a controller whose readers have not matched yet. Real time starts
    // its clock once the controller has answered.
    if (options.lockstep || k == 0) {
      // A controller that restarts has missed this sample: offer it again every second.
      const Clock::time_point give_up = Clock::now() + control_timeout;
      bool answered = mailbox.WaitFor(sequence, std::min<std::chrono::nanoseconds>(
                                                    control_timeout, std::chrono::seconds(1)));
      while (!answered && Clock::now() < give_up && !neurodmc::process::ShutdownSignal::requested()) {
        spdlog::debug("sample {} not answered yet: publishing it again", k);
        if (!disturbance_writer.Write(disturbance) || !measurement_writer.Write(measurement)) {
          spdlog::error("write failed at sample {}", k);
          return kExitFailure;
        }
        answered = mailbox.WaitFor(sequence, std::min<std::chrono::nanoseconds>(
                                                 give_up - Clock::now(), std::chrono::seconds(1)));
      }
      if (!answered) {
        if (neurodmc::process::ShutdownSignal::requested()) break;
        spdlog::error("no control answered sample {} within {} s (is the controller running on "
                      "domain {} for loop '{}'?)", k, options.timeout, options.common.domain, loop_id);
        return kExitTimeout;
      }
      mailbox.Current(sequence, &u);
      next_tick = Clock::now();
    } else {
      next_tick += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
      neurodmc::process::ShutdownSignal::WaitFor(next_tick - Clock::now());
      // Hold the last control we have. Between samples (--substeps) a control is not due.
      if (!mailbox.Current(sequence, &u) && substeps == 1) ++late;
    }
    cycle_cost.Add(plant->output(), r, no_delta_u);  // the plant sees no ΔU_d
    if ((k + 1) % (schedule.cycle_samples() * substeps) == 0) {
      const Eigen::VectorXd ise = cycle_cost.Stats().ise;
      ise_per_cycle.emplace_back(ise.data(), ise.data() + ise.size());
      spdlog::info("cycle {}: ISE {:.6g} ({} late so far)", ise_per_cycle.size(), ise.sum(), late);
      cycle_cost.Reset();
    }
    const neurodmc::plant::AdvanceStatus status = plant->Advance(u - steady.inputs, d);
    if (status != neurodmc::plant::AdvanceStatus::kOk) {
      spdlog::error("the plant could not advance at sample {} (status {})", k, static_cast<int>(status));
      return kExitFailure;
    }
    if ((k + 1) % std::max(1L, total / 10) == 0) {
      spdlog::info("sample {}/{} ({} late)", k + 1, total, late);
    }
  }
  // A normal end lets the readers take the last samples; a stop request does not wait.
  if (!neurodmc::process::ShutdownSignal::requested() &&
      !measurement_writer.WaitForAcknowledgments(std::chrono::seconds(5))) {
    spdlog::warn("not every measurement was acknowledged before exit");
  }
  spdlog::info("done: {} late controls, {} malformed controls", late, mailbox.bad());
  if (!options.summary.empty()) {
    const nlohmann::json summary = {{"plant", plant_file.name},      {"publications", total},
                                    {"substeps", substeps},          {"late", late},
                                    {"malformed", mailbox.bad()},    {"ise_per_cycle", ise_per_cycle}};
    std::ofstream out(options.summary);
    out << summary.dump(2) << '\n';
    if (!out) spdlog::error("cannot write the summary to {}", options.summary);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"neurodmc-plant: simulates the scenario's plant and publishes its measurements and "
               "disturbances every sample; holds the last control received."};
  Options options;
  neurodmc::plant::AddPlantRunOptions(app, &options);
  app.add_option("--measurement-noise", options.measurement_noise,
                 "Gaussian noise on the published CVs: one standard deviation (CV units) for "
                 "all, or one per CV")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--noise-seed", options.noise_seed, "seed of the measurement noise")
      ->capture_default_str();
  app.add_option("--substeps", options.substeps,
                 "real time: advance and publish this many times per sample (a plant that "
                 "publishes faster than the controller's period; see neurodmc-controller --clocked)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--summary", options.summary,
                 "write a JSON summary at exit: ISE per cycle (deviation from the set point at every "
                 "publication), late and malformed controls");
  neurodmc::process::AddTransportOptions(app, &options.transport);
  CLI11_PARSE(app, argc, argv);
  return neurodmc::process::RunProcess("neurodmc-plant", [&] {
    neurodmc::process::SetUpLogging("plant", options.common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    return Run(options);
  });
}
