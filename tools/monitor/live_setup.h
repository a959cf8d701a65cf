#pragma once

#include <memory>
#include <string>

#include "tools/config/plant_scenario.h"
#include "tools/monitor/log_meta.h"
#include "tools/monitor/sample_log.h"

namespace neurodmc::monitor {

/// What a live run of the monitor is asked for on its command line.
struct LiveRequest {
  int domain = 0;
  std::string loop_id;
  bool all_loops = false;
  int cycle_samples = 0;  ///< > 0 overrides the scenario's cycle length
  std::string db;         ///< empty: out/monitor/<loop id>.sqlite (all-loops.sqlite)
  std::string out;        ///< empty: DefaultOutFor(db)
  std::string config;     ///< the scenario file, as given (for the log's meta)
};

/// Where a live run records and exports, and what its log says about itself.
struct LiveSetup {
  std::string db;
  std::string out;
  LogMeta meta;  ///< the loop's shape and signal names from the scenario; started now
};

/// Resolves @p request against the scenario: the loop shape (sizes, sample time, samples
/// per cycle: --cycle-samples, else experiments.training.cycle_duration / sample time),
/// the signal names and the default paths. Touches no file.
LiveSetup MakeLiveSetup(const config::PlantScenario& scenario, const LiveRequest& request);

/// Makes the folders of the log and of the export, so that a path that cannot be written
/// stops the monitor before it records (not at the export, after the run).
/// @throws config::ConfigError naming the option, the path and the reason.
void PrepareOutputFolders(const LiveSetup& setup);

/// PrepareOutputFolders, then the log of @p setup opened for a new run (SampleLog).
/// @throws config::ConfigError for a folder that cannot be written, or a --db that is not a
///         log of this loop or that another monitor records (bad input: exit code 2).
std::unique_ptr<SampleLog> OpenLiveLog(const LiveSetup& setup, const RecordingRun& recording);

/// The export folder for a log: its path without the extension (out/monitor/loop1.sqlite →
/// out/monitor/loop1), or <db>.export when it has none.
std::string DefaultOutFor(const std::string& db);

}  // namespace neurodmc::monitor
