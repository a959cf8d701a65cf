// neurodmc-monitor: records, shows and exports one loop (or every loop) of a domain.
//
//   Reader<Measurement>      ─┐
//   Reader<Disturbance>      ─┤               ┌→ SampleLog: queue → writer thread → SQLite
//   Reader<SetPoint>         ─┼→ Monitor ─────┤
//   Reader<ControlAction>    ─┤  (one mutex)  └→ LoopView per loop: join by sequence number
//   Reader<ControllerStatus> ─┘                  → CycleAccumulator → ISE per cycle → SampleLog
//
//   main thread: Monitor::Snapshot → live view (ANSI, 5 Hz) or a progress line; stops on
//   --samples, --duration, SIGINT or SIGTERM; then ExportSampleLog → CSV, PNG, summary.json
//   (--export DB does only that, without DDS).
//
// The listeners only copy a sample into the queue and join it; the disk is the writer
// thread's business.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "idl/participant.h"
#include "tools/config/plant_scenario.h"
#include "tools/monitor/log_export.h"
#include "tools/monitor/monitor.h"
#include "tools/monitor/monitor_subscriber.h"
#include "tools/monitor/sample_log.h"
#include "tools/metrics/atomic_file.h"
#include "tools/metrics/csv_file.h"
#include "tools/monitor/terminal_view.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"

namespace {

using Clock = std::chrono::steady_clock;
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
  neurodmc::process::TransportOptions transport;
  std::string ready_file;
  bool loop_id_given = false;
};

// out/monitor/<loop>.sqlite → out/monitor/<loop>/
std::string DefaultOutFor(const std::string& db) {
  std::filesystem::path out(db);
  out.replace_extension();
  return out == std::filesystem::path(db) ? db + ".export" : out.string();
}

void PrintExport(const monitor::ExportResult& result, const std::string& db) {
  std::cout << "database: " << db << "\n";
  for (const monitor::LoopExport& loop : result.loops) {
    std::cout << "loop '" << loop.loop_id << "':\n"
              << "  csv:     " << loop.trace_csv << "\n"
              << "           " << loop.ise_csv << "\n";
    for (std::size_t i = 0; i < loop.plots.size(); ++i) {
      std::cout << (i == 0 ? "  plots:   " : "           ") << loop.plots[i] << "\n";
    }
    if (loop.plots.empty()) std::cout << "  plots:   none\n";
    std::cout << "  summary: " << loop.summary_json << "\n"
              << "  samples " << loop.summary["samples"] << ", rejected "
              << loop.summary["rejected"] << ", late " << loop.summary["late"] << ", "
              << loop.cycles.size() << " complete cycles of " << loop.summary["cycle_samples"]
              << " samples\n";
    const std::size_t shown = 10;
    const std::size_t first = loop.cycles.size() > shown ? loop.cycles.size() - shown : 0;
    if (first > 0) std::cout << "  ISE per cycle (the last " << shown << "):\n";
    for (std::size_t i = first; i < loop.cycles.size(); ++i) {
      const auto& c = loop.cycles[i];
      std::cout << "    cycle " << c.cycle << ":";
      for (Eigen::Index j = 0; j < c.stats.ise.size(); ++j) std::cout << " " << c.stats.ise(j);
      std::cout << "  (total " << c.stats.Total() << ")\n";
    }
  }
  if (result.loops.size() != 1) std::cout << "summary: " << result.summary_json << "\n";
  std::cout.flush();
}

int RunExport(const Options& options) {
  monitor::ExportOptions e;
  e.out_dir = options.out.empty() ? DefaultOutFor(options.export_db) : options.out;
  e.loop_id = options.loop_id_given ? options.common.loop_id : std::string();
  e.cycle_samples = options.cycle_samples;
  e.plots = !options.no_plots;
  PrintExport(monitor::ExportSampleLog(options.export_db, e), options.export_db);
  return process::kExitOk;
}

bool SameCycles(const std::vector<monitor::CycleResult>& a,
                const std::vector<monitor::CycleResult>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].cycle != b[i].cycle || a[i].stats.ise != b[i].stats.ise) return false;
  }
  return true;
}

