// neurodmc-cyclone-plant: the simulated plant of neurodmc-plant, on Eclipse Cyclone DDS
// instead of Fast DDS, for a loop that spans two DDS vendors.
//
//   RunSchedule (d(k), r(k)) ──→ Writer<neurodmc_SetPoint>, Writer<neurodmc_Disturbance>
//   Plant::Advance(u, d) → y ──→ Writer<neurodmc_Measurement>      (Cyclone, idlc types)
//   Reader<neurodmc_ControlAction> (waitset, this thread) → the held u (zero-order hold)
//
// Same simulator, schedule and wire convention as plant/app/plant_main.cc: absolute
// engineering values on the wire, deviations from the plant file's steady state inside.
// One thread: the controls are taken from a waitset between samples, so there is no
// listener to hand them over from. Every cycle's ISE (the in-process experiments'
// CycleAccumulator on the same y and r) is logged and, with --summary, written as JSON.
#include <chrono>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "plant/app/plant_run_options.h"
#include "plant/app/run_schedule.h"
#include "plant/cyclone/cyclone_entities.h"
#include "plant/cyclone/cyclone_wire.h"
#include "tools/config/plant_file.h"
#include "tools/config/plant_scenario.h"
#include "tools/metrics/cycle_accumulator.h"
#include "tools/process/process_support.h"

namespace {

using Clock = std::chrono::steady_clock;
using neurodmc::process::kExitFailure;
using neurodmc::process::kExitOk;
using neurodmc::process::kExitTimeout;
using neurodmc::process::ShutdownSignal;

// How often a wait looks at the stop flag: a signal cannot wake a Cyclone waitset.
constexpr std::chrono::milliseconds kStopPoll{100};

struct Options : neurodmc::plant::PlantRunOptions {
  std::string summary;
};

std::chrono::nanoseconds Seconds(double seconds) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(seconds));
}

// The latest control of our loop: the (absolute) u held until the next one.
class HeldControl {
 public:
  HeldControl(neurodmc::cyclone::Reader<neurodmc_ControlAction>& reader, std::string loop_id,
              Eigen::VectorXd initial)
      : reader_(reader), loop_id_(std::move(loop_id)), u_(std::move(initial)) {}

  // Takes every control waiting, keeping the newest valid one of our loop.
  void Drain() {
    reader_.Take([&](const neurodmc_ControlAction& action) {
      if (loop_id_ != action.loop_id) return;
      const Eigen::Map<const Eigen::VectorXd> u = neurodmc::cyclone::ViewSequence(action.u);
      if (u.size() != u_.size() || !u.allFinite()) {
        ++bad_;
        return;
      }
      if (latest_ && action.sequence_number < *latest_) return;  // an older one, overtaken
      u_ = u;
      latest_ = action.sequence_number;
    });
  }

  // Waits until the control answering `sequence` (or a later one) is in, or `until`.
  bool WaitFor(std::uint64_t sequence, Clock::time_point until) {
    for (;;) {
      Drain();
      if (Answers(sequence)) return true;
      const auto left = until - Clock::now();
      if (left <= Clock::duration::zero() || ShutdownSignal::requested()) return false;
      reader_.WaitForData(std::min<std::chrono::nanoseconds>(left, kStopPoll));
    }
  }

  bool Answers(std::uint64_t sequence) const { return latest_ && *latest_ >= sequence; }
  const Eigen::VectorXd& u() const { return u_; }
  long bad() const { return bad_; }

 private:
  neurodmc::cyclone::Reader<neurodmc_ControlAction>& reader_;
  std::string loop_id_;
  Eigen::VectorXd u_;
  std::optional<std::uint64_t> latest_;
  long bad_ = 0;
};

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

