#include "controller/app/loop_spec.h"

#include <algorithm>

#include "tools/config/config_node.h"

namespace neurodmc::controller {

std::vector<LoopSpec> ParseLoopSpecs(const std::vector<std::string>& loops,
                                     const std::string& loop_id, const std::string& config,
                                     const std::vector<std::string>& per_loop_files) {
  std::vector<LoopSpec> specs;
  for (const std::string& loop : loops) {
    const auto equals = loop.find('=');
    specs.push_back(
        {loop.substr(0, equals), equals == std::string::npos ? config : loop.substr(equals + 1)});
  }
  if (specs.empty()) specs.push_back({loop_id, config});
  for (const LoopSpec& spec : specs) {
    const std::string& id = spec.loop_id;
    if (id.empty() || id.size() > 64) {
      throw config::ConfigError("--loop", id, "a loop id has 1 to 64 characters");
    }
    if (spec.scenario.empty()) {
      throw config::ConfigError("--config", id, "loop '" + id + "' has no scenario");
    }
    if (std::count_if(specs.begin(), specs.end(),
                      [&](const LoopSpec& s) { return s.loop_id == id; }) > 1) {
      throw config::ConfigError("--loop", id, "loop '" + id + "' is given twice");
    }
  }
  for (const std::string& path : per_loop_files) {
    if (specs.size() > 1 && !path.empty() && path.find("{loop}") == std::string::npos) {
      throw config::ConfigError(path, "", "several loops need '{loop}' in the weight file name");
    }
  }
  return specs;
}

std::string ForLoop(std::string path, const std::string& loop_id) {
  const std::string placeholder = "{loop}";
  for (auto at = path.find(placeholder); at != std::string::npos;
       at = path.find(placeholder, at + loop_id.size())) {
    path.replace(at, placeholder.size(), loop_id);
  }
  return path;
}

}  // namespace neurodmc::controller
