#include "tools/monitor/export_report.h"

#include <spdlog/spdlog.h>

#include <sstream>

namespace neurodmc::monitor {

std::string ExportReport(const ExportResult& result, const std::string& db) {
  std::ostringstream text;
  text << "database: " << db << "\n";
  for (const LoopExport& loop : result.loops) {
    if (loop.summary.value("runs", 1) > 1) {
      text << "run " << loop.summary["run"] << " of the " << loop.summary["runs"]
           << " in this log (--export with --run N for another)\n";
    }
    text << "loop '" << loop.loop_id << "':\n"
         << "  csv:     " << loop.trace_csv << "\n"
         << "           " << loop.ise_csv << "\n";
    for (std::size_t i = 0; i < loop.plots.size(); ++i) {
      text << (i == 0 ? "  plots:   " : "           ") << loop.plots[i] << "\n";
    }
    if (loop.plots.empty()) text << "  plots:   none\n";
    text << "  summary: " << loop.summary_json << "\n"
         << "  samples " << loop.summary["samples"] << ", rejected " << loop.summary["rejected"]
         << ", late " << loop.summary["late"] << ", held " << loop.summary["held"]
         << ", overridden " << loop.summary["overridden"] << ", " << loop.cycles.size()
         << " complete cycles of " << loop.summary["cycle_samples"] << " samples\n";
    // Never in silence: the learning warnings seen, and the scales the learner used.
    using Json = nlohmann::ordered_json;
    const Json warnings = loop.summary.value("learning_warnings", Json::object());
    const Json output_scale = loop.summary.value("network_output_scale", Json::array());
    const Json at_bound = loop.summary.value("output_at_bound_mvs", Json::array());
    std::string seen;
    for (const auto& [name, samples] : warnings.items()) {
      if (samples.get<std::uint64_t>() == 0) continue;
      seen += (seen.empty() ? "" : ", ") + name + " in " +
              std::to_string(samples.get<std::uint64_t>()) + " samples";
      if (name == "output_at_bound" && !at_bound.empty()) {
        std::string mvs;
        for (const Json& mv : at_bound) mvs += (mvs.empty() ? "" : ", ") + mv.get<std::string>();
        seen += " (MVs " + mvs + ")";
      }
    }
    const std::uint64_t rollbacks = loop.summary.value("rollbacks", std::uint64_t{0});
    const std::string rolled_back = rollbacks == 0
                                        ? std::string()
                                        : "; the learning supervisor rolled the weights back " +
                                              std::to_string(rollbacks) + " time(s)";
    if (!seen.empty()) {
      text << "  learning warnings: WARNING " << seen << rolled_back << "\n";
    } else if (!output_scale.empty()) {  // a network
      text << "  learning warnings: none" << rolled_back << "\n";
    }
    if (!output_scale.empty()) {
      text << "  network scales: output " << output_scale.dump() << ", input "
           << loop.summary.value("network_input_scale", Json::array()).dump() << "\n";
    }
    const std::size_t shown = 10;
    const std::size_t first = loop.cycles.size() > shown ? loop.cycles.size() - shown : 0;
    if (first > 0) text << "  ISE per cycle (the last " << shown << "):\n";
    for (std::size_t i = first; i < loop.cycles.size(); ++i) {
      const auto& c = loop.cycles[i];
      text << "    cycle " << c.cycle << ":";
      for (Eigen::Index j = 0; j < c.stats.ise.size(); ++j) text << " " << c.stats.ise(j);
      text << "  (total " << c.stats.Total() << ")\n";
    }
  }
  if (result.loops.size() != 1) text << "summary: " << result.summary_json << "\n";
  return text.str();
}

bool SameCycles(const std::vector<CycleResult>& a, const std::vector<CycleResult>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].cycle != b[i].cycle || a[i].stats.ise != b[i].stats.ise) return false;
  }
  return true;
}

std::vector<std::string> CheckReplayAgainstLive(const ExportResult& result, const Monitor& live) {
  std::vector<std::string> differing;
  for (const LoopExport& loop : result.loops) {
    if (!SameCycles(loop.cycles, live.Cycles(loop.loop_id))) {
      spdlog::warn("loop '{}': the ISE replayed from the log differs from the live one",
                   loop.loop_id);
      differing.push_back(loop.loop_id);
    }
  }
  return differing;
}

}  // namespace neurodmc::monitor
