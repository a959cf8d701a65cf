#include "tools/keystore/roles.h"

#include <algorithm>

#include "idl/topics.h"

namespace neurodmc::keystore {

namespace {

namespace dds = neurodmc::dds;

std::string Join(const std::vector<std::string>& items, const char* separator) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
  return text;
}

std::vector<std::string> Sorted(std::vector<std::string> items) {
  std::sort(items.begin(), items.end());
  items.erase(std::unique(items.begin(), items.end()), items.end());
  return items;
}

}  // namespace

const std::vector<Role>& Roles() {
  static const std::vector<Role> kRoles = {
      {"plant",
       "neurodmc-plant",
       {dds::kMeasurementTopic, dds::kDisturbanceTopic, dds::kSetPointTopic},
       {dds::kControlActionTopic, dds::kSetPointTopic}},
      {"controller",
       "neurodmc-controller",
       {dds::kControlActionTopic, dds::kControllerStatusTopic},
       {dds::kMeasurementTopic, dds::kDisturbanceTopic, dds::kSetPointTopic,
        dds::kOperatorCommandTopic, dds::kControllerStatusTopic}},
      {"monitor",
       "neurodmc-monitor",
       {},
       {dds::kMeasurementTopic, dds::kDisturbanceTopic, dds::kControlActionTopic,
        dds::kControllerStatusTopic, dds::kSetPointTopic, dds::kOperatorCommandTopic}},
      {"operator",
       "an operator's console",
       {dds::kSetPointTopic, dds::kOperatorCommandTopic},
       {dds::kMeasurementTopic, dds::kDisturbanceTopic, dds::kControlActionTopic,
        dds::kControllerStatusTopic, dds::kSetPointTopic}},
      {"steptest",
       "neurodmc-steptest",
       {dds::kControlActionTopic},
       {dds::kMeasurementTopic, dds::kDisturbanceTopic}},
      {"replay",
       "neurodmc-replay",
       {dds::kMeasurementTopic, dds::kDisturbanceTopic, dds::kSetPointTopic},
       {dds::kControlActionTopic, dds::kControllerStatusTopic}},
      // It forwards every topic both ways between the loop's processes, faults and all:
      // an identity for a test bench, never for a plant's network.
      {"relay",
       "neurodmc-relay, on a test bench",
       {dds::kMeasurementTopic, dds::kDisturbanceTopic, dds::kControlActionTopic,
        dds::kControllerStatusTopic, dds::kSetPointTopic, dds::kOperatorCommandTopic},
       {dds::kMeasurementTopic, dds::kDisturbanceTopic, dds::kControlActionTopic,
        dds::kControllerStatusTopic, dds::kSetPointTopic, dds::kOperatorCommandTopic}},
  };
  return kRoles;
}

std::optional<Role> FindRole(const std::string& name) {
  for (const Role& role : Roles()) {
    if (name == role.name) return role;
  }
  return std::nullopt;
}

std::string RoleNames(const char* separator) {
  std::vector<std::string> names;
  for (const Role& role : Roles()) names.emplace_back(role.name);
  return Join(names, separator);
}

std::string RoleTable() {
  std::string text;
  for (const Role& role : Roles()) {
    text += std::string("  ") + role.name + " (" + role.what + ")\n" +
            "      pub: " + (role.publish.empty() ? "-" : Join(role.publish, ", ")) + "\n" +
            "      sub: " + (role.subscribe.empty() ? "-" : Join(role.subscribe, ", ")) + "\n";
  }
  return text;
}

std::optional<Role> RoleOfGrants(std::vector<std::string> publish,
                                 std::vector<std::string> subscribe) {
  publish = Sorted(std::move(publish));
  subscribe = Sorted(std::move(subscribe));
  for (const Role& role : Roles()) {
    if (Sorted(role.publish) == publish && Sorted(role.subscribe) == subscribe) return role;
  }
  return std::nullopt;
}

}  // namespace neurodmc::keystore
