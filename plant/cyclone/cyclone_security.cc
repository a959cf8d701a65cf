#include "plant/cyclone/cyclone_security.h"

#include <dds/dds.h>

#include <filesystem>
#include <stdexcept>

#include "tools/keystore/enclave_check.h"
#include "tools/keystore/enclave_layout.h"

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

std::filesystem::path AbsoluteEnclave(const std::string& enclave) {
  return std::filesystem::absolute(std::filesystem::path(enclave)).lexically_normal();
}

std::string FileUri(const std::filesystem::path& file) { return "file:" + file.string(); }

}  // namespace

bool SecurityAvailable() { return kAuthLibrary != nullptr; }

Qos SecureParticipantQos(const std::string& enclave) {
  if (!SecurityAvailable()) {
    throw std::runtime_error(
        "--security: the Cyclone DDS this was built with has no DDS Security plugins");
  }
  // Cyclone itself does not even check that key.pem belongs to cert.pem: a wrong one comes
  // up and silently matches no one.
  keystore::RequireValidEnclave(enclave);
  const keystore::EnclavePaths files = keystore::EnclavePathsIn(AbsoluteEnclave(enclave));
  Qos qos;
  const auto set = [&](const char* name, const std::string& value) {
    dds_qset_prop(qos.get(), name, value.c_str());
  };
  set("dds.sec.auth.library.path", kAuthLibrary);
  set("dds.sec.auth.library.init", "init_authentication");
  set("dds.sec.auth.library.finalize", "finalize_authentication");
  set("dds.sec.auth.identity_ca", FileUri(files.identity_ca));
  set("dds.sec.auth.identity_certificate", FileUri(files.certificate));
  set("dds.sec.auth.private_key", FileUri(files.private_key));
  set("dds.sec.access.library.path", kAccessLibrary);
  set("dds.sec.access.library.init", "init_access_control");
  set("dds.sec.access.library.finalize", "finalize_access_control");
  set("dds.sec.access.permissions_ca", FileUri(files.permissions_ca));
  set("dds.sec.access.governance", FileUri(files.governance));
  set("dds.sec.access.permissions", FileUri(files.permissions));
  set("dds.sec.crypto.library.path", kCryptoLibrary);
  set("dds.sec.crypto.library.init", "init_crypto");
  set("dds.sec.crypto.library.finalize", "finalize_crypto");
  return qos;
}

}  // namespace neurodmc::cyclone
