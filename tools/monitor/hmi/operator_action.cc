#include "tools/monitor/hmi/operator_action.h"

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

namespace neurodmc::monitor::hmi {

namespace {

using Json = nlohmann::json;

constexpr std::array<std::pair<std::string_view, neurodmc::CommandKind>, 6> kCommands{{
    {"LEARNING_ON", neurodmc::LEARNING_ON},
    {"LEARNING_OFF", neurodmc::LEARNING_OFF},
    {"RESET_WEIGHTS", neurodmc::RESET_WEIGHTS},
    {"SAVE_WEIGHTS", neurodmc::SAVE_WEIGHTS},
    {"AUTO", neurodmc::AUTO},
    {"MANUAL", neurodmc::MANUAL},
}};

Json ParseObject(const std::string& body) {
  Json j = Json::parse(body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw std::invalid_argument("the request body is not a JSON object");
  }
  return j;
}

}  // namespace

Eigen::VectorXd ParseSetPointRequest(const std::string& body, int num_outputs) {
  const Json j = ParseObject(body);
  const auto values = j.find("values");
  if (values == j.end() || !values->is_array()) {
    throw std::invalid_argument("a set point needs \"values\": [one number per CV]");
  }
  if (static_cast<int>(values->size()) != num_outputs) {
    throw std::invalid_argument("a set point needs " + std::to_string(num_outputs) +
                                " values (one per CV), not " + std::to_string(values->size()));
  }
  Eigen::VectorXd r(num_outputs);
  for (int i = 0; i < num_outputs; ++i) {
    const Json& v = (*values)[static_cast<std::size_t>(i)];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      throw std::invalid_argument("set point " + std::to_string(i + 1) +
                                  " is not a finite number: " + v.dump());
    }
    r[i] = v.get<double>();
  }
  return r;
}

neurodmc::CommandKind ParseCommandRequest(const std::string& body) {
  const Json j = ParseObject(body);
  if (j.contains("argument")) {
    throw std::invalid_argument(
        "the page sends no argument: SAVE_WEIGHTS writes the controller's own checkpoint file");
  }
  const auto command = j.find("command");
  if (command == j.end() || !command->is_string()) {
    throw std::invalid_argument("a command needs \"command\": \"LEARNING_OFF\" or another kind");
  }
  for (const auto& [name, kind] : kCommands) {
    if (*command == name) return kind;
  }
  throw std::invalid_argument("unknown command " + command->dump() +
                              " (LEARNING_ON, LEARNING_OFF, AUTO, MANUAL, RESET_WEIGHTS, "
                              "SAVE_WEIGHTS)");
}

std::string_view CommandName(neurodmc::CommandKind kind) {
  for (const auto& [name, each] : kCommands) {
    if (each == kind) return name;
  }
  return "UNKNOWN";
}

}  // namespace neurodmc::monitor::hmi
