#include "tools/monitor/dmc_alone_reference.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace neurodmc::monitor {

std::vector<ReferenceCycle> ReadDmcAloneReference(const std::string& summary_json,
                                                  const std::string& loop_id, int num_outputs) {
  const std::string what = "the DMC-alone summary " + summary_json;
  std::ifstream in(summary_json);
  if (!in) throw std::runtime_error(what + " cannot be read");
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(what + " is not JSON: " + e.what());
  }
  if (summary.contains("loops")) {  // an export of several loops: the one of the same id
    nlohmann::json same;
    for (const nlohmann::json& loop : summary["loops"]) {
      if (loop.value("loop_id", "") == loop_id) same = loop;
    }
    if (same.is_null()) throw std::runtime_error(what + " has no loop '" + loop_id + "'");
    summary = same;
  }
  const nlohmann::json numbers = summary.value("cycles", nlohmann::json::array());
  const nlohmann::json ise = summary.value("ise_per_cycle", nlohmann::json::array());
  if (numbers.size() != ise.size()) {
    throw std::runtime_error(what + ": 'cycles' and 'ise_per_cycle' differ in length");
  }
  std::vector<ReferenceCycle> cycles;
  for (std::size_t c = 0; c < ise.size(); ++c) {
    if (static_cast<int>(ise[c].size()) != num_outputs) {
      throw std::runtime_error(what + ": cycle " + numbers[c].dump() + " has " +
                               std::to_string(ise[c].size()) + " ISE values, this loop " +
                               std::to_string(num_outputs) + " CVs");
    }
    ReferenceCycle cycle{numbers[c].get<int>(), Eigen::VectorXd(num_outputs)};
    for (int i = 0; i < num_outputs; ++i) cycle.ise(i) = ise[c][static_cast<std::size_t>(i)];
    cycles.push_back(std::move(cycle));
  }
  return cycles;
}

}  // namespace neurodmc::monitor
