#pragma once

#include <string>
#include <vector>

namespace neurodmc::controller {

/// One loop a controller process serves: its id and its scenario file.
struct LoopSpec {
  std::string loop_id;
  std::string scenario;
};

/// The loops from the command line: each --loop is ID or ID=SCENARIO (default scenario:
/// @p config); without any, the one loop @p loop_id on @p config. @p per_loop_files (the
/// weight and checkpoint files) need "{loop}" in their names when there are several loops.
/// @throws config::ConfigError for an id that is empty or longer than the wire's 64
/// characters, a loop without a scenario, an id given twice, or a shared file name.
std::vector<LoopSpec> ParseLoopSpecs(const std::vector<std::string>& loops,
                                     const std::string& loop_id, const std::string& config,
                                     const std::vector<std::string>& per_loop_files);

/// @p path with every "{loop}" replaced by @p loop_id, so that loops keep their own files.
std::string ForLoop(std::string path, const std::string& loop_id);

}  // namespace neurodmc::controller
