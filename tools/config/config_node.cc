#include "tools/config/config_node.h"

#include <cmath>
#include <filesystem>
#include <ios>
#include <limits>

namespace neurodmc::config {

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  // A folder opens, and then fails to read with an exception of the stream's own (found by
  // tests/fuzz: `plant: ../../plant/models/`): said as the mistake it is.
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw ConfigError(path, "", "is a folder, not a file");
  }
  try {
    return ConfigNode(YAML::LoadFile(path), path, "");
  } catch (const YAML::BadFile&) {
    throw ConfigError(path, "", "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "",
                      "not valid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const std::ios_base::failure& e) {
    throw ConfigError(path, "", std::string("cannot read the file: ") + e.what());
  }
}

void ConfigNode::Fail(const std::string& reason) const { throw ConfigError(file_, key_, reason); }

ConfigNode ConfigNode::operator[](const std::string& name) const {
  const std::string child_key = key_.empty() ? name : key_ + "." + name;
  if (!node_.IsMap()) throw ConfigError(file_, key_.empty() ? name : key_, "expected a mapping");
  const YAML::Node child = node_[name];
  if (!child.IsDefined() || child.IsNull()) throw ConfigError(file_, child_key, "missing");
  return ConfigNode(child, file_, child_key);
}

bool ConfigNode::Has(const std::string& name) const {
  return node_.IsMap() && node_[name].IsDefined() && !node_[name].IsNull();
}

ConfigNode ConfigNode::At(std::size_t i) const {
  if (!node_.IsSequence()) Fail("expected a sequence");
  if (i >= node_.size()) Fail("has no entry " + std::to_string(i));
  return ConfigNode(node_[i], file_, key_ + "[" + std::to_string(i) + "]");
}

std::size_t ConfigNode::size() const {
  if (!node_.IsSequence()) Fail("expected a sequence");
  return node_.size();
}

double ConfigNode::AsDouble() const {
  if (!node_.IsScalar()) Fail("expected a number");
  double value = 0.0;
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    Fail("expected a number, got '" + node_.Scalar() + "'");
  }
  if (!std::isfinite(value)) Fail("must be finite, got " + node_.Scalar());
  return value;
}

double ConfigNode::AsPositiveDouble() const {
  const double value = AsDouble();
  if (value <= 0.0) Fail("must be > 0, got " + node_.Scalar());
  return value;
}

double ConfigNode::AsNonNegativeDouble() const {
  const double value = AsDouble();
  if (value < 0.0) Fail("must be ≥ 0, got " + node_.Scalar());
  return value;
}

int ConfigNode::AsInt() const {
  if (!node_.IsScalar()) Fail("expected an integer");
  try {
    return node_.as<int>();
  } catch (const YAML::Exception&) {
    Fail("expected an integer, got '" + node_.Scalar() + "'");
  }
}

int ConfigNode::AsPositiveInt() const {
  const int value = AsInt();
  if (value < 1) Fail("must be a positive integer, got " + node_.Scalar());
  return value;
}

bool ConfigNode::AsBool() const {
  if (!node_.IsScalar()) Fail("expected true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    Fail("expected true or false, got '" + node_.Scalar() + "'");
  }
}

std::string ConfigNode::AsString() const {
  if (!node_.IsScalar()) Fail("expected a string");
  return node_.Scalar();
}

std::uint64_t ConfigNode::AsSeed() const {
  if (!node_.IsScalar()) Fail("expected a non-negative integer seed");
  try {
    return node_.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    Fail("expected a non-negative integer seed, got '" + node_.Scalar() + "'");
  }
}

Eigen::VectorXd ConfigNode::AsVector(int expected_size) const {
  if (!node_.IsSequence()) Fail("expected a list of numbers");
  if (expected_size >= 0 && static_cast<int>(node_.size()) != expected_size) {
    Fail("expected " + std::to_string(expected_size) + " entries, got " +
         std::to_string(node_.size()));
  }
  Eigen::VectorXd values(static_cast<Eigen::Index>(node_.size()));
  for (std::size_t i = 0; i < node_.size(); ++i)
    values(static_cast<Eigen::Index>(i)) = At(i).AsDouble();
  return values;
}

std::vector<int> ConfigNode::AsIntVector() const {
  std::vector<int> values;
  for (std::size_t i = 0; i < size(); ++i) values.push_back(At(i).AsInt());
  return values;
}

double ConfigNode::GetDouble(const std::string& name, double fallback) const {
  return Has(name) ? (*this)[name].AsDouble() : fallback;
}
int ConfigNode::GetInt(const std::string& name, int fallback) const {
  return Has(name) ? (*this)[name].AsInt() : fallback;
}
bool ConfigNode::GetBool(const std::string& name, bool fallback) const {
  return Has(name) ? (*this)[name].AsBool() : fallback;
}

std::string ConfigNode::AsPath() const {
  const std::filesystem::path path(AsString());
  if (path.is_absolute()) return path.string();
  return (std::filesystem::path(file_).parent_path() / path).lexically_normal().string();
}

}  // namespace neurodmc::config
