#include "tools/monitor/live_setup.h"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "common/config_error.h"
#include "tools/monitor/log_export.h"

namespace neurodmc::monitor {

LiveSetup MakeLiveSetup(const config::PlantScenario& scenario, const LiveRequest& request) {
  LiveSetup setup;
  LogMeta& meta = setup.meta;
  meta.shape.num_outputs = scenario.plant.num_outputs();
  meta.shape.num_inputs = scenario.plant.num_inputs();
  meta.shape.num_disturbances = scenario.plant.num_disturbances();
  meta.shape.sample_time = scenario.plant.sample_time;
  meta.shape.cycle_samples = request.cycle_samples > 0
                                 ? request.cycle_samples
                                 : scenario.SamplesIn(scenario.training.cycle_duration);
  for (const auto& s : scenario.plant.outputs) meta.names.outputs.push_back(s.name);
  for (const auto& s : scenario.plant.inputs) meta.names.inputs.push_back(s.name);
  for (const auto& s : scenario.plant.disturbances) meta.names.disturbances.push_back(s.name);
  for (const auto& s : scenario.plant.outputs) meta.units.outputs.push_back(s.unit);
  for (const auto& s : scenario.plant.inputs) meta.units.inputs.push_back(s.unit);
  for (const auto& s : scenario.plant.disturbances) meta.units.disturbances.push_back(s.unit);
  meta.domain = request.domain;
  meta.loop_id = request.all_loops ? std::string() : request.loop_id;
  meta.all_loops = request.all_loops;
  meta.time_unit = scenario.plant.time_unit;
  meta.config = request.config;
  meta.started_at = NowIso8601();

  const std::string label =
      request.all_loops ? std::string("all-loops") : SafeFileName(request.loop_id);
  setup.db = request.db.empty() ? "out/monitor/" + label + ".sqlite" : request.db;
  setup.out = request.out.empty() ? DefaultOutFor(setup.db) : request.out;
  return setup;
}

std::string DefaultOutFor(const std::string& db) {
  std::filesystem::path out(db);
  out.replace_extension();
  return out == std::filesystem::path(db) ? db + ".export" : out.string();
}

void PrepareOutputFolders(const LiveSetup& setup) {
  const auto make = [](const std::string& option, const std::filesystem::path& folder) {
    if (folder.empty()) return;
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) {
      throw config::ConfigError(option, "",
                                "cannot create " + folder.string() + ": " + error.message());
    }
    // A folder that exists but is not ours to write (or not a folder) fails here too.
    const std::filesystem::path probe = folder / ".neurodmc-write-probe";
    if (FILE* f = std::fopen(probe.c_str(), "w")) {
      std::fclose(f);
      std::filesystem::remove(probe, error);
    } else {
      throw config::ConfigError(
          option, "", "cannot write into " + folder.string() + ": " + std::strerror(errno));
    }
  };
  make("--db", std::filesystem::path(setup.db).parent_path());
  make("--out", setup.out);
}

std::unique_ptr<SampleLog> OpenLiveLog(const LiveSetup& setup, const RecordingRun& recording) {
  PrepareOutputFolders(setup);
  std::unique_ptr<SampleLog> log;
  try {
    log = std::make_unique<SampleLog>(setup.db, setup.meta, recording);
  } catch (const std::runtime_error& e) {
    throw config::ConfigError("--db", "", e.what());
  }
  if (log->run().id > 1) {
    spdlog::info(
        "{} exists: recording run {} after its earlier runs, which stay (--overwrite "
        "replaces the file)",
        setup.db, log->run().id);
  }
  return log;
}

}  // namespace neurodmc::monitor
