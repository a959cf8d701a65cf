#include "tools/monitor/hmi/http_address.h"

#include <stdexcept>

namespace neurodmc::monitor::hmi {

HttpAddress ParseHttpAddress(const std::string& text) {
  HttpAddress address;
  const std::size_t colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
  if (colon != std::string::npos) address.host = text.substr(0, colon);
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--http '" + text + "': " + why +
                                 " (give [ADDR:]PORT, e.g. 8080 or 0.0.0.0:8080)");
  };
  if (address.host.empty()) throw bad("the address is empty");
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos)
    throw bad("the port is not a number");
  address.port = std::stoi(port);
  if (address.port > 65535) throw bad("the port is above 65535");
  return address;
}

}  // namespace neurodmc::monitor::hmi
