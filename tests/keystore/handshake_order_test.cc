// The handshake order of the keystore's identities: a Cyclone DDS identity's GUID (from its
// subject's digest) sorts below every other, so that it requests each handshake with a Fast
// DDS participant (handshake_order.h says why that is needed).
#include "tools/keystore/handshake_order.h"

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/x509.h>

#include "tests/keystore/keystore_fixture.h"
#include "tools/keystore/enclave_check.h"
#include "tools/keystore/enclave_layout.h"
#include "tools/keystore/keystore.h"

namespace neurodmc::keystore::testing {
namespace {

// The first byte of the digest of a certificate's own subject, as Fast DDS computes it for
// the GUID prefix (X509_NAME_digest on the certificate's subject).
unsigned char CertificateSubjectDigestFirstByte(const fs::path& enclave) {
  const X509Ptr certificate = LoadCertificate(EnclavePathsIn(enclave).certificate);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EXPECT_EQ(
      X509_NAME_digest(X509_get_subject_name(certificate.get()), EVP_sha256(), digest, &length), 1);
  return digest[0];
}

TEST(HandshakeOrderTest, OrderedSubjectsFallOnTheirSideOfTheOrder) {
  for (const char* name : {"plant", "plant-2", "tank", "reactor-east"}) {
    const NameEntries subject = {{"O", "neurodmc"}, {"OU", "plant"}, {"CN", name}};
    EXPECT_EQ(SubjectDigestFirstByte(OrderedSubject(subject, true)), 0) << name;
    EXPECT_GE(SubjectDigestFirstByte(OrderedSubject(subject, false)), 2) << name;
  }
}

using HandshakeOrderKeystoreTest = KeystoreTest;

TEST_F(HandshakeOrderKeystoreTest, ACycloneIdentitySortsBelowEveryOther) {
  IdentityOptions cyclone;
  cyclone.name = "cyclone-plant";
  cyclone.role = "plant";
  cyclone.cyclone = true;
  const fs::path cyclone_enclave = AddIdentity(keystore_, cyclone);
  EXPECT_EQ(CertificateSubjectDigestFirstByte(cyclone_enclave), 0);
  EXPECT_TRUE(CheckEnclave(cyclone_enclave).empty());
  for (const char* role : {"controller", "monitor", "operator"}) {
    const fs::path enclave = Add(role, role);
    EXPECT_GE(CertificateSubjectDigestFirstByte(enclave), 2) << role;
  }
}

}  // namespace
}  // namespace neurodmc::keystore::testing
