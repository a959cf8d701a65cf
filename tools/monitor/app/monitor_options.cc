#include "tools/monitor/app/monitor_options.h"

#include <CLI/CLI.hpp>

namespace neurodmc::monitor {

void AddMonitorCommandLine(CLI::App& app, MonitorCommandLine* options) {
  process::AddCommonOptions(app, &options->common, /*config_required=*/false);
  app.add_flag("--all-loops", options->all_loops, "record every loop id of the domain");
  app.add_option("--samples", options->samples,
                 "stop once this many samples (measurements with a new sequence number; "
                 "repeats do not count) are recorded, over all loops with --all-loops, and "
                 "joined with their statuses (0: no limit)");
  app.add_option("--duration", options->duration, "stop after this many seconds (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--cycle-samples", options->cycle_samples,
                 "samples per cycle for the ISE (default: the scenario's "
                 "experiments.training.cycle_duration / sample time)")
      ->check(CLI::PositiveNumber);
  app.add_option("--db", options->db,
                 "the SQLite file (default: out/monitor/<loop id>.sqlite, or "
                 "out/monitor/all-loops.sqlite). An existing log of the same loop gets a new "
                 "run after the ones it holds (see --overwrite)");
  app.add_flag("--overwrite", options->overwrite,
               "replace an existing --db instead of adding a run to it");
  app.add_option("--out", options->out,
                 "folder for the CSV, plots and summary.json (default: the --db path without "
                 "its extension)");
  app.add_option("--export", options->export_db,
                 "export an existing database and exit (no DDS, no --config needed; --loop-id "
                 "picks one loop of it)")
      ->check(CLI::ExistingFile);
  app.add_option("--run", options->run,
                 "with --export: the run of the log to export (1, 2, …; default: the last)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-plots", options->no_plots, "write the CSV and summary only");
  app.add_option("--dmc-alone-summary", options->dmc_alone_summary,
                 "the summary.json of a DMC-alone run (--kind dmc) on the same scenario and "
                 "pattern: its ISE per cycle is the reference line on ise_per_cycle.png")
      ->check(CLI::ExistingFile);
  app.add_option("--linger", options->linger,
                 "with --samples: seconds to wait for the statuses and actions of the last "
                 "samples")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--view", options->view,
                 "auto (live view on a terminal, else progress lines), live, plain or none")
      ->check(CLI::IsMember({"auto", "live", "plain", "none"}))
      ->capture_default_str();
  process::AddTransportOptions(app, &options->transport);
  app.add_option("--http", options->http,
                 "serve the operator's web page on [ADDR:]PORT (ADDR default 127.0.0.1; port 0: "
                 "a free one): live trends, status, history from the log, and the actions "
                 "(set points, learning, mode, weights) with the token printed at start");
  app.add_option("--http-info", options->http_info,
                 "write the page's URL and operator token to this file (JSON, mode 0600) once "
                 "it serves")
      ->needs("--http");
  app.add_flag("--http-read-only", options->http_read_only,
               "serve the page without the actions (no set-point or command writer: what a "
               "DDS Security identity of role monitor allows)")
      ->needs("--http");
  app.add_option("--ready-file", options->ready_file,
                 "write this file once the controller's actions and statuses reach the monitor");
}

}  // namespace neurodmc::monitor
