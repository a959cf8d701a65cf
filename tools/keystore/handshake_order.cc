#include "tools/keystore/handshake_order.h"

#include <openssl/evp.h>
#include <openssl/x509.h>

#include <stdexcept>
#include <string>

namespace neurodmc::keystore {

namespace {

using X509NamePtr = std::unique_ptr<X509_NAME, OpenSslFree<X509_NAME, X509_NAME_free>>;

bool InOrder(unsigned char first_byte, bool requests_handshakes) {
  // GUID prefix byte 0 is 0x80 | (digest[0] >> 1): a digest starting with 0 gives 0x80, one
  // starting with 2 or more gives 0x81 or more.
  return requests_handshakes ? first_byte == 0 : first_byte >= 2;
}

}  // namespace

unsigned char SubjectDigestFirstByte(const NameEntries& subject) {
  X509NamePtr name(X509_NAME_new());
  if (!name) throw std::runtime_error("OpenSSL cannot make a name: " + OpenSslErrors());
  AddNameEntries(subject, name.get());
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (X509_NAME_digest(name.get(), EVP_sha256(), digest, &length) != 1 || length == 0) {
    throw std::runtime_error("OpenSSL cannot hash a subject: " + OpenSslErrors());
  }
  return digest[0];
}

NameEntries OrderedSubject(NameEntries subject, bool requests_handshakes) {
  if (InOrder(SubjectDigestFirstByte(subject), requests_handshakes)) return subject;
  subject.emplace_back("dnQualifier", "");
  for (long n = 1; n < 1000000; ++n) {
    subject.back().second = std::to_string(n);
    if (InOrder(SubjectDigestFirstByte(subject), requests_handshakes)) return subject;
  }
  throw std::runtime_error("found no subject of the handshake order asked for");
}

}  // namespace neurodmc::keystore
