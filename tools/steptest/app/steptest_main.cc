// neurodmc-steptest: identifies a step-response model of a plant over DDS, acting on it like
// a controller in triggered mode.
//
//   Reader<Measurement> ─┐  StepTestEndpoints   StepTestSession
//   Reader<Disturbance> ─┴→ (in the listener) → StepTestRecorder (by sequence number)
//                              → FillControlAction → Writer<ControlAction>
//                                u(k) = base + the StepTestPlan's step, absolute
//   main thread: StepTestSession::Wait → every sample in → WriteStepTestResults:
//                IdentifyStepResponse → model CSV (what `model: {source: csv}` loads),
//                report JSON, record CSV, PNG
//
// Each measurement is answered inside the reader's listener, as the controller does, so a
// lockstep plant runs as fast as DDS carries the samples and a real-time one gets its
// control in time. The disturbance cannot be stepped over the contract (the plant makes
// it), so it is observed: when it moves it is a regressor, and --identify-disturbance
// writes its columns from the fit.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "controller/step_test_plan.h"
#include "idl/participant.h"
#include "tools/config/scenario.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"
#include "tools/steptest/step_test_endpoints.h"
#include "tools/steptest/step_test_results.h"
#include "tools/steptest/step_test_session.h"
#include "tools/steptest/step_test_setup.h"

namespace {

namespace process = neurodmc::process;
namespace steptest = neurodmc::steptest;

struct Options {
  process::CommonOptions common;
  steptest::StepTestRequest request;
  std::string out;
  std::string report;
  std::string record;
  std::string plot;
  bool no_plot = false;
  double timeout = 30.0;
  bool dry_run = false;
  process::TransportOptions transport;
};

int Run(const Options& options) {
  const neurodmc::config::Scenario scenario = neurodmc::config::LoadScenario(options.common.config);
  const steptest::StepTestSetup setup = steptest::MakeStepTestSetup(options.request, scenario);
  const neurodmc::config::PlantFile& plant = scenario.plant;
  const neurodmc::controller::StepTestPlan plan(setup.plan);
  const int samples = plan.total_samples();
  if (options.dry_run) {
    std::printf("{\"samples\": %d, \"duration\": %.10g, \"time_unit\": \"%s\"}\n", samples,
                samples * plant.sample_time, plant.time_unit.c_str());
    return process::kExitOk;
  }
  const std::filesystem::path out_folder = std::filesystem::path(options.out).parent_path();
  if (!out_folder.empty()) std::filesystem::create_directories(out_folder);

  const std::string& loop_id = options.common.loop_id;
  steptest::StepTestSession session(plan, plant, {options.common.domain, loop_id});
  neurodmc::dds::Participant participant(
      options.common.domain, process::ToParticipantOptions(options.transport, "neurodmc-steptest"));
  // The MVs the deviations on the wire (u_dmc) are taken from: the plant's steady state.
  steptest::StepTestEndpoints endpoints(participant, session, loop_id,
                                        neurodmc::config::SteadyStateOf(plant.inputs));
  participant.Enable();  // every endpoint exists: discovery may start
  spdlog::info(
      "{}: step test of {} samples ({} {} of plant time) on domain {}, loop '{}': "
      "waiting for the plant",
      plant.name, samples, samples * plant.sample_time, plant.time_unit, options.common.domain,
      loop_id);
  const steptest::StepTestSession::End end =
      session.Wait(options.timeout, process::ShutdownSignal::requested);
  endpoints.Close();
  if (end != steptest::StepTestSession::End::kComplete) return session.ExitCode(end);
  steptest::WriteStepTestResults(session.recorder(), session.Summary(setup),
                                 steptest::ResolveFiles(options.out, options.report, options.record,
                                                        options.plot, options.no_plot));
  return process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-steptest: step-test identification over DDS. Holds the MVs at their "
      "base, steps each in turn (repeated, optionally both ways), answering every "
      "Measurement of its loop with a ControlAction like a controller; then fits the "
      "step-response coefficients by least squares and writes a model CSV that a "
      "scenario loads with model: {source: csv, file: ...}. Run the plant for the "
      "plan's samples (--dry-run prints them)."};
  Options options;
  process::AddCommonOptions(app, &options.common);
  app.add_option("--step", options.request.step,
                 "step per MV, in the MVs' units (default: the scenario's step_test steps)");
  app.add_option("--base", options.request.base,
                 "MV values between steps (default: the plant file's steady states)");
  app.add_option("--horizon", options.request.horizon,
                 "step-response coefficients to identify (default: the scenario's model horizon)")
      ->check(CLI::PositiveNumber);
  app.add_option("--hold", options.request.hold,
                 "samples each level is held (default: the horizon)")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", options.request.repeats,
                 "steps per MV and direction, averaged by the fit")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--settle", options.request.settle,
                 "samples at the base before the first step (default: the horizon)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--both-directions", options.request.both_directions,
               "step −h as well as +h, so that an even-order nonlinearity cancels");
  app.add_flag("--identify-disturbance", options.request.identify_disturbance,
               "write the disturbance columns, fitted from the observed disturbance (the plant "
               "must move it, e.g. neurodmc-plant --pattern training)");
  app.add_option("--smoothing", options.request.smoothing,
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
  process::AddTransportOptions(app, &options.transport);
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  return process::RunProcess("neurodmc-steptest", [&] {
    process::SetUpLogging("steptest", options.common.log_level);
    process::ShutdownSignal::Install();
    return Run(options);
  });
}
