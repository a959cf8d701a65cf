#include "tools/metrics/axis_label.h"

namespace neurodmc::metrics {

std::string WithUnit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

std::string UnitOf(const std::vector<std::string>& units, int i) {
  return i >= 0 && i < static_cast<int>(units.size()) ? units[static_cast<std::size_t>(i)] : "";
}

std::string IseUnit(const std::string& cv_unit, const std::string& time_unit) {
  if (cv_unit.empty()) return "";
  return "(" + cv_unit + ")^2" + (time_unit.empty() ? "" : " " + time_unit);
}

}  // namespace neurodmc::metrics
