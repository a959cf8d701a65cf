#include "tools/keystore/throwaway_keystore.h"

#include <system_error>
#include <utility>

#include "tools/keystore/keystore.h"

namespace neurodmc::keystore {

void MakeFreshKeystore(const std::filesystem::path& keystore,
                       const std::vector<Identity>& identities, Protection protection) {
  std::error_code ignored;
  std::filesystem::remove_all(keystore, ignored);
  KeystoreOptions options;
  options.protection = protection;
  CreateKeystore(keystore, options);
  for (const Identity& identity : identities) {
    IdentityOptions identity_options;
    identity_options.name = identity.name;
    identity_options.role = identity.role;
    AddIdentity(keystore, identity_options);
  }
}

ThrowawayKeystore::ThrowawayKeystore(std::filesystem::path keystore,
                                     const std::vector<Identity>& identities, Protection protection)
    : keystore_(std::move(keystore)) {
  MakeFreshKeystore(keystore_, identities, protection);
}

ThrowawayKeystore::~ThrowawayKeystore() {
  std::error_code ignored;
  std::filesystem::remove_all(keystore_, ignored);
}

}  // namespace neurodmc::keystore
