#include "tools/monitor/log_meta.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tools/monitor/vector_text.h"

namespace neurodmc::monitor {

std::map<std::string, std::string> LogMeta::ToRows() const {
  return {
      {"schema_version", std::to_string(kSampleLogSchemaVersion)},
      {"tool", "neurodmc-monitor"},
      {"domain", std::to_string(domain)},
      {"loop_id", loop_id},
      {"all_loops", all_loops ? "1" : "0"},
      {"num_outputs", std::to_string(shape.num_outputs)},
      {"num_inputs", std::to_string(shape.num_inputs)},
      {"num_disturbances", std::to_string(shape.num_disturbances)},
      {"sample_time", FormatExact(shape.sample_time)},
      {"cycle_samples", std::to_string(shape.cycle_samples)},
      {"outputs", nlohmann::json(names.outputs).dump()},
      {"inputs", nlohmann::json(names.inputs).dump()},
      {"disturbances", nlohmann::json(names.disturbances).dump()},
      {"output_units", nlohmann::json(units.outputs).dump()},
      {"input_units", nlohmann::json(units.inputs).dump()},
      {"disturbance_units", nlohmann::json(units.disturbances).dump()},
      {"time_unit", time_unit},
      {"config", config},
      {"started_at", started_at},
  };
}

LogMeta LogMeta::FromRows(const std::map<std::string, std::string>& rows) {
  auto get = [&](const std::string& key) -> const std::string& {
    const auto it = rows.find(key);
    if (it == rows.end()) throw std::runtime_error("meta key '" + key + "' is missing");
    return it->second;
  };
  auto get_int = [&](const std::string& key) {
    try {
      return std::stoi(get(key));
    } catch (const std::logic_error&) {
      throw std::runtime_error("meta key '" + key + "' is not an integer: '" + get(key) + "'");
    }
  };
  auto get_names = [&](const std::string& key) {
    try {
      return nlohmann::json::parse(get(key)).get<std::vector<std::string>>();
    } catch (const nlohmann::json::exception&) {
      throw std::runtime_error("meta key '" + key + "' is not a list of names: '" + get(key) + "'");
    }
  };
  // Version 1 differs only in having no run table (log_runs.h reads it as one run), version 2
  // in having no readback columns (log_added_columns.h).
  const int version = get_int("schema_version");
  if (version < 1 || version > kSampleLogSchemaVersion) {
    throw std::runtime_error("schema version " + get("schema_version") +
                             ", this build reads 1 to " + std::to_string(kSampleLogSchemaVersion));
  }
  LogMeta meta;
  meta.domain = get_int("domain");
  meta.loop_id = get("loop_id");
  meta.all_loops = get("all_loops") == "1";
  meta.shape.num_outputs = get_int("num_outputs");
  meta.shape.num_inputs = get_int("num_inputs");
  meta.shape.num_disturbances = get_int("num_disturbances");
  meta.shape.sample_time = std::strtod(get("sample_time").c_str(), nullptr);
  meta.shape.cycle_samples = get_int("cycle_samples");
  meta.names.outputs = get_names("outputs");
  meta.names.inputs = get_names("inputs");
  meta.names.disturbances = get_names("disturbances");
  // The units came later than version 5 without changing what it reads: optional.
  auto get_units = [&](const std::string& key) {
    return rows.count(key) ? get_names(key) : std::vector<std::string>();
  };
  meta.units.outputs = get_units("output_units");
  meta.units.inputs = get_units("input_units");
  meta.units.disturbances = get_units("disturbance_units");
  meta.time_unit = get("time_unit");
  meta.config = get("config");
  meta.started_at = get("started_at");
  return meta;
}

std::string NowIso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buffer, static_cast<int>(ms.count()));
  return out;
}

}  // namespace neurodmc::monitor
