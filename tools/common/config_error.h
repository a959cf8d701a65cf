#pragma once

#include <stdexcept>
#include <string>

namespace neurodmc::config {

/// A configuration mistake: which file, which key, and why. Every process stops on it with
/// that message (exit code 2), before anything else is set up. It lives in neurodmc_common so
/// that the plant's and the controller's configuration, and the process support that turns
/// it into the exit code, all see one type without depending on each other.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& reason)
      : std::runtime_error(file + ": " + (key.empty() ? "" : "key '" + key + "': ") + reason) {}
};

}  // namespace neurodmc::config
