#pragma once

// Making a keystore (its CA and the signed governance) and adding identities to it (one
// enclave folder per process: key, certificate, signed permissions). Options are explicit
// so that tests can make an expired certificate or a second CA.

#include <filesystem>
#include <string>

#include "tools/keystore/governance_xml.h"
#include "tools/keystore/validity.h"

namespace neurodmc::keystore {

struct KeystoreOptions {
  Validity validity = ValidityFromNow(3650);  ///< the CA's
  Protection protection = Protection::kFull;  ///< what the governance encrypts
};

/// Creates the CA (private/ca.key.pem, public/ca.cert.pem) and governance.xml in
/// @p keystore (made if missing). @throws KeystoreRefusal if it already holds a CA;
/// std::runtime_error on a failure.
void CreateKeystore(const std::filesystem::path& keystore, const KeystoreOptions& options = {});

struct IdentityOptions {
  std::string name;  ///< the enclave's folder and the certificate's CN: [A-Za-z0-9_.-]+
  std::string role;  ///< a role of roles.h
  Validity validity = ValidityFromNow(365);
  bool force = false;  ///< replace an existing enclave of that name
  /// For a Cyclone DDS participant: its subject makes it request every handshake with the
  /// Fast DDS participants, the only order in which the two vendors' handshakes complete
  /// (handshake_order.h).
  bool cyclone = false;
  /// A loop to narrow the permissions to: always refused (kLoopNarrowingRefusal), since
  /// DDS Security cannot grant by key.
  std::string loop;
};

/// Why permissions cannot be narrowed to one loop.
extern const char* const kLoopNarrowingRefusal;

/// Creates the enclave keystore/NAME/ and returns its path. The folder is written beside
/// and renamed into place, so a failure never leaves half an enclave.
/// @throws KeystoreRefusal for a loop, a bad name or role, an existing enclave (without force), a
/// validity that outlasts the CA, or no CA; std::runtime_error on a failure.
std::filesystem::path AddIdentity(const std::filesystem::path& keystore,
                                  const IdentityOptions& options);

/// @p text signed by the keystore's CA as S/MIME (what governance.p7s and permissions.p7s
/// hold). @throws std::runtime_error.
std::string SignWithKeystoreCa(const std::filesystem::path& keystore, const std::string& text);

/// @throws KeystoreRefusal unless @p name is a usable enclave name.
void RequireEnclaveName(const std::string& name);

/// The O= of every subject: an identity's RFC 2253 subject is "CN=NAME,OU=ROLE,O=neurodmc".
inline constexpr char kOrganization[] = "neurodmc";

}  // namespace neurodmc::keystore
