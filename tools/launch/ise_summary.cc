#include "tools/launch/ise_summary.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace neurodmc::launch {

std::string IseSummary(const std::string& summary_json, const std::string& loop_id) {
  std::ostringstream text;
  std::ifstream in(summary_json);
  if (!in) {
    text << "no summary at " << std::filesystem::path(summary_json) << "\n";
    return text.str();
  }
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.contains("ise_per_cycle")) return {};
  text << "\nISE per cycle (loop '" << loop_id << "'):\n";
  int cycle = 1;
  for (const auto& ise : summary["ise_per_cycle"]) {
    double total = 0.0;
    text << "  cycle " << cycle++ << ":";
    for (double v : ise) {
      text << " " << v;
      total += v;
    }
    text << "   (total " << total << ")\n";
  }
  return text.str();
}

}  // namespace neurodmc::launch
