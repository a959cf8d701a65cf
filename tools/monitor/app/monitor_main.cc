// neurodmc-monitor: records, shows and exports one loop (or every loop) of a domain.
//
//   Reader<Measurement>      ─┐
//   Reader<Disturbance>      ─┤               ┌→ SampleLog: queue → writer thread → SQLite
//   Reader<SetPoint>         ─┼→ Monitor ─────┤
//   Reader<ControlAction>    ─┤  (one mutex)  └→ LoopView per loop: join by sequence number
//   Reader<ControllerStatus> ─┘                  → CycleAccumulator → ISE per cycle → SampleLog
//
//   main thread: MonitorLoop → ConsoleView (Monitor::Snapshot → live view, ANSI, 5 Hz, or a
//   progress line) until the StopRule (--samples, --duration), SIGINT or SIGTERM; then
//   ExportSampleLog → CSV, PNG, summary.json → ExportReport (--export DB does only that,
//   without DDS).
//
//   --http: Monitor → LiveFeed → HmiServer (its own threads) → the page; the page's actions
//   → DdsOperatorPort → Writer<SetPoint>, Writer<OperatorCommand>.
//
// The listeners only copy a sample into the queue and join it; the disk is the writer
// thread's business.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "idl/participant.h"
#include "tools/config/plant_scenario.h"
#include "tools/monitor/app/dds_operator_port.h"
#include "tools/monitor/app/monitor_options.h"
#include "tools/monitor/app/web_page.h"
#include "tools/monitor/console_view.h"
#include "tools/monitor/export_report.h"
#include "tools/monitor/hmi/live_feed.h"
#include "tools/monitor/live_setup.h"
#include "tools/monitor/log_export.h"
#include "tools/monitor/monitor.h"
#include "tools/monitor/monitor_loop.h"
#include "tools/monitor/monitor_subscriber.h"
#include "tools/monitor/sample_log.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"

namespace {

namespace monitor = neurodmc::monitor;
namespace process = neurodmc::process;

using Options = monitor::MonitorCommandLine;

int RunExport(const Options& options) {
  monitor::ExportOptions e;
  e.out_dir = options.out.empty() ? monitor::DefaultOutFor(options.export_db) : options.out;
  e.loop_id = options.loop_id_given ? options.common.loop_id : std::string();
  e.cycle_samples = options.cycle_samples;
  e.plots = !options.no_plots;
  e.run = options.run;
  e.dmc_alone_summary = options.dmc_alone_summary;
  std::cout << monitor::ExportReport(monitor::ExportSampleLog(options.export_db, e),
                                     options.export_db)
            << std::flush;
  return process::kExitOk;
}

int RunLive(const Options& options) {
  // Everything that can be wrong with the configuration fails here, before DDS.
  const neurodmc::config::PlantScenario scenario =
      neurodmc::config::LoadPlantScenario(options.common.config);
  const monitor::LiveSetup setup = monitor::MakeLiveSetup(
      scenario, {options.common.domain, options.common.loop_id, options.all_loops,
                 options.cycle_samples, options.db, options.out, options.common.config});
  const monitor::LoopShape& shape = setup.meta.shape;
  monitor::CheckWebPageOptions(options);
  const std::unique_ptr<monitor::SampleLog> log_file =
      monitor::OpenLiveLog(setup, {options.command, options.overwrite});
  monitor::SampleLog& log = *log_file;
  monitor::hmi::LiveFeed feed;  // the web page's, fed only with --http
  monitor::Monitor hub({options.common.loop_id, options.all_loops, shape}, &log,
                       options.http.empty() ? nullptr : &feed);
  monitor::ConsoleView view(monitor::ChooseViewMode(options.view, isatty(STDOUT_FILENO) != 0),
                            {options.common.domain, setup.db, setup.meta.names,
                             setup.meta.time_unit, options.samples, 0.0},
                            std::cout);
  monitor::MonitorLoop loop(hub, view,
                            monitor::StopRule({options.samples, options.duration, options.linger}),
                            options.ready_file);
  bool write_failed = false;
  {
    neurodmc::dds::Participant participant(
        options.common.domain,
        process::ToParticipantOptions(options.transport, "neurodmc-monitor"));
    monitor::MonitorSubscriber subscriber(participant, hub);
    std::optional<monitor::DdsOperatorPort> operators;
    if (!options.http.empty() && !options.http_read_only) operators.emplace(participant);
    participant.Enable();  // every endpoint exists: discovery may start
    const auto web =
        monitor::StartWebPage(options, setup, hub, feed, operators ? &*operators : nullptr);
    spdlog::info(
        "recording {} on domain {} into {} ({} samples per cycle)",
        options.all_loops ? std::string("every loop") : "loop '" + options.common.loop_id + "'",
        options.common.domain, setup.db, shape.cycle_samples);
    const auto outcome =
        loop.Run({process::ShutdownSignal::WaitFor,
                  [&] {
                    return subscriber.WaitForWriters(std::chrono::nanoseconds(0), false, false,
                                                     false, true, true);
                  },
                  [&] { return log.error(); }});
    write_failed = outcome == monitor::MonitorLoop::Outcome::kWriteFailed;
  }  // the readers and the participant are gone: no callback runs from here on

  hub.Finish();
  log.Close();
  if (!log.error().empty()) {
    write_failed = true;
    spdlog::error("the sample log lost samples: {}", log.error());
  }
  monitor::ExportOptions e;
  e.out_dir = setup.out;
  e.plots = !options.no_plots;
  e.run = log.run().id;
  e.dmc_alone_summary = options.dmc_alone_summary;
  const monitor::ExportResult result = monitor::ExportSampleLog(setup.db, e);
  monitor::CheckReplayAgainstLive(result, hub);
  std::cout << monitor::ExportReport(result, setup.db) << std::flush;
  return write_failed ? process::kExitFailure : process::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-monitor: subscribes to every topic of one loop (or of all loops), records every "
      "sample to SQLite (WAL mode, committed as it comes, so a kill leaves a readable log), joins "
      "the topics by sequence number to sum the ISE of each cycle, and shows a live view (a "
      "plain progress line when stdout is not a terminal). When it stops (--samples, "
      "--duration, SIGINT, SIGTERM) it exports CSV, PNG plots and summary.json; --export does "
      "that for an existing database, without DDS."};
  Options options;
  monitor::AddMonitorCommandLine(app, &options);
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  options.loop_id_given = app.count("--loop-id") > 0;
  options.command = process::ShellCommandLine(argc, argv);

  return process::RunProcess("neurodmc-monitor", [&] {
    process::SetUpLogging("monitor", options.common.log_level);
    if (!options.export_db.empty()) return RunExport(options);
    if (options.common.config.empty()) {
      std::cerr << "neurodmc-monitor: --config is required (the scenario gives the signal "
                   "names, sample time and cycle length); only --export works without it\n";
      return static_cast<int>(process::kExitBadConfig);
    }
    process::ShutdownSignal::Install();
    return RunLive(options);
  });
}