int RunLive(const Options& options) {
  // Everything that can be wrong with the configuration fails here, before DDS.
  const neurodmc::config::PlantScenario scenario = neurodmc::config::LoadPlantScenario(options.common.config);
  monitor::LoopShape shape;
  shape.num_outputs = scenario.plant.num_outputs();
  shape.num_inputs = scenario.plant.num_inputs();
  shape.num_disturbances = scenario.plant.num_disturbances();
  shape.sample_time = scenario.plant.sample_time;
  shape.cycle_samples = options.cycle_samples > 0
                            ? options.cycle_samples
                            : scenario.SamplesIn(scenario.training.cycle_duration);
  neurodmc::metrics::SignalNames names;
  for (const auto& s : scenario.plant.outputs) names.outputs.push_back(s.name);
  for (const auto& s : scenario.plant.inputs) names.inputs.push_back(s.name);
  for (const auto& s : scenario.plant.disturbances) names.disturbances.push_back(s.name);

  const std::string label =
      options.all_loops ? std::string("all-loops") : monitor::SafeFileName(options.common.loop_id);
  const std::string db = options.db.empty() ? "out/monitor/" + label + ".sqlite" : options.db;
  const std::string out = options.out.empty() ? DefaultOutFor(db) : options.out;

  monitor::LogMeta meta;
  meta.domain = options.common.domain;
  meta.loop_id = options.all_loops ? std::string() : options.common.loop_id;
  meta.all_loops = options.all_loops;
  meta.shape = shape;
  meta.names = names;
  meta.time_unit = scenario.plant.time_unit;
  meta.config = options.common.config;
  meta.started_at = monitor::NowIso8601();
  monitor::SampleLog log(db, meta);
  monitor::Monitor hub({options.common.loop_id, options.all_loops, shape}, &log);

  const bool tty = isatty(STDOUT_FILENO) != 0;
  const bool live_view = options.view == "live" || (options.view == "auto" && tty);
  const bool plain_view = options.view == "plain" || (options.view == "auto" && !tty);
  monitor::ViewContext context{options.common.domain, db, names, scenario.plant.time_unit,
                               options.samples,       0.0};
  monitor::ProgressPacer pacer(options.samples);
  bool write_failed = false;
  {
    neurodmc::dds::Participant participant(
        options.common.domain,
        neurodmc::process::ToParticipantOptions(options.transport, "neurodmc-monitor"));
    monitor::MonitorSubscriber subscriber(participant, hub);
    spdlog::info(
        "recording {} on domain {} into {} ({} samples per cycle)",
        options.all_loops ? std::string("every loop") : "loop '" + options.common.loop_id + "'",
        options.common.domain, db, shape.cycle_samples);

    const Clock::time_point start = Clock::now();
    bool ready_written = false;
    std::optional<std::map<std::string, std::uint64_t>> marks;
    Clock::time_point linger_until;
    if (live_view) std::cout << "\x1b[2J" << std::flush;
    auto render = [&](bool force) {
      context.elapsed_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      if (live_view) {
        std::cout << monitor::InPlace(monitor::RenderScreen(hub.Snapshot(), context)) << std::flush;
      } else if (plain_view && (force || pacer.Due(hub.samples(), context.elapsed_seconds))) {
        std::cout << monitor::RenderProgressLine(hub.Snapshot(), context) << std::endl;
      }
    };
    // 200 ms: the view's refresh rate (5 Hz) and the delay of every stop condition.
    while (!process::ShutdownSignal::WaitFor(std::chrono::milliseconds(200))) {
      // Tell a launcher that the controller's actions and statuses reach us, so that it
      // starts the plant only when no sample can be lost to discovery.
      if (!options.ready_file.empty() && !ready_written &&
          subscriber.WaitForWriters(std::chrono::nanoseconds(0), false, false, false, true, true)) {
        neurodmc::metrics::WriteTextFile(options.ready_file, "ready\n");
        ready_written = true;
      }
      if (!log.error().empty()) {
        write_failed = true;
        break;
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      if (options.duration > 0.0 && elapsed >= options.duration) {
        spdlog::info("{} s passed: stopping", options.duration);
        break;
      }
      if (options.samples > 0 && !marks && hub.samples() >= options.samples) {
        // The statuses and actions of the last samples may still be on their way.
        marks = hub.LastMeasurements();
        linger_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(options.linger));
      }
      if (marks) {
        if (hub.JoinedThrough(*marks)) {
          spdlog::info("{} samples recorded: stopping", hub.samples());
          break;
        }
        if (Clock::now() >= linger_until) {
          spdlog::warn(
              "{} samples recorded, but the last ones were not joined within {} s "
              "(a status, action or disturbance did not come): stopping",
              hub.samples(), options.linger);
          break;
        }
      }
      render(false);
    }
    if (process::ShutdownSignal::requested()) spdlog::info("stop requested: stopping");
    render(true);
  }  // the readers and the participant are gone: no callback runs from here on

  hub.Finish();
  log.Close();
  if (!log.error().empty()) {
    write_failed = true;
    spdlog::error("the sample log lost samples: {}", log.error());
  }

  monitor::ExportOptions e;
  e.out_dir = out;
  e.plots = !options.no_plots;
  const monitor::ExportResult result = monitor::ExportSampleLog(db, e);
  for (const monitor::LoopExport& loop : result.loops) {
    if (!SameCycles(loop.cycles, hub.Cycles(loop.loop_id))) {
      spdlog::warn("loop '{}': the ISE replayed from the log differs from the live one",
                   loop.loop_id);
    }
  }
  PrintExport(result, db);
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
                 "out/monitor/all-loops.sqlite; an existing one is replaced)");
  app.add_option("--out", options.out,
                 "folder for the CSV, plots and summary.json (default: the --db path without "
                 "its extension)");
  app.add_option("--export", options.export_db,
                 "export an existing database and exit (no DDS, no --config needed; --loop-id "
                 "picks one loop of it)")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-plots", options.no_plots, "write the CSV and summary only");
  app.add_option("--linger", options.linger,
                 "with --samples: seconds to wait for the statuses and actions of the last "
                 "samples")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--view", options.view,
                 "auto (live view on a terminal, else progress lines), live, plain or none")
      ->check(CLI::IsMember({"auto", "live", "plain", "none"}))
      ->capture_default_str();
  neurodmc::process::AddTransportOptions(app, &options.transport);
  app.add_option("--ready-file", options.ready_file,
                 "write this file once the controller's actions and statuses reach the monitor");
  CLI11_PARSE(app, argc, argv);
  options.loop_id_given = app.count("--loop-id") > 0;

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
