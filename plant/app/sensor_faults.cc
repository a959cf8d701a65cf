#include "plant/app/sensor_faults.h"

#include <limits>
#include <sstream>

#include "tools/config/config_node.h"

namespace neurodmc::plant {
namespace {

[[noreturn]] void Refuse(const std::string& spec, const std::string& reason) {
  throw config::ConfigError("--bad-reading", spec, reason);
}

long ParseSample(const std::string& spec, const std::string& text) {
  std::size_t used = 0;
  long value = -1;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < 0) {
    Refuse(spec, "'" + text + "' is not a sample number ≥ 0");
  }
  return value;
}

}  // namespace

SensorFaults::SensorFaults(const std::vector<std::string>& specs,
                           const std::vector<std::string>& output_names) {
  for (const std::string& spec : specs) {
    std::vector<std::string> parts;
    std::stringstream in(spec);
    for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
    if (parts.size() != 3) Refuse(spec, "expected CV:FROM:TO (e.g. x_B:300:330)");
    Fault fault;
    fault.cv = -1;
    for (std::size_t i = 0; i < output_names.size(); ++i) {
      if (output_names[i] == parts[0] || std::to_string(i + 1) == parts[0]) {
        fault.cv = static_cast<int>(i);
      }
    }
    if (fault.cv < 0) {
      std::string known;
      for (const std::string& name : output_names) known += (known.empty() ? "" : ", ") + name;
      Refuse(spec, "no CV '" + parts[0] + "' (the plant's CVs: " + known + ", or 1 to " +
                       std::to_string(output_names.size()) + ")");
    }
    fault.from = ParseSample(spec, parts[1]);
    fault.to = ParseSample(spec, parts[2]);
    if (fault.from >= fault.to) Refuse(spec, "FROM must be below TO");
    faults_.push_back(fault);
  }
}

void SensorFaults::Apply(long k, Eigen::VectorXd* measurement) const {
  for (const Fault& fault : faults_) {
    if (k >= fault.from && k < fault.to && fault.cv < measurement->size()) {
      (*measurement)[fault.cv] = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

}  // namespace neurodmc::plant
