#pragma once

// Where a keystore keeps its files, and what one enclave (the folder one process needs)
// holds. The DDS side builds its dds.sec.* properties from these names, so they are the
// contract between neurodmc-keystore and the processes: no OpenSSL here.
//
//   KEYSTORE/
//     private/ca.key.pem          the CA's private key (0600; stays off the devices)
//     public/ca.cert.pem          the one CA: identity CA and permissions CA
//     governance.xml              readable copy of what every governance.p7s signs
//     NAME/                       one enclave: copy this folder to the device
//       identity_ca.cert.pem  permissions_ca.cert.pem  governance.p7s
//       cert.pem  key.pem (0600)  permissions.xml  permissions.p7s

#include <filesystem>

namespace neurodmc::keystore {

inline constexpr char kCaPrivateKeyFile[] = "private/ca.key.pem";
inline constexpr char kCaCertificateFile[] = "public/ca.cert.pem";
inline constexpr char kGovernanceXmlFile[] = "governance.xml";

inline constexpr char kIdentityCaFile[] = "identity_ca.cert.pem";
inline constexpr char kPermissionsCaFile[] = "permissions_ca.cert.pem";
inline constexpr char kGovernanceFile[] = "governance.p7s";
inline constexpr char kCertificateFile[] = "cert.pem";
inline constexpr char kPrivateKeyFile[] = "key.pem";
inline constexpr char kPermissionsXmlFile[] = "permissions.xml";
inline constexpr char kPermissionsFile[] = "permissions.p7s";

/// The files of a keystore's root (the CA and the readable governance).
struct KeystorePaths {
  std::filesystem::path ca_private_key;
  std::filesystem::path ca_certificate;
  std::filesystem::path governance_xml;
};

/// The files of one enclave, as the dds.sec.* properties name them.
struct EnclavePaths {
  std::filesystem::path identity_ca;  ///< dds.sec.auth.builtin.PKI-DH.identity_ca
  std::filesystem::path certificate;  ///< dds.sec.auth.builtin.PKI-DH.identity_certificate
  std::filesystem::path private_key;  ///< dds.sec.auth.builtin.PKI-DH.private_key
  std::filesystem::path
      permissions_ca;                 ///< dds.sec.access.builtin.Access-Permissions.permissions_ca
  std::filesystem::path governance;   ///< dds.sec.access.builtin.Access-Permissions.governance
  std::filesystem::path permissions;  ///< dds.sec.access.builtin.Access-Permissions.permissions
  std::filesystem::path permissions_xml;  ///< the readable copy (not read by DDS)
};

inline KeystorePaths KeystorePathsIn(const std::filesystem::path& keystore) {
  return {keystore / kCaPrivateKeyFile, keystore / kCaCertificateFile,
          keystore / kGovernanceXmlFile};
}

inline EnclavePaths EnclavePathsIn(const std::filesystem::path& enclave) {
  return {enclave / kIdentityCaFile,    enclave / kCertificateFile, enclave / kPrivateKeyFile,
          enclave / kPermissionsCaFile, enclave / kGovernanceFile,  enclave / kPermissionsFile,
          enclave / kPermissionsXmlFile};
}

}  // namespace neurodmc::keystore
