#pragma once

// What each kind of neurodmc process may publish and subscribe to: the one table that
// `neurodmc-keystore add` grants from and `check` compares against. It follows what the
// processes actually create (a plant publishes its scenario's set points; a hot-standby
// controller reads the other controller's status).

#include <optional>
#include <string>
#include <vector>

namespace neurodmc::keystore {

struct Role {
  const char* name;
  const char* what;  ///< the process, for --help
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// Every role, in the order --help lists them.
const std::vector<Role>& Roles();

/// The role named @p name, or nothing.
std::optional<Role> FindRole(const std::string& name);

/// "plant|controller|...": the names, for messages.
std::string RoleNames(const char* separator = "|");

/// The table as text, one role a line: "plant  pub: ...  sub: ...".
std::string RoleTable();

/// The role whose grants are exactly @p publish and @p subscribe (any order), or nothing.
std::optional<Role> RoleOfGrants(std::vector<std::string> publish,
                                 std::vector<std::string> subscribe);

}  // namespace neurodmc::keystore
