#include "plant/cyclone/cyclone_security.h"

#include <dds/dds.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace neurodmc::cyclone {
namespace {

// The plugin libraries of the Cyclone DDS found at configure time (plant/cyclone/CMakeLists.txt).
#ifdef NEURODMC_CYCLONE_SECURITY_AUTH
constexpr const char* kAuthLibrary = NEURODMC_CYCLONE_SECURITY_AUTH;
constexpr const char* kAccessLibrary = NEURODMC_CYCLONE_SECURITY_AC;
constexpr const char* kCryptoLibrary = NEURODMC_CYCLONE_SECURITY_CRYPTO;
#else
constexpr const char* kAuthLibrary = nullptr;
constexpr const char* kAccessLibrary = nullptr;
constexpr const char* kCryptoLibrary = nullptr;
#endif

// The files of an enclave that a participant reads (the keystore also leaves permissions.xml,
// a readable copy of permissions.p7s).
constexpr const char* kIdentityCa = "identity_ca.cert.pem";
constexpr const char* kCertificate = "cert.pem";
constexpr const char* kPrivateKey = "key.pem";
constexpr const char* kPermissionsCa = "permissions_ca.cert.pem";
constexpr const char* kGovernance = "governance.p7s";
constexpr const char* kPermissions = "permissions.p7s";

std::filesystem::path AbsoluteEnclave(const std::string& enclave) {
  return std::filesystem::absolute(std::filesystem::path(enclave)).lexically_normal();
}

std::string FileUri(const std::filesystem::path& enclave, const char* file) {
  return "file:" + (enclave / file).string();
}

}  // namespace

bool SecurityAvailable() { return kAuthLibrary != nullptr; }

void RequireEnclaveFiles(const std::string& enclave) {
  const std::filesystem::path folder = AbsoluteEnclave(enclave);
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) {
    throw std::runtime_error("security enclave " + folder.string() + " is not a folder");
  }
  for (const char* file :
       {kIdentityCa, kCertificate, kPrivateKey, kPermissionsCa, kGovernance, kPermissions}) {
    const std::filesystem::path path = folder / file;
    std::ifstream in(path, std::ios::binary);
    if (!std::filesystem::is_regular_file(path, error) || !in || in.peek() == EOF) {
      throw std::runtime_error("security enclave " + folder.string() + ": " + file +
                               " is missing, empty or unreadable");
    }
  }
}

Qos SecureParticipantQos(const std::string& enclave) {
  if (!SecurityAvailable()) {
    throw std::runtime_error(
        "--security: the Cyclone DDS this was built with has no DDS Security plugins");
  }
  // Until the keystore's own check (keystore::RequireValidEnclave) replaces this one.
  RequireEnclaveFiles(enclave);
  const std::filesystem::path folder = AbsoluteEnclave(enclave);
  Qos qos;
  const auto set = [&](const char* name, const std::string& value) {
    dds_qset_prop(qos.get(), name, value.c_str());
  };
  set("dds.sec.auth.library.path", kAuthLibrary);
  set("dds.sec.auth.library.init", "init_authentication");
  set("dds.sec.auth.library.finalize", "finalize_authentication");
  set("dds.sec.auth.identity_ca", FileUri(folder, kIdentityCa));
  set("dds.sec.auth.identity_certificate", FileUri(folder, kCertificate));
  set("dds.sec.auth.private_key", FileUri(folder, kPrivateKey));
  set("dds.sec.access.library.path", kAccessLibrary);
  set("dds.sec.access.library.init", "init_access_control");
  set("dds.sec.access.library.finalize", "finalize_access_control");
  set("dds.sec.access.permissions_ca", FileUri(folder, kPermissionsCa));
  set("dds.sec.access.governance", FileUri(folder, kGovernance));
  set("dds.sec.access.permissions", FileUri(folder, kPermissions));
  set("dds.sec.crypto.library.path", kCryptoLibrary);
  set("dds.sec.crypto.library.init", "init_crypto");
  set("dds.sec.crypto.library.finalize", "finalize_crypto");
  return qos;
}

}  // namespace neurodmc::cyclone
