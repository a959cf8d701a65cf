#pragma once

// Keys and X.509 certificates for DDS Security's PKI-DH: EC prime256v1 keys, SHA-256
// signatures (ecdsa-with-SHA256, which Fast DDS accepts), PEM files.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tools/keystore/openssl_handles.h"
#include "tools/keystore/validity.h"

namespace neurodmc::keystore {

/// A distinguished name as (field, value) pairs, most general first: {{"O", "neurodmc"},
/// {"OU", "plant"}, {"CN", "plant1"}} prints in RFC 2253 as "CN=plant1,OU=plant,O=neurodmc".
using NameEntries = std::vector<std::pair<std::string, std::string>>;

/// Adds @p entries to @p name, in order, as UTF-8: how every subject of the keystore is
/// written. @throws std::runtime_error.
void AddNameEntries(const NameEntries& entries, X509_NAME* name);

/// A new EC key on prime256v1. @throws std::runtime_error.
EvpPkeyPtr GenerateEcKey();

/// What a certificate says and who signs it. A null issuer makes it self-signed by @p key.
struct CertificateRequest {
  NameEntries subject;
  EVP_PKEY* key = nullptr;  ///< the subject's key (its public half goes in)
  Validity validity;
  bool is_ca = false;
  X509* issuer = nullptr;
  EVP_PKEY* issuer_key = nullptr;
};

/// @throws std::runtime_error.
X509Ptr IssueCertificate(const CertificateRequest& request);

/// The subject as `openssl x509 -noout -subject -nameopt RFC2253` and Fast DDS print it
/// (most specific first: "CN=...,OU=...,O=..."): what a permissions grant's subject_name
/// must be.
std::string SubjectRfc2253(const X509* certificate);

TimePoint NotBefore(const X509* certificate);
TimePoint NotAfter(const X509* certificate);

/// The value of the first @p field ("OU") of the subject, or "".
std::string SubjectField(const X509* certificate, const char* field);

/// PEM text of a certificate, and of a private key (PKCS#8, unencrypted: Fast DDS reads it
/// without a password).
std::string CertificatePem(const X509* certificate);
std::string PrivateKeyPem(const EVP_PKEY* key);

/// Parse PEM text; null when it is not a certificate (key). The reason is on OpenSSL's
/// error queue (OpenSslErrors()).
X509Ptr ParseCertificatePem(const std::string& pem);
EvpPkeyPtr ParsePrivateKeyPem(const std::string& pem);

/// Reads and parses PEM files. @throws std::runtime_error naming the file and the reason.
X509Ptr LoadCertificate(const std::filesystem::path& file);
EvpPkeyPtr LoadPrivateKey(const std::filesystem::path& file);

}  // namespace neurodmc::keystore
