// CreateKeystore and AddIdentity: what they write, and what they refuse to overwrite.

#include "tools/keystore/keystore.h"

#include <gtest/gtest.h>
#include <openssl/x509v3.h>

#include <algorithm>

#include "tests/keystore/keystore_fixture.h"
#include "tools/keystore/certificate.h"
#include "tools/keystore/enclave_layout.h"
#include "tools/keystore/governance_xml.h"
#include "tools/keystore/keystore_refusal.h"
#include "tools/keystore/smime.h"
#include "tools/keystore/text_file.h"

namespace neurodmc::keystore::testing {
namespace {

using KeystoreCreationTest = KeystoreTest;

TEST_F(KeystoreCreationTest, AKeystoreWithACaIsNotOverwritten) {
  const std::string ca = ReadTextFile(KeystorePathsIn(keystore_).ca_certificate);
  const std::string key = ReadTextFile(KeystorePathsIn(keystore_).ca_private_key);
  try {
    CreateKeystore(keystore_);
    FAIL() << "a second init was accepted";
  } catch (const KeystoreRefusal& e) {
    EXPECT_NE(std::string(e.what()).find("already has a CA"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadTextFile(KeystorePathsIn(keystore_).ca_certificate), ca);
  EXPECT_EQ(ReadTextFile(KeystorePathsIn(keystore_).ca_private_key), key);
}

TEST_F(KeystoreCreationTest, TheCaIsAnEcP256CaWithSha256) {
  const X509Ptr ca = LoadCertificate(KeystorePathsIn(keystore_).ca_certificate);
  EXPECT_EQ(X509_get_signature_nid(ca.get()), NID_ecdsa_with_SHA256);
  EXPECT_EQ(X509_check_ca(ca.get()), 1);
  const EvpPkeyPtr key = LoadPrivateKey(KeystorePathsIn(keystore_).ca_private_key);
  EXPECT_EQ(EVP_PKEY_get_base_id(key.get()), EVP_PKEY_EC);
  char curve[64] = {};
  std::size_t length = 0;
  ASSERT_EQ(EVP_PKEY_get_group_name(key.get(), curve, sizeof curve, &length), 1);
  EXPECT_STREQ(curve, "prime256v1");
  EXPECT_EQ(X509_check_private_key(ca.get(), key.get()), 1);
}

TEST_F(KeystoreCreationTest, TheSignedGovernanceIsTheGovernance) {
  const fs::path enclave = Add("plant1", "plant");
  const X509Ptr ca = LoadCertificate(EnclavePathsIn(enclave).permissions_ca);
  const SmimeVerdict verdict =
      VerifySmime(ReadTextFile(EnclavePathsIn(enclave).governance), ca.get());
  ASSERT_EQ(verdict.status, SmimeVerdict::Status::kOk) << verdict.detail;
  // S/MIME signs the text in its canonical form, with CRLF line ends.
  std::string content = verdict.content;
  content.erase(std::remove(content.begin(), content.end(), '\r'), content.end());
  EXPECT_EQ(content, GovernanceXml());
  EXPECT_EQ(ReadTextFile(KeystorePathsIn(keystore_).governance_xml), GovernanceXml());
  for (const char* setting :
       {"<min>0</min>", "<max>230</max>",
        "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<enable_join_access_control>true</enable_join_access_control>",
        "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>",
        "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>",
        "<rtps_protection_kind>NONE</rtps_protection_kind>",
        "<topic_expression>*</topic_expression>",
        "<enable_read_access_control>true</enable_read_access_control>",
        "<enable_write_access_control>true</enable_write_access_control>",
        "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>",
        "<data_protection_kind>ENCRYPT</data_protection_kind>"}) {
    EXPECT_NE(verdict.content.find(setting), std::string::npos) << setting;
  }
}

TEST_F(KeystoreCreationTest, AnExistingEnclaveIsNotOverwrittenUnlessForced) {
  const fs::path enclave = Add("plant1", "plant");
  const std::string certificate = ReadTextFile(EnclavePathsIn(enclave).certificate);
  try {
    Add("plant1", "monitor");
    FAIL() << "an existing enclave was overwritten";
  } catch (const KeystoreRefusal& e) {
    EXPECT_NE(std::string(e.what()).find("exists"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadTextFile(EnclavePathsIn(enclave).certificate), certificate);

  IdentityOptions forced;
  forced.name = "plant1";
  forced.role = "monitor";
  forced.force = true;
  AddIdentity(keystore_, forced);
  EXPECT_NE(ReadTextFile(EnclavePathsIn(enclave).certificate), certificate);
  EXPECT_EQ(InspectEnclave(enclave).role, "monitor");
  // Nothing of the staging folder is left beside it.
  for (const fs::directory_entry& entry : fs::directory_iterator(keystore_)) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << entry.path();
  }
}

TEST_F(KeystoreCreationTest, NamesThatAreNotAFolderOfTheirOwnAreRefused) {
  for (const char* name : {"", "a/b", "a b", "..", ".", "private", "public", "plänt", "x;y"}) {
    EXPECT_THROW(Add(name, "plant"), KeystoreRefusal) << "'" << name << "'";
  }
  EXPECT_NO_THROW(Add("Plant_1.a-b", "plant"));
}

TEST_F(KeystoreCreationTest, AnUnknownRoleIsRefused) {
  EXPECT_THROW(Add("plant1", "boss"), KeystoreRefusal);
  EXPECT_THROW(Add("plant1", ""), KeystoreRefusal);
  EXPECT_FALSE(fs::exists(keystore_ / "plant1"));
}

TEST_F(KeystoreCreationTest, NarrowingToALoopIsRefusedWithTheReason) {
  IdentityOptions options;
  options.name = "plant1";
  options.role = "plant";
  options.loop = "loop1";
  try {
    AddIdentity(keystore_, options);
    FAIL() << "--loop was accepted";
  } catch (const KeystoreRefusal& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("keyed by loop_id"), std::string::npos) << message;
    EXPECT_NE(message.find("never by key"), std::string::npos) << message;
    EXPECT_NE(message.find("partition per loop"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(keystore_ / "plant1"));
}

TEST_F(KeystoreCreationTest, ACertificateMayNotOutliveItsCa) {
  IdentityOptions options;
  options.name = "plant1";
  options.role = "plant";
  options.validity = ValidityFromNow(3651 + 365);
  EXPECT_THROW(AddIdentity(keystore_, options), KeystoreRefusal);
}

TEST_F(KeystoreCreationTest, AddingNeedsACa) {
  IdentityOptions options;
  options.name = "plant1";
  options.role = "plant";
  EXPECT_THROW(AddIdentity(folder_ / "empty", options), KeystoreRefusal);
}

TEST_F(KeystoreCreationTest, TheIdentityIsSignedByTheCaWithItsSubjectAndValidity) {
  IdentityOptions options;
  options.name = "steptest1";
  options.role = "steptest";
  options.validity = ValidityFromNow(30);
  const EnclavePaths paths = EnclavePathsIn(AddIdentity(keystore_, options));
  const X509Ptr certificate = LoadCertificate(paths.certificate);
  const X509Ptr ca = LoadCertificate(KeystorePathsIn(keystore_).ca_certificate);
  EXPECT_EQ(SubjectRfc2253(certificate.get()), "CN=steptest1,OU=steptest,O=neurodmc");
  EXPECT_EQ(X509_check_issued(ca.get(), certificate.get()), X509_V_OK);
  EXPECT_EQ(X509_get_signature_nid(certificate.get()), NID_ecdsa_with_SHA256);
  using std::chrono::seconds;
  EXPECT_EQ(std::chrono::duration_cast<seconds>(NotAfter(certificate.get()).time_since_epoch()),
            std::chrono::duration_cast<seconds>(options.validity.not_after.time_since_epoch()));
  EXPECT_EQ(ReadTextFile(paths.identity_ca),
            ReadTextFile(KeystorePathsIn(keystore_).ca_certificate));
  EXPECT_EQ(ReadTextFile(paths.permissions_ca), ReadTextFile(paths.identity_ca));
  const std::string permissions = ReadTextFile(paths.permissions_xml);
  EXPECT_NE(
      permissions.find("<not_after>" + XmlDateTime(options.validity.not_after) + "</not_after>"),
      std::string::npos)
      << permissions;
}

}  // namespace
}  // namespace neurodmc::keystore::testing
