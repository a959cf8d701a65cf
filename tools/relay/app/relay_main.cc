// neurodmc-relay: a faulty network between a plant and its controller.
//
//   plant's domain                                  controller's domain
//   Reader<Measurement>  → FaultyPath → Writer<Measurement>
//   Reader<Disturbance>  → FaultyPath → Writer<Disturbance>
//   Writer<ControlAction> ← FaultyPath ← Reader<ControlAction>
//   Reader<SetPoint>, Reader<OperatorCommand> → Writer<...>          (untouched)
//   Writer<ControllerStatus> ← Reader<ControllerStatus>               (untouched)
//
// Each faulty path drops, duplicates, reorders or delays its samples by a seeded schedule
// and counts what it did; --blackout-after forwards nothing from a chosen measurement on (a
// cut cable). The counters are printed at exit, and written to --summary.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "common/config_error.h"
#include "idl/participant.h"
#include "tools/metrics/atomic_file.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"
#include "tools/relay/app/relay.h"

namespace {

int Run(const neurodmc::relay::RelayOptions& options) {
  neurodmc::relay::Relay relay(options);
  const int code = relay.Run();
  const std::string report = relay.Report();
  spdlog::info("relayed:\n{}", report);
  if (!options.summary.empty()) {
    neurodmc::metrics::WriteTextFile(options.summary, relay.Summary().dump(2) + "\n");
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-relay: joins a plant's DDS domain to its controller's and carries the loop's "
      "topics between them, losing, duplicating, reordering and delaying the control path's "
      "samples (Measurement, Disturbance, ControlAction) on purpose, seeded, and counting "
      "what it did. Start the controller on --controller-domain and the plant on "
      "--plant-domain."};
  neurodmc::relay::RelayOptions options;
  app.add_option("--plant-domain", options.plant_domain, "the plant's DDS domain")
      ->check(CLI::Range(0, neurodmc::dds::kMaxDomainId))
      ->capture_default_str();
  app.add_option("--controller-domain", options.controller_domain,
                 "the controller's DDS domain (and its monitor's)")
      ->check(CLI::Range(0, neurodmc::dds::kMaxDomainId))
      ->capture_default_str();
  auto& faults = options.faults;
  app.add_option("--loss", faults.loss, "share of the control path's samples dropped")
      ->capture_default_str();
  app.add_option("--duplicate", faults.duplicate, "share sent twice")->capture_default_str();
  app.add_option("--reorder", faults.reorder, "share held back behind the next sample")
      ->capture_default_str();
  app.add_option("--delay-probability", faults.delay,
                 "share held back behind --delay-samples later samples")
      ->capture_default_str();
  app.add_option("--delay-samples", faults.delay_samples,
                 "how many later samples of the same topic overtake a delayed one")
      ->capture_default_str();
  app.add_option("--seed", faults.seed, "seed of the faults")->capture_default_str();
  app.add_option("--blackout-after", options.blackout_after,
                 "forward nothing, in either direction, once this many measurements have come "
                 "from the plant");
  app.add_option("--blackout-for", options.blackout_seconds,
                 "seconds the blackout lasts (0: to the end)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--wait-readers", options.wait_readers,
                 "measurement readers on the controller's side to wait for (controller + "
                 "monitors) before the plant's side is joined")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--discovery-timeout", options.discovery_timeout,
                 "seconds to wait for the controller")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--summary", options.summary, "write the counters as JSON at exit");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn or error")
      ->capture_default_str();
  neurodmc::process::AddTransportOptions(app, &options.transport);
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  return neurodmc::process::RunProcess("neurodmc-relay", [&] {
    neurodmc::relay::Validate(options.faults);
    if (options.plant_domain == options.controller_domain) {
      throw neurodmc::config::ConfigError(
          "the command line", "--controller-domain",
          "must differ from --plant-domain: on one domain the relay would hear its own writes");
    }
    neurodmc::process::SetUpLogging("relay", options.log_level);
    neurodmc::process::ShutdownSignal::Install();
    return Run(options);
  });
}
