#include "tools/keystore/throwaway_keystore.h"

#include <system_error>
#include <utility>

#include "tools/keystore/keystore.h"

namespace neurodmc::keystore {

void MakeFreshKeystore(const std::filesystem::path& keystore,
                       const std::vector<Identity>& identities) {
  std::error_code ignored;
  std::filesystem::remove_all(keystore, ignored);
  CreateKeystore(keystore);
  for (const Identity& identity : identities) {
    IdentityOptions options;
    options.name = identity.name;
    options.role = identity.role;
    AddIdentity(keystore, options);
  }
}

ThrowawayKeystore::ThrowawayKeystore(std::filesystem::path keystore,
                                     const std::vector<Identity>& identities)
    : keystore_(std::move(keystore)) {
  MakeFreshKeystore(keystore_, identities);
}

ThrowawayKeystore::~ThrowawayKeystore() {
  std::error_code ignored;
  std::filesystem::remove_all(keystore_, ignored);
}

}  // namespace neurodmc::keystore
