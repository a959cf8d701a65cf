// neurodmc-steptest: identifies a step-response model of a plant over DDS, acting on it like
// a controller in triggered mode.
//
//   Reader<Measurement> ─┐
//   Reader<Disturbance> ─┴→ StepTestRecorder (by sequence number) → Writer<ControlAction>
//                             u(k) = base + the StepTestPlan's step, absolute
//   every sample in → IdentifyStepResponse → model CSV (what `model: {source: csv}` loads),
//                                            report JSON, record CSV, PNG
//
// Each measurement is answered inside the reader's listener, as the controller does, so a
// lockstep plant runs as fast as DDS carries the samples and a real-time one gets its
// control in time. The disturbance cannot be stepped over the contract (the plant makes
// it), so it is observed: when it moves it is a regressor, and --identify-disturbance
// writes its columns from the fit.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "controller/step_response_identification.h"
#include "controller/step_test_plan.h"
#include <fastdds/rtps/common/Time_t.h>

#include "idl/participant.h"
#include "idl/typed_reader.h"
#include "idl/typed_writer.h"
#include "idl/types.h"
#include "idl/wire_vector.h"
#include "tools/config/config_node.h"
#include "tools/config/scenario.h"
#include "tools/metrics/atomic_file.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"
#include "tools/steptest/step_test_recorder.h"
#include "tools/steptest/step_test_report.h"