int Run(const Options& options) {
  // Everything that can be wrong with the configuration fails here, before DDS.
  const neurodmc::config::PlantScenario scenario = neurodmc::config::LoadPlantScenario(options.common.config);
  const neurodmc::config::PlantFile plant_file =
      options.plant_file.empty() ? scenario.plant
                                 : neurodmc::config::LoadPlantFile(options.plant_file);
  auto plant = neurodmc::config::MakePlant(plant_file);
  neurodmc::plant::RunSchedule schedule(
      scenario, neurodmc::plant::ParsePatternKind(options.pattern), options.pattern_csv);
  const int cycles = options.cycles > 0 ? options.cycles : scenario.training.cycles;
  const long total =
      options.samples > 0 ? options.samples : static_cast<long>(cycles) * schedule.cycle_samples();
  const double period_s = plant_file.sample_time *
                          neurodmc::process::SecondsPerTimeUnit(plant_file.time_unit) /
                          options.time_scale;
  // The wire carries absolute engineering values; the simulator works in deviations from
  // the plant file's steady state.
  const neurodmc::config::SteadyState steady = neurodmc::config::SteadyStateOf(plant_file);
  const std::string& loop_id = options.common.loop_id;

  const Clock::time_point started = Clock::now();
  neurodmc::cyclone::Participant participant(options.common.domain);
  neurodmc::cyclone::Writer<neurodmc_Measurement> measurement_writer(participant);
  neurodmc::cyclone::Writer<neurodmc_Disturbance> disturbance_writer(participant);
  neurodmc::cyclone::Writer<neurodmc_SetPoint> setpoint_writer(participant);
  neurodmc::cyclone::Reader<neurodmc_ControlAction> control_reader(participant);
  HeldControl control(control_reader, loop_id, steady.inputs);

  // Samples written before discovery are lost: wait for the controller (and the monitor).
  spdlog::info("{} on Cyclone DDS ({}): waiting for {} reader(s) and a controller on domain {}",
               plant_file.name, options.lockstep ? "lockstep" : "real time", options.wait_readers,
               options.common.domain);
  const Clock::time_point give_up_discovery = started + Seconds(options.discovery_timeout);
  auto left = [&] { return give_up_discovery - Clock::now(); };
  if (!measurement_writer.WaitForMatch(left(), options.wait_readers) ||
      !disturbance_writer.WaitForMatch(left(), options.wait_readers) ||
      !control_reader.WaitForMatch(left(), 1)) {
    spdlog::error(
        "no controller found within {} s on domain {} (matched: measurement {}, "
        "disturbance {}, control {})",
        options.discovery_timeout, options.common.domain, measurement_writer.matched_readers(),
        disturbance_writer.matched_readers(), control_reader.matched_writers());
    return kExitTimeout;
  }
  const double discovery_s = std::chrono::duration<double>(Clock::now() - started).count();
  spdlog::info(
      "controller discovered in {:.3f} s; running {} samples ({} cycles of {}), one every "
      "{:.3f} s of wall clock",
      discovery_s, total, cycles, schedule.cycle_samples(), options.lockstep ? 0.0 : period_s);

  neurodmc_Measurement measurement{};
  neurodmc_Disturbance disturbance{};
  neurodmc_SetPoint setpoint{};
  neurodmc::cyclone::CopyBoundedString(loop_id, measurement.loop_id);
  neurodmc::cyclone::CopyBoundedString(loop_id, disturbance.loop_id);
  neurodmc::cyclone::CopyBoundedString(loop_id, setpoint.loop_id);
  // The buffers the samples lend their sequences from; sized once, so the lent pointers stay.
  Eigen::VectorXd y_wire(plant->num_outputs()), d_wire(plant->num_disturbances()),
      r_wire(plant->num_outputs());
  measurement.values = neurodmc::cyclone::LendSequence(y_wire);
  disturbance.values = neurodmc::cyclone::LendSequence(d_wire);
  setpoint.values = neurodmc::cyclone::LendSequence(r_wire);

  neurodmc::metrics::CycleAccumulator cycle_cost(plant->num_outputs(), plant->num_inputs(),
                                                    plant->sample_time());
  const Eigen::VectorXd no_move =
      Eigen::VectorXd::Zero(plant->num_inputs());  // ΔU_d: not seen here
  nlohmann::json ise_per_cycle = nlohmann::json::array();
  Eigen::VectorXd last_setpoint, r, y;
  long late = 0;
  long done = 0;
  const auto control_timeout = Seconds(options.timeout);
  Clock::time_point next_tick = Clock::now();
  const double sample_time = plant->sample_time();

  for (long k = 0; k < total && !ShutdownSignal::requested(); ++k) {
    const int cycle = static_cast<int>(k / schedule.cycle_samples());
    const neurodmc::plant::SignalSchedule& now = schedule.Cycle(cycle);
    const int row = static_cast<int>(k % schedule.cycle_samples());
    r = now.setpoint.row(row).transpose();
    const Eigen::VectorXd d = now.disturbance.row(row).transpose();
    y = plant->output();
    const double t = k * sample_time;
    const auto sequence = static_cast<std::uint64_t>(k);

    if (last_setpoint.size() == 0 || r != last_setpoint) {
      setpoint.sample_time = t;
      r_wire = steady.outputs + r;
      if (!setpoint_writer.Write(setpoint))
        spdlog::error("set point write failed: {}", setpoint_writer.error());
      // In lockstep the controller must hold the new set point before this sample's
      // measurement reaches it.
      if (options.lockstep && !setpoint_writer.WaitForAcknowledgments(control_timeout)) {
        spdlog::warn("set point at sample {} not acknowledged", k);
      }
      last_setpoint = r;
    }
    disturbance.sequence_number = sequence;
    disturbance.sample_time = t;
    d_wire = steady.disturbances + d;
    measurement.sequence_number = sequence;
    measurement.sample_time = t;
    y_wire = steady.outputs + y;
    auto publish = [&] {
      if (disturbance_writer.Write(disturbance) && measurement_writer.Write(measurement))
        return true;
      spdlog::error("write failed at sample {}: {}{}", k, disturbance_writer.error(),
                    measurement_writer.error());
      return false;
    };
    if (!publish()) return kExitFailure;

    // Sample 0 is a handshake in both modes (discovery is not symmetric: the first samples
    // can reach a controller whose readers have not matched ours yet); real time starts its
    // clock once the controller has answered.
    if (options.lockstep || k == 0) {
      // A controller that restarts has missed this sample: offer it again every second.
      const Clock::time_point give_up = Clock::now() + control_timeout;
      bool answered =
          control.WaitFor(sequence, std::min(give_up, Clock::now() + std::chrono::seconds(1)));
      while (!answered && Clock::now() < give_up && !ShutdownSignal::requested()) {
        spdlog::debug("sample {} not answered yet: publishing it again", k);
        if (!publish()) return kExitFailure;
        answered =
            control.WaitFor(sequence, std::min(give_up, Clock::now() + std::chrono::seconds(1)));
      }
      if (!answered) {
        if (ShutdownSignal::requested()) break;
        spdlog::error(
            "no control answered sample {} within {} s (is the controller running on "
            "domain {} for loop '{}'?)",
            k, options.timeout, options.common.domain, loop_id);
        return kExitTimeout;
      }
      next_tick = Clock::now();
    } else {
      next_tick +=
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
      // Take the controls as they come until the tick; then hold the newest one there is.
      while (Clock::now() < next_tick && !ShutdownSignal::requested()) {
        control_reader.WaitForData(
            std::min<std::chrono::nanoseconds>(next_tick - Clock::now(), kStopPoll));
        control.Drain();
      }
      if (!control.Answers(sequence)) ++late;
    }
    const neurodmc::plant::AdvanceStatus status = plant->Advance(control.u() - steady.inputs, d);
    if (status != neurodmc::plant::AdvanceStatus::kOk) {
      spdlog::error("the plant could not advance at sample {} (status {})", k,
                    static_cast<int>(status));
      return kExitFailure;
    }
    ++done;
    cycle_cost.Add(y, r, no_move);
    if (cycle_cost.samples() == schedule.cycle_samples()) {
      const Eigen::VectorXd ise = cycle_cost.Stats().ise;
      ise_per_cycle.push_back(ToJson(ise));
      spdlog::info("cycle {}: ISE {:.6g} (per CV: {})", cycle + 1, ise.sum(),
                   fmt::join(ise.data(), ise.data() + ise.size(), ", "));
      cycle_cost.Reset();
    }
  }
  // A normal end lets the readers take the last samples; a stop request does not wait.
  if (!ShutdownSignal::requested() &&
      !measurement_writer.WaitForAcknowledgments(std::chrono::seconds(5))) {
    spdlog::warn("not every measurement was acknowledged before exit");
  }
  spdlog::info("done: {} samples, {} late controls, {} malformed controls", done, late,
               control.bad());
  if (!options.summary.empty()) {
    // y and r of the last sample the controller saw, in engineering units.
    const nlohmann::json summary = {{"plant", plant_file.name},
                                    {"dds", "cyclone"},
                                    {"samples", done},
                                    {"cycle_samples", schedule.cycle_samples()},
                                    {"ise_per_cycle", ise_per_cycle},
                                    {"late", late},
                                    {"malformed_controls", control.bad()},
                                    {"discovery_seconds", discovery_s},
                                    {"final_output", ToJson(steady.outputs + y)},
                                    {"final_setpoint", ToJson(steady.outputs + r)},
                                    {"final_control", ToJson(control.u())}};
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
  CLI11_PARSE(app, argc, argv);
  return neurodmc::process::RunProcess("neurodmc-cyclone-plant", [&] {
    neurodmc::process::SetUpLogging("cyclone-plant", options.common.log_level);
    ShutdownSignal::Install();
    return Run(options);
  });
}
