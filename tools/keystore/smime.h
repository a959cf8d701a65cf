#pragma once

// Signed governance and permissions documents: S/MIME as `openssl smime -sign -text` writes
// it (detached, the text under a "Content-Type: text/plain" header), and its verification
// the way Fast DDS does it (SMIME_read_PKCS7 + PKCS7_verify with PKCS7_TEXT), taken apart so
// that a broken signature and a signer of another CA are told apart.

#include <string>

#include "tools/keystore/openssl_handles.h"

namespace neurodmc::keystore {

/// @p text signed by @p signer with @p key, as S/MIME text. @throws std::runtime_error.
std::string SignSmime(const std::string& text, X509* signer, EVP_PKEY* key);

struct SmimeVerdict {
  enum class Status {
    kOk,
    kUnreadable,       ///< not S/MIME signed text at all
    kBrokenSignature,  ///< the signed text or the signature was changed
    kOtherCa,          ///< a valid signature, by a signer the CA did not certify
    kRefused,          ///< anything else PKCS7_verify refuses (an expired CA, a key usage)
  };
  Status status = Status::kUnreadable;
  std::string content;  ///< the signed text (kOk only) as Fast DDS reads it: CRLF line ends
  std::string detail;   ///< why, for a person
};

/// Verifies @p smime against the one trusted @p ca.
SmimeVerdict VerifySmime(const std::string& smime, X509* ca);

}  // namespace neurodmc::keystore
