#include "tools/keystore/keystore.h"

#include <openssl/rand.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "tools/keystore/certificate.h"
#include "tools/keystore/enclave_layout.h"
#include "tools/keystore/governance_xml.h"
#include "tools/keystore/handshake_order.h"
#include "tools/keystore/keystore_refusal.h"
#include "tools/keystore/permissions_xml.h"
#include "tools/keystore/roles.h"
#include "tools/keystore/smime.h"
#include "tools/keystore/text_file.h"

namespace neurodmc::keystore {

namespace fs = std::filesystem;

namespace {

struct Ca {
  X509Ptr certificate;
  EvpPkeyPtr key;
};

Ca LoadCa(const fs::path& keystore) {
  const KeystorePaths paths = KeystorePathsIn(keystore);
  if (!fs::exists(paths.ca_certificate) || !fs::exists(paths.ca_private_key)) {
    throw KeystoreRefusal("no CA in " + keystore.string() + " (" + kCaCertificateFile + " and " +
                          kCaPrivateKeyFile + "); make one with: neurodmc-keystore init " +
                          keystore.string());
  }
  return {LoadCertificate(paths.ca_certificate), LoadPrivateKey(paths.ca_private_key)};
}

void CreateFolder(const fs::path& folder, fs::perms mode) {
  fs::create_directories(folder);
  fs::permissions(folder, mode);
}

// "2026-12-25 3f09a1c4": today (UTC) and 32 random bits.
std::string CaId() {
  unsigned char random[4];
  if (RAND_bytes(random, sizeof random) != 1) {
    throw std::runtime_error("no random bytes for the CA's name: " + OpenSslErrors());
  }
  char hex[9];
  std::snprintf(hex, sizeof hex, "%02x%02x%02x%02x", random[0], random[1], random[2], random[3]);
  return XmlDateTime(std::chrono::system_clock::now()).substr(0, 10) + " " + hex;
}

void RemoveQuietly(const fs::path& folder) {
  std::error_code ignored;
  fs::remove_all(folder, ignored);
}

}  // namespace

const char* const kLoopNarrowingRefusal =
    "permissions cannot be narrowed to one loop: every loop shares the same six topics, "
    "keyed by loop_id, and DDS Security grants access by topic name and partition, never by "
    "key; narrowing would need a partition per loop in the wire contract, which the neurodmc "
    "publishers do not use. Grant the role without a loop";

void RequireEnclaveName(const std::string& name) {
  const bool characters_ok =
      !name.empty() && name.find_first_not_of(
                           "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                           "0123456789_.-") == std::string::npos;
  if (!characters_ok) {
    throw KeystoreRefusal("'" + name +
                          "' is not an enclave name: use letters, digits, '_', '.' "
                          "and '-' only");
  }
  // The keystore's own folders, and names that are not a folder of their own.
  if (name == "." || name == ".." || name == "private" || name == "public") {
    throw KeystoreRefusal("'" + name + "' cannot be an enclave name: the keystore uses it");
  }
}

void CreateKeystore(const fs::path& keystore, const KeystoreOptions& options) {
  const KeystorePaths paths = KeystorePathsIn(keystore);
  if (fs::exists(paths.ca_certificate) || fs::exists(paths.ca_private_key)) {
    throw KeystoreRefusal(keystore.string() + " already has a CA (" + kCaCertificateFile +
                          "): not overwritten, since every enclave it signed would stop "
                          "working; choose another folder");
  }
  if (options.validity.not_after <= options.validity.not_before) {
    throw KeystoreRefusal("the CA's validity ends before it begins");
  }
  EvpPkeyPtr key = GenerateEcKey();
  CertificateRequest request;
  // A CA of its own name for each keystore, so that a person reading "signed by another CA"
  // sees which: its creation date and a random id.
  request.subject = {{"O", kOrganization}, {"CN", "neurodmc CA " + CaId()}};
  request.key = key.get();
  request.validity = options.validity;
  request.is_ca = true;
  const X509Ptr certificate = IssueCertificate(request);

  CreateFolder(paths.ca_private_key.parent_path(), fs::perms::owner_all);
  CreateFolder(paths.ca_certificate.parent_path(),
               fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                   fs::perms::others_read | fs::perms::others_exec);
  WriteTextFile(paths.ca_private_key, PrivateKeyPem(key.get()), kPrivateFileMode);
  WriteTextFile(paths.ca_certificate, CertificatePem(certificate.get()), kPublicFileMode);
  WriteTextFile(paths.governance_xml, GovernanceXml(options.protection), kPublicFileMode);
}

std::string SignWithKeystoreCa(const fs::path& keystore, const std::string& text) {
  const Ca ca = LoadCa(keystore);
  return SignSmime(text, ca.certificate.get(), ca.key.get());
}

fs::path AddIdentity(const fs::path& keystore, const IdentityOptions& options) {
  if (!options.loop.empty()) {
    throw KeystoreRefusal("loop '" + options.loop + "': " + kLoopNarrowingRefusal);
  }
  RequireEnclaveName(options.name);
  const std::optional<Role> role = FindRole(options.role);
  if (!role) {
    throw KeystoreRefusal(
        (options.role.empty() ? "a role is required" : "unknown role '" + options.role + "'") +
        " (--role " + RoleNames() + ")");
  }
  const fs::path enclave = keystore / options.name;
  if (fs::exists(enclave) && !options.force) {
    throw KeystoreRefusal(enclave.string() +
                          " exists: not overwritten (--force replaces its "
                          "key, certificate and permissions)");
  }
  const Ca ca = LoadCa(keystore);
  if (options.validity.not_after <= options.validity.not_before) {
    throw KeystoreRefusal("the certificate's validity ends before it begins");
  }
  if (options.validity.not_after > NotAfter(ca.certificate.get())) {
    throw KeystoreRefusal("the certificate would outlive the CA, which expires " +
                          FormatUtc(NotAfter(ca.certificate.get())) + ": ask for fewer days");
  }
  const std::string governance = ReadTextFile(KeystorePathsIn(keystore).governance_xml);

  EvpPkeyPtr key = GenerateEcKey();
  CertificateRequest request;
  request.subject = OrderedSubject({{"O", kOrganization}, {"OU", role->name}, {"CN", options.name}},
                                   options.cyclone);
  request.key = key.get();
  request.validity = options.validity;
  request.issuer = ca.certificate.get();
  request.issuer_key = ca.key.get();
  const X509Ptr certificate = IssueCertificate(request);
  const std::string permissions =
      PermissionsXml(options.name, SubjectRfc2253(certificate.get()), options.validity, *role);

  // Written into a folder beside it, then renamed into place.
  const fs::path staging = keystore / ("." + options.name + ".new-" + std::to_string(getpid()));
  RemoveQuietly(staging);
  try {
    CreateFolder(staging, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
    const EnclavePaths paths = EnclavePathsIn(staging);
    const std::string ca_pem = CertificatePem(ca.certificate.get());
    WriteTextFile(paths.private_key, PrivateKeyPem(key.get()), kPrivateFileMode);
    WriteTextFile(paths.certificate, CertificatePem(certificate.get()), kPublicFileMode);
    WriteTextFile(paths.identity_ca, ca_pem, kPublicFileMode);
    WriteTextFile(paths.permissions_ca, ca_pem, kPublicFileMode);
    WriteTextFile(paths.governance, SignSmime(governance, ca.certificate.get(), ca.key.get()),
                  kPublicFileMode);
    WriteTextFile(paths.permissions_xml, permissions, kPublicFileMode);
    WriteTextFile(paths.permissions, SignSmime(permissions, ca.certificate.get(), ca.key.get()),
                  kPublicFileMode);
    if (fs::exists(enclave)) fs::remove_all(enclave);
    fs::rename(staging, enclave);
  } catch (...) {
    RemoveQuietly(staging);
    throw;
  }
  return enclave;
}

}  // namespace neurodmc::keystore
