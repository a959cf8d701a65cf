#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tools/keystore/governance_xml.h"

namespace neurodmc::keystore {

/// One identity of a keystore made in one go: its enclave name and its role.
struct Identity {
  std::string name;
  std::string role;
};

/// Makes a keystore at @p keystore with the CA, the governance and @p identities, replacing
/// one that is there: a run's own keys (neurodmc-launch --secure, the loop benchmark), not a
/// site's, which neurodmc-keystore init refuses to overwrite.
/// @throws std::runtime_error when a file cannot be written or a role is unknown.
void MakeFreshKeystore(const std::filesystem::path& keystore,
                       const std::vector<Identity>& identities,
                       Protection protection = Protection::kFull);

/// A keystore that lives as long as this object (MakeFreshKeystore, then removed).
class ThrowawayKeystore {
 public:
  ThrowawayKeystore(std::filesystem::path keystore, const std::vector<Identity>& identities,
                    Protection protection = Protection::kFull);
  ~ThrowawayKeystore();
  ThrowawayKeystore(const ThrowawayKeystore&) = delete;
  ThrowawayKeystore& operator=(const ThrowawayKeystore&) = delete;

  /// The enclave folder of identity @p name.
  std::string Enclave(const std::string& name) const { return (keystore_ / name).string(); }

 private:
  std::filesystem::path keystore_;
};

}  // namespace neurodmc::keystore
