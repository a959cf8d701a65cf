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
// The listeners only copy a sample into the queue and join it; the disk is the writer
// thread's business.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <memory>

#include "idl/participant.h"
#include "tools/config/plant_scenario.h"
#include "tools/monitor/console_view.h"
#include "tools/monitor/export_report.h"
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

struct Options {
  process::CommonOptions common;
  bool all_loops = false;
  std::uint64_t samples = 0;
  double duration = 0.0;
  int cycle_samples = 0;
  std::string db;
  std::string out;
  std::string export_db;
  bool no_plots = false;
  double linger = 5.0;
  std::string view = "auto";
  process::TransportOptions transport;
  std::string ready_file;
  bool loop_id_given = false;
  bool overwrite = false;
  int run = 0;
  std::string dmc_alone_summary;
  std::string command;  // as it was started, for the log's run table
};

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
  const std::unique_ptr<monitor::SampleLog> log_file =
      monitor::OpenLiveLog(setup, {options.command, options.overwrite});
  monitor::SampleLog& log = *log_file;
  monitor::Monitor hub({options.common.loop_id, options.all_loops, shape}, &log);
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
    participant.Enable();  // every endpoint exists: discovery may start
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
  process::AddCommonOptions(app, &options.common, /*config_required=*/false);
  app.add_flag("--all-loops", options.all_loops, "record every loop id of the domain");
  app.add_option("--samples", options.samples,
                 "stop once this many samples (measurements with a new sequence number; "
                 "repeats do not count) are recorded, over all loops with --all-loops, and "
                 "joined with their statuses (0: no limit)");
  app.add_option("--duration", options.duration, "stop after this many seconds (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--cycle-samples", options.cycle_samples,
                 "samples per cycle for the ISE (default: the scenario's "
                 "experiments.training.cycle_duration / sample time)")
      ->check(CLI::PositiveNumber);
  app.add_option("--db", options.db,
                 "the SQLite file (default: out/monitor/<loop id>.sqlite, or "
                 "out/monitor/all-loops.sqlite). An existing log of the same loop gets a new "
                 "run after the ones it holds (see --overwrite)");
  app.add_flag("--overwrite", options.overwrite,
               "replace an existing --db instead of adding a run to it");
  app.add_option("--out", options.out,
                 "folder for the CSV, plots and summary.json (default: the --db path without "
                 "its extension)");
  app.add_option("--export", options.export_db,
                 "export an existing database and exit (no DDS, no --config needed; --loop-id "
                 "picks one loop of it)")
      ->check(CLI::ExistingFile);
  app.add_option("--run", options.run,
                 "with --export: the run of the log to export (1, 2, …; default: the last)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-plots", options.no_plots, "write the CSV and summary only");
  app.add_option("--dmc-alone-summary", options.dmc_alone_summary,
                 "the summary.json of a DMC-alone run (--kind dmc) on the same scenario and "
                 "pattern: its ISE per cycle is the reference line on ise_per_cycle.png")
      ->check(CLI::ExistingFile);
  app.add_option("--linger", options.linger,
                 "with --samples: seconds to wait for the statuses and actions of the last "
                 "samples")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--view", options.view,
                 "auto (live view on a terminal, else progress lines), live, plain or none")
      ->check(CLI::IsMember({"auto", "live", "plain", "none"}))
      ->capture_default_str();
  process::AddTransportOptions(app, &options.transport);
  app.add_option("--ready-file", options.ready_file,
                 "write this file once the controller's actions and statuses reach the monitor");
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