namespace {

using Clock = std::chrono::steady_clock;
using neurodmc::config::ConfigError;
using neurodmc::steptest::StepTestRecorder;

struct Options {
  neurodmc::process::CommonOptions common;
  std::vector<double> step;
  std::vector<double> base;
  int horizon = 0;
  int hold = 0;
  int repeats = 1;
  int settle = -1;
  bool both_directions = false;
  bool identify_disturbance = false;
  std::string smoothing = "none";
  std::string out;
  std::string report;
  std::string record;
  std::string plot;
  bool no_plot = false;
  double timeout = 30.0;
  bool dry_run = false;
  neurodmc::process::TransportOptions transport;
};

std::vector<std::string> Names(const std::vector<neurodmc::config::SignalInfo>& signals) {
  std::vector<std::string> names;
  for (const auto& s : signals) names.push_back(s.name);
  return names;
}

Eigen::VectorXd ToVector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// Everything that can be wrong with the settings fails here, before any DDS entity: sizes,
// the plan, and whether the plan's MV moves can determine every coefficient at all (the
// rank of the fit depends on the regressors only, so a fit of a silent record tells).
struct Settings {
  neurodmc::config::Scenario scenario;
  neurodmc::controller::StepTestSettings plan;
  neurodmc::controller::IdentificationSettings identification;
};

Settings Check(const Options& options) {
  Settings s;
  s.scenario = neurodmc::config::LoadScenario(options.common.config);
  const neurodmc::config::PlantFile& plant = s.scenario.plant;
  const int nu = plant.num_inputs();
  const neurodmc::config::ModelSpec& model = s.scenario.model;
  if (!options.step.empty()) {
    s.plan.step = ToVector(options.step);
  } else if (model.source == neurodmc::config::ModelSpec::Source::kStepTest &&
             model.step.size() >= nu) {
    s.plan.step = model.step.head(nu);  // the scenario's perturbation steps
  } else {
    throw ConfigError("command line", "--step", "give one step per MV (" + std::to_string(nu) +
                                                    ", in the MVs' units)");
  }
  if (s.plan.step.size() != nu) {
    throw ConfigError("command line", "--step", "need one step per MV (" + std::to_string(nu) +
                                                    "), got " + std::to_string(s.plan.step.size()));
  }
  s.plan.base = options.base.empty() ? neurodmc::config::SteadyStateOf(plant.inputs) : ToVector(options.base);
  if (s.plan.base.size() != nu) {
    throw ConfigError("command line", "--base", "need one value per MV (" + std::to_string(nu) +
                                                    "), got " + std::to_string(s.plan.base.size()));
  }
  s.identification.horizon = options.horizon > 0 ? options.horizon : model.horizon;
  if (s.identification.horizon < 1) {
    throw ConfigError("command line", "--horizon", "the scenario gives no model horizon: set one");
  }
  s.identification.identify_disturbances = options.identify_disturbance;
  if (options.smoothing == "auto") {
    s.identification.smoothing = -1.0;
  } else if (options.smoothing == "none") {
    s.identification.smoothing = 0.0;
  } else {
    char* end = nullptr;
    s.identification.smoothing = std::strtod(options.smoothing.c_str(), &end);
    if (end == options.smoothing.c_str() || *end != '\0' || !(s.identification.smoothing >= 0.0)) {
      throw ConfigError("command line", "--smoothing",
                        "expected auto, none or a weight ≥ 0, got '" + options.smoothing + "'");
    }
  }
  if (options.identify_disturbance && plant.num_disturbances() == 0) {
    throw ConfigError("command line", "--identify-disturbance", "the plant has no disturbance");
  }
  s.plan.hold = options.hold > 0 ? options.hold : s.identification.horizon;
  s.plan.repeats = options.repeats;
  s.plan.settle = options.settle >= 0 ? options.settle : s.identification.horizon;
  s.plan.both_directions = options.both_directions;
  try {
    const neurodmc::controller::StepTestPlan plan(s.plan);
    neurodmc::controller::StepTestRecord silent;
    silent.sample_time = plant.sample_time;
    silent.inputs = plan.inputs();
    silent.outputs = Eigen::MatrixXd::Zero(plan.total_samples(), plant.num_outputs());
    silent.disturbances.resize(plan.total_samples(), 0);
    (void)neurodmc::controller::IdentifyStepResponse(silent, {s.identification.horizon, false, 0.0});
  } catch (const std::invalid_argument& e) {
    throw ConfigError("command line", "", e.what());
  }
  return s;
}

std::string Stem(const std::string& out) {
  const std::string suffix = ".csv";
  if (out.size() > suffix.size() && out.compare(out.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return out.substr(0, out.size() - suffix.size());
  }
  return out;
}

int Run(const Options& options) {
  const Settings settings = Check(options);
  const neurodmc::config::PlantFile& plant = settings.scenario.plant;
  const neurodmc::controller::StepTestPlan plan(settings.plan);
  const int samples = plan.total_samples();
  if (options.dry_run) {
    std::printf("{\"samples\": %d, \"duration\": %.10g, \"time_unit\": \"%s\"}\n", samples,
                samples * plant.sample_time, plant.time_unit.c_str());
    return neurodmc::process::kExitOk;
  }
  const std::filesystem::path out_folder = std::filesystem::path(options.out).parent_path();
  if (!out_folder.empty()) std::filesystem::create_directories(out_folder);

  // The MVs the deviations on the wire (u_dmc) are taken from: the plant's steady state.
  const Eigen::VectorXd operating_inputs = neurodmc::config::SteadyStateOf(plant.inputs);
  const std::vector<std::string> input_names = Names(plant.inputs);
  StepTestRecorder recorder(plan, plant.num_outputs(), plant.num_disturbances(), plant.sample_time);
  std::mutex mutex;  // guards recorder, last_sample, first_sample
  std::condition_variable changed;
  Clock::time_point last_sample = Clock::now();
  std::optional<Clock::time_point> first_sample;
  std::atomic<bool> fatal{false};
  std::atomic<int> logged_segment{-1};
  const std::string loop_id = options.common.loop_id;

  neurodmc::dds::Participant participant(
      options.common.domain,
      neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-steptest"));
  neurodmc::dds::TypedWriter<neurodmc::ControlAction> control_writer(participant);

  neurodmc::dds::ReaderOptions<neurodmc::Measurement> on_measurement;
  on_measurement.on_sample = [&](const neurodmc::Measurement& m, const auto& info) {
    if (m.loop_id() != loop_id) return;
    thread_local neurodmc::ControlAction control;  // reused: no allocation after the first
    std::optional<StepTestRecorder::Answer> answer;
    StepTestRecorder::Refusal refusal = StepTestRecorder::Refusal::kNone;
    {
      std::lock_guard<std::mutex> lock(mutex);
      answer = recorder.OnMeasurement(m.sequence_number(), neurodmc::dds::FromWire(m.values()),
                                      &refusal, 1e-9 * static_cast<double>(info.source_timestamp.to_ns()));
      last_sample = Clock::now();
      if (!first_sample) first_sample = last_sample;
    }
    changed.notify_all();
    if (!answer) {
      if (refusal == StepTestRecorder::Refusal::kBeforeStart) return;  // an old, re-offered one
      spdlog::error("measurement {} is malformed ({} values, need {} finite ones): the test "
                    "cannot go on", m.sequence_number(), m.values().size(), plant.num_outputs());
      fatal.store(true);
      changed.notify_all();
      return;
    }
    control.loop_id(loop_id);
    control.sequence_number(m.sequence_number());
    control.sample_time(m.sample_time());
    neurodmc::dds::ToWire(answer->u, &control.u());
    neurodmc::dds::ToWire(answer->u - operating_inputs, &control.u_dmc());
    neurodmc::dds::ToWire(Eigen::VectorXd::Zero(answer->u.size()), &control.u_network());
    // Discovery is not symmetric: the plant may see our reader before we see its.
    if (control_writer.matched_readers() == 0 && !control_writer.WaitForMatch(std::chrono::seconds(5))) {
      spdlog::warn("no reader for the control of sample {}", m.sequence_number());
    }
    // On the clock of the source timestamps, to tell a control that came late (Record).
    // Taken before the write: a lockstep plant may advance and publish y(k+1) before
    // Write returns, and causality must never look like lateness.
    eprosima::fastrtps::rtps::Time_t written;
    eprosima::fastrtps::rtps::Time_t::now(written);
    if (!control_writer.Write(control)) spdlog::error("control write failed");
    {
      std::lock_guard<std::mutex> lock(mutex);
      recorder.OnControlWritten(answer->index, 1e-9 * static_cast<double>(written.to_ns()));
    }
    if (answer->index < samples) {
      const auto& segments = plan.segments();
      const neurodmc::controller::StepTestSegment& segment = plan.SegmentAt(answer->index);
      const int number = static_cast<int>(&segment - segments.data());
      int previous = logged_segment.load();
      while (number > previous && !logged_segment.compare_exchange_weak(previous, number)) {
      }
      if (number > previous) {
        spdlog::info("sample {}/{} ({:.0f} %): {}", answer->index, samples,
                     100.0 * answer->index / samples, plan.Describe(segment, input_names));
      }
    }
  };
  neurodmc::dds::ReaderOptions<neurodmc::Disturbance> on_disturbance;
  on_disturbance.on_sample = [&](const neurodmc::Disturbance& d, const auto&) {
    if (d.loop_id() != loop_id) return;
    bool good = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      good = recorder.OnDisturbance(d.sequence_number(), neurodmc::dds::FromWire(d.values()));
    }
    if (!good) {
      spdlog::error("disturbance {} is malformed ({} values, need {} finite ones): the test "
                    "cannot go on", d.sequence_number(), d.values().size(), plant.num_disturbances());
      fatal.store(true);
    }
    changed.notify_all();
  };
  std::optional<neurodmc::dds::TypedReader<neurodmc::Measurement>> measurement_reader;
  std::optional<neurodmc::dds::TypedReader<neurodmc::Disturbance>> disturbance_reader;
  measurement_reader.emplace(participant, std::move(on_measurement));
  disturbance_reader.emplace(participant, std::move(on_disturbance));

  spdlog::info("{}: step test of {} samples ({} {} of plant time) on domain {}, loop '{}': "
               "waiting for the plant", plant.name, samples, samples * plant.sample_time,
               plant.time_unit, options.common.domain, loop_id);
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options.timeout));
  int exit_code = neurodmc::process::kExitOk;
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (!recorder.complete()) {
      if (neurodmc::process::ShutdownSignal::requested() || fatal.load()) break;
      if (Clock::now() - last_sample > timeout) {
        spdlog::error("no measurement for {} s, at sample {} of {} (is neurodmc-plant running "
                      "for at least {} samples on domain {}, loop '{}'?)", options.timeout,
                      recorder.measurements(), samples, samples, options.common.domain, loop_id);
        exit_code = neurodmc::process::kExitTimeout;
        break;
      }
      changed.wait_for(lock, std::chrono::milliseconds(100));
    }
  }
  const double wall_seconds =
      first_sample ? std::chrono::duration<double>(Clock::now() - *first_sample).count() : 0.0;
  // Readers first, so that no callback runs from here on and the plant, whose writers wait
  // for our acknowledgments, is let go; then the last control must reach the plant.
  measurement_reader.reset();
  disturbance_reader.reset();
  if (!control_writer.WaitForAcknowledgments(std::chrono::seconds(2))) {
    spdlog::warn("not every control was acknowledged before exit");
  }
  if (fatal.load()) return neurodmc::process::kExitFailure;
  if (exit_code != neurodmc::process::kExitOk) return exit_code;
  if (!recorder.complete()) {
    spdlog::info("stopped at sample {} of {}: nothing written", recorder.measurements(), samples);
    return neurodmc::process::kExitFailure;
  }

  neurodmc::steptest::StepTestSummary summary;
  summary.plant = plant.name;
  summary.time_unit = plant.time_unit;
  summary.loop_id = loop_id;
  summary.domain = options.common.domain;
  summary.outputs = Names(plant.outputs);
  summary.inputs = input_names;
  summary.disturbances = Names(plant.disturbances);
  summary.plan = settings.plan;
  summary.identification = settings.identification;
  summary.samples = samples;
  summary.first_sequence = *recorder.first_sequence();
  summary.wall_seconds = wall_seconds;
  summary.model_csv = options.out;
  const std::string stem = Stem(options.out);
  long late = 0;
  const neurodmc::controller::StepTestRecord record = recorder.Record(&late);
  if (late > 0) {
    spdlog::warn("{} controls came after the plant had advanced: the record holds the MVs it "
                 "really applied", late);
  }
  summary.late_controls = late;
  // The raw samples first: they stay even if the fit refuses them.
  const std::string record_path = options.record.empty() ? stem + "_record.csv" : options.record;
  neurodmc::steptest::WriteRecordCsv(record, summary, record_path);
  spdlog::info("{} samples recorded in {:.2f} s ({})", samples, wall_seconds, record_path);

  const neurodmc::controller::IdentificationResult result = [&] {
    try {
      return neurodmc::controller::IdentifyStepResponse(record, settings.identification);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }();
  neurodmc::controller::WriteStepResponseCsv(result.model, options.out);
  const nlohmann::json report = neurodmc::steptest::ReportJson(summary, result);
  const std::string report_path = options.report.empty() ? stem + ".json" : options.report;
  neurodmc::metrics::WriteTextFile(report_path, report.dump(2) + "\n");
  for (const auto& element : report["elements"]) {
    spdlog::info("{} / {}: gain {:.6g} (largest standard error {:.2g})",
                 element["output"].get<std::string>(), element["column"].get<std::string>(),
                 element["gain"].get<double>(), element["max_standard_error"].get<double>());
  }
  for (int i = 0; i < plant.num_disturbances(); ++i) {
    const bool moved = result.disturbance_regressed[static_cast<std::size_t>(i)];
    if (moved && !settings.identification.identify_disturbances) {
      spdlog::info("{} moved: fitted to keep it out of the MV columns, written as zero (add "
                   "--identify-disturbance to write it)", summary.disturbances[static_cast<std::size_t>(i)]);
    } else if (!moved) {
      spdlog::info("{} held during the test: its columns are zero", summary.disturbances[static_cast<std::size_t>(i)]);
    }
  }
  if (!options.no_plot) {
    const std::string png = options.plot.empty() ? stem + ".png" : options.plot;
    neurodmc::steptest::PlotStepResponses(summary, settings.identification.identify_disturbances,
                                          options.out, png);
  }
  spdlog::info("model written to {} (residual RMS {}, report {})", options.out,
               report["fit"]["residual_rms"].dump(), report_path);
  return neurodmc::process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"neurodmc-steptest: step-test identification over DDS. Holds the MVs at their "
               "base, steps each in turn (repeated, optionally both ways), answering every "
               "Measurement of its loop with a ControlAction like a controller; then fits the "
               "step-response coefficients by least squares and writes a model CSV that a "
               "scenario loads with model: {source: csv, file: ...}. Run the plant for the "
               "plan's samples (--dry-run prints them)."};
  Options options;
  neurodmc::process::AddCommonOptions(app, &options.common);
  app.add_option("--step", options.step,
                 "step per MV, in the MVs' units (default: the scenario's step_test steps)");
  app.add_option("--base", options.base,
                 "MV values between steps (default: the plant file's steady states)");
  app.add_option("--horizon", options.horizon,
                 "step-response coefficients to identify (default: the scenario's model horizon)")
      ->check(CLI::PositiveNumber);
  app.add_option("--hold", options.hold, "samples each level is held (default: the horizon)")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", options.repeats, "steps per MV and direction, averaged by the fit")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--settle", options.settle,
                 "samples at the base before the first step (default: the horizon)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--both-directions", options.both_directions,
               "step −h as well as +h, so that an even-order nonlinearity cancels");
  app.add_flag("--identify-disturbance", options.identify_disturbance,
               "write the disturbance columns, fitted from the observed disturbance (the plant "
               "must move it, e.g. neurodmc-plant --pattern training)");
  app.add_option("--smoothing", options.smoothing,
                 "penalty on the step responses' curvature: none (plain least squares), auto "
                 "(chosen by cross-validation), or a weight relative to the data")
      ->capture_default_str();
  app.add_option("--out", options.out, "the model CSV to write")->required();
  app.add_option("--report", options.report, "the JSON report (default: <out>.json)");
  app.add_option("--record", options.record, "the recorded samples (default: <out>_record.csv)");
  app.add_option("--plot", options.plot, "the PNG of the step responses (default: <out>.png)");
  app.add_flag("--no-plot", options.no_plot, "no PNG");
  app.add_option("--timeout", options.timeout,
                 "seconds without a measurement before giving up (exit 3)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--dry-run", options.dry_run,
               "check the settings, print the plan's length as JSON, and exit");
  neurodmc::process::AddTransportOptions(app, &options.transport);
  CLI11_PARSE(app, argc, argv);
  return neurodmc::process::RunProcess("neurodmc-steptest", [&] {
    neurodmc::process::SetUpLogging("steptest", options.common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    return Run(options);
  });
}
