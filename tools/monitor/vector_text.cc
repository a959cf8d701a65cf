#include "tools/monitor/vector_text.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace neurodmc::monitor {

std::string FormatExact(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string EncodeVector(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ',';
    const double v = values[i];
    if (std::isnan(v)) {
      text += "null";
    } else if (std::isinf(v)) {
      text += v > 0 ? "1e999" : "-1e999";
    } else {
      text += FormatExact(v);
    }
  }
  return text + "]";
}

std::vector<double> DecodeVector(const std::string& text) {
  auto fail = [&] { throw std::invalid_argument("not a vector of numbers: '" + text + "'"); };
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') fail();
  std::vector<double> values;
  const std::string body = text.substr(1, text.size() - 2);
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = body.find(',', start);
    std::string token =
        body.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t first = token.find_first_not_of(" \t\r\n");
    const std::size_t last = token.find_last_not_of(" \t\r\n");
    if (first == std::string::npos) fail();
    token = token.substr(first, last - first + 1);
    if (token == "null") {
      values.push_back(std::nan(""));
    } else {
      // strtod, not from_chars: it turns 1e999 into infinity instead of refusing it.
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size()) fail();
      values.push_back(v);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

}  // namespace neurodmc::monitor
