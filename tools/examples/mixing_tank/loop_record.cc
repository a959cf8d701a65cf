#include "loop_record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mixing_tank {

void LoopRecord::Add(const std::array<double, 2>& setpoint, const std::array<double, 2>& measured) {
  for (std::size_t i = 0; i < 2; ++i) {
    const double error = setpoint[i] - measured[i];
    current_.ise[i] += sample_time_ * error * error;
    current_.mean_abs_error[i] += std::abs(error);  // a sum until the cycle is complete
    current_.max_abs_error[i] = std::max(current_.max_abs_error[i], std::abs(error));
  }
  if (++current_.samples == cycle_samples_) {
    for (double& sum : current_.mean_abs_error) sum /= cycle_samples_;
    cycles_.push_back(current_);
    current_ = CycleRecord{};
  }
}

namespace {

// JSON by hand: the example keeps to Fast DDS and the standard library.
std::string Number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<double>::max_digits10) << x;
  return out.str();
}

std::string Pair(const std::array<double, 2>& v) {
  return "[" + Number(v[0]) + ", " + Number(v[1]) + "]";
}

template <class Get>
std::string PerCycle(const std::vector<CycleRecord>& cycles, Get get) {
  std::string text = "[";
  for (std::size_t c = 0; c < cycles.size(); ++c) text += (c ? ", " : "") + Pair(get(cycles[c]));
  return text + "]";
}

std::string Quoted(const std::string& s) {
  std::string text = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') text += '\\';
    text += ch;
  }
  return text + "\"";
}

}  // namespace

void WriteSummary(const std::string& path, const RunFacts& facts, const LoopRecord& record) {
  const auto& cycles = record.cycles();
  std::ostringstream json;
  json << "{\n"
       << "  \"plant\": \"mixing-tank\",\n"
       << "  \"loop_id\": " << Quoted(facts.loop_id) << ",\n"
       << "  \"pattern\": " << Quoted(facts.pattern) << ",\n"
       << "  \"open_loop\": " << (facts.open_loop ? "true" : "false") << ",\n"
       << "  \"cvs\": [\"level_m\", \"temperature_c\"],\n"
       << "  \"mvs\": [\"hot_flow_l_per_min\", \"cold_flow_l_per_min\"],\n"
       << "  \"sample_time_min\": " << Number(facts.sample_time_min) << ",\n"
       << "  \"time_scale\": " << Number(facts.time_scale) << ",\n"
       << "  \"cycle_samples\": " << facts.cycle_samples << ",\n"
       << "  \"samples\": " << facts.samples << ",\n"
       << "  \"setpoint\": " << Pair(facts.setpoint) << ",\n"
       << "  \"ise_per_cycle\": " << PerCycle(cycles, [](const CycleRecord& c) { return c.ise; })
       << ",\n"
       << "  \"mean_abs_error_per_cycle\": "
       << PerCycle(cycles, [](const CycleRecord& c) { return c.mean_abs_error; }) << ",\n"
       << "  \"max_abs_error_per_cycle\": "
       << PerCycle(cycles, [](const CycleRecord& c) { return c.max_abs_error; }) << ",\n"
       << "  \"late_controls\": " << facts.late_controls << ",\n"
       << "  \"missing_controls\": " << facts.missing_controls << ",\n"
       << "  \"malformed_controls\": " << facts.malformed_controls << ",\n"
       << "  \"clamped_controls\": " << facts.clamped_controls << ",\n"
       << "  \"final_measured\": " << Pair(facts.final_measured) << ",\n"
       << "  \"final_flows\": " << Pair(facts.final_flows) << "\n"
       << "}\n";
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << json.str();
    if (!out.flush()) throw std::runtime_error("cannot write the summary to " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + temporary + " to " + path);
  }
}

}  // namespace mixing_tank
