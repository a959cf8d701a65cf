#pragma once

// neurodmc-monitor's command line: its settings and the options that fill them.

#include <cstdint>
#include <string>

#include "tools/process/cli_app_fwd.h"
#include "tools/process/process_support.h"
#include "tools/process/transport_options.h"

namespace neurodmc::monitor {

/// What neurodmc-monitor is asked to do.
struct MonitorCommandLine {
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
  std::string http;     // [ADDR:]PORT of the web page; empty: none
  std::string http_info;
  bool http_read_only = false;
};

/// Adds every option of neurodmc-monitor to @p app, bound to @p options.
void AddMonitorCommandLine(CLI::App& app, MonitorCommandLine* options);

}  // namespace neurodmc::monitor
