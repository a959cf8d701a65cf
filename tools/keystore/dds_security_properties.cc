#include "tools/keystore/dds_security_properties.h"

#include "tools/keystore/enclave_layout.h"

namespace neurodmc::keystore {

namespace {

std::string FileUri(const std::filesystem::path& file) {
  return "file://" + std::filesystem::absolute(file).lexically_normal().string();
}

}  // namespace

std::vector<DdsProperty> DdsSecurityProperties(const std::filesystem::path& enclave) {
  const EnclavePaths paths = EnclavePathsIn(enclave);
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", FileUri(paths.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", FileUri(paths.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", FileUri(paths.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", FileUri(paths.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", FileUri(paths.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", FileUri(paths.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace neurodmc::keystore
