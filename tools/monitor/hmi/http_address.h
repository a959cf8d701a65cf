#pragma once

#include <string>

namespace neurodmc::monitor::hmi {

/// Where the page listens: --http [ADDR:]PORT.
struct HttpAddress {
  std::string host = "127.0.0.1";  ///< loopback unless an address is given
  int port = 0;                    ///< 0: a free port
};

/// Parses "8080", "0.0.0.0:8080" or "127.0.0.1:0".
/// @throws std::invalid_argument naming the text when the port is not 0..65535 or the address
///         is empty.
HttpAddress ParseHttpAddress(const std::string& text);

}  // namespace neurodmc::monitor::hmi
