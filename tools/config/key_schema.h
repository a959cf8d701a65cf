#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace neurodmc::config {

/// One key of a configuration file: what it holds, its unit, its default and its meaning.
/// A file's schema is a tree of these; it is what an unknown key is checked against and what
/// the key reference (tools/config/KEYS.md) is generated from.
struct KeySpec {
  std::string name;
  std::string type;           ///< e.g. "number", "list of numbers", "path", "map"
  std::string unit;           ///< empty: none
  std::string default_value;  ///< "required", or what an absent key means
  std::string meaning;
  std::vector<KeySpec> keys;  ///< a map's keys, or the keys of each entry of a list of maps
};

/// @throws ConfigError naming the first key of @p node (recursively, in file order) that
///         @p schema does not know, with its dotted path, and the nearest known key at that
///         place ("did you mean 'move_suppression'?") or, when none is near, the known keys.
void CheckKnownKeys(const YAML::Node& node, const KeySpec& schema, const std::string& file);

/// The known key nearest to @p unknown by edit distance (an insertion, deletion,
/// substitution or swap of neighbours counts 1), if it is within max(2, length / 3);
/// otherwise "".
std::string NearestKey(const std::string& unknown, const std::vector<std::string>& known);

/// The schema as a Markdown reference: one table per map, rows in schema order.
std::string KeyReferenceMarkdown(const KeySpec& schema);

}  // namespace neurodmc::config
