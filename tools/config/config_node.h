#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/config_error.h"

namespace neurodmc::config {

/// A YAML node that knows its file and its dotted key path, so that every error can say
/// where it is. Reading a value checks its type, range and finiteness.
class ConfigNode {
 public:
  /// @throws ConfigError when the file is missing or is not valid YAML.
  static ConfigNode LoadFile(const std::string& path);

  ConfigNode(YAML::Node node, std::string file, std::string key)
      : node_(std::move(node)), file_(std::move(file)), key_(std::move(key)) {}

  /// The child `name`; @throws ConfigError when it is missing.
  ConfigNode operator[](const std::string& name) const;
  bool Has(const std::string& name) const;
  /// Element i of a sequence.
  ConfigNode At(std::size_t i) const;
  std::size_t size() const;
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsMap() const { return node_.IsMap(); }

  double AsDouble() const;
  double AsPositiveDouble() const;
  double AsNonNegativeDouble() const;
  int AsInt() const;
  int AsPositiveInt() const;
  bool AsBool() const;
  std::string AsString() const;
  std::uint64_t AsSeed() const;
  /// A sequence of numbers, of `expected_size` entries when that is ≥ 0.
  Eigen::VectorXd AsVector(int expected_size = -1) const;
  std::vector<int> AsIntVector() const;

  /// `name` if present, else the fallback.
  double GetDouble(const std::string& name, double fallback) const;
  int GetInt(const std::string& name, int fallback) const;
  bool GetBool(const std::string& name, bool fallback) const;

  /// A path in the file, resolved against the file's folder when relative.
  std::string AsPath() const;

  [[noreturn]] void Fail(const std::string& reason) const;
  const std::string& file() const { return file_; }
  const YAML::Node& yaml() const { return node_; }
  const std::string& key() const { return key_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string key_;
};

}  // namespace neurodmc::config
