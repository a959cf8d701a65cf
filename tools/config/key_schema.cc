#include "tools/config/key_schema.h"

#include <algorithm>
#include <sstream>

#include "common/config_error.h"

namespace neurodmc::config {
namespace {

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of two
// neighbours ("supression" → "suppression" is 1, "lerner" → "learner" is 1).
std::size_t EditDistance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::vector<std::string> NamesOf(const KeySpec& spec) {
  std::vector<std::string> names;
  for (const KeySpec& key : spec.keys) names.push_back(key.name);
  return names;
}

std::string UnknownKeyReason(const std::string& key, const KeySpec& parent) {
  const std::vector<std::string> known = NamesOf(parent);
  const std::string nearest = NearestKey(key, known);
  if (!nearest.empty()) return "unknown key (did you mean '" + nearest + "'?)";
  std::string list;
  for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
  return "unknown key (the keys here are " + list + ")";
}

void CheckNode(const YAML::Node& node, const KeySpec& spec, const std::string& file,
               const std::string& path) {
  if (spec.keys.empty()) return;  // a value: its reader checks its type and range
  if (node.IsSequence()) {
    // A list of maps: every entry has the spec's keys.
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckNode(node[i], spec, file, path + "[" + std::to_string(i) + "]");
    }
    return;
  }
  if (!node.IsMap()) return;  // the reader says what it expected instead
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    const std::string key_path = path.empty() ? key : path + "." + key;
    const auto known = std::find_if(spec.keys.begin(), spec.keys.end(),
                                    [&](const KeySpec& k) { return k.name == key; });
    if (known == spec.keys.end()) throw ConfigError(file, key_path, UnknownKeyReason(key, spec));
    CheckNode(entry.second, *known, file, key_path);
  }
}

// Markdown cells may not hold a '|' or a line break.
std::string Cell(const std::string& text) {
  std::string cell;
  for (const char c : text) {
    if (c == '|') {
      cell += "\\|";
    } else if (c == '\n') {
      cell += ' ';
    } else {
      cell += c;
    }
  }
  return cell;
}

void WriteTables(const KeySpec& spec, const std::string& path, std::ostringstream& out) {
  if (spec.keys.empty()) return;
  out << "\n### `" << (path.empty() ? "(top level)" : path) << "`\n\n";
  if (!spec.meaning.empty() && !path.empty()) out << Cell(spec.meaning) << "\n\n";
  out << "| key | type | unit | default | meaning |\n|---|---|---|---|---|\n";
  for (const KeySpec& key : spec.keys) {
    out << "| `" << key.name << "` | " << Cell(key.type) << " | " << Cell(key.unit) << " | "
        << Cell(key.default_value) << " | " << Cell(key.meaning) << " |\n";
  }
  for (const KeySpec& key : spec.keys) {
    WriteTables(key, path.empty() ? key.name : path + "." + key.name, out);
  }
}

}  // namespace

void CheckKnownKeys(const YAML::Node& node, const KeySpec& schema, const std::string& file) {
  CheckNode(node, schema, file, "");
}

std::string NearestKey(const std::string& unknown, const std::vector<std::string>& known) {
  const std::size_t limit = std::max<std::size_t>(2, unknown.size() / 3);
  std::string nearest;
  std::size_t best = limit + 1;
  for (const std::string& name : known) {
    const std::size_t distance = EditDistance(unknown, name);
    if (distance < best) {
      best = distance;
      nearest = name;
    }
  }
  return nearest;
}

std::string KeyReferenceMarkdown(const KeySpec& schema) {
  std::ostringstream out;
  out << "## " << schema.name << "\n\n" << schema.meaning << "\n";
  WriteTables(schema, "", out);
  return out.str();
}

}  // namespace neurodmc::config
