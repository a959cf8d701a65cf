// CheckEnclave: a fresh enclave of every role passes, and each way an enclave goes wrong is
// named by its file and a reason a person can act on.

#include "tools/keystore/enclave_check.h"

#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <sys/stat.h>

#include <cstdio>
#include <stdexcept>

#include "tests/keystore/keystore_fixture.h"
#include "tools/keystore/enclave_layout.h"
#include "tools/keystore/permissions_xml.h"
#include "tools/keystore/roles.h"
#include "tools/keystore/text_file.h"

namespace neurodmc::keystore::testing {
namespace {

// The subject as OpenSSL's own RFC 2253 printer gives it, read from the PEM file.
std::string OpenSslRfc2253Subject(const fs::path& certificate_file) {
  FILE* file = std::fopen(certificate_file.c_str(), "r");
  EXPECT_NE(file, nullptr);
  if (file == nullptr) return "";
  X509* certificate = PEM_read_X509(file, nullptr, nullptr, nullptr);
  std::fclose(file);
  EXPECT_NE(certificate, nullptr);
  if (certificate == nullptr) return "";
  BIO* out = BIO_new(BIO_s_mem());
  X509_NAME_print_ex(out, X509_get_subject_name(certificate), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out, &data);
  std::string subject(data, static_cast<std::size_t>(size));
  BIO_free(out);
  X509_free(certificate);
  return subject;
}

using EnclaveCheckTest = KeystoreTest;

TEST_F(EnclaveCheckTest, AFreshEnclaveOfEveryRolePasses) {
  for (const Role& role : Roles()) {
    const std::string name = std::string(role.name) + "-1";
    const fs::path enclave = Add(name, role.name);
    const EnclaveReport report = InspectEnclave(enclave);
    EXPECT_TRUE(report.problems.empty()) << role.name << ":\n" << Describe(report.problems);
    EXPECT_EQ(report.role, role.name);
    EXPECT_EQ(report.subject, "CN=" + name + ",OU=" + role.name + ",O=neurodmc");
    EXPECT_FALSE(report.expires.empty());
    EXPECT_NO_THROW(RequireValidEnclave(enclave));
  }
}

TEST_F(EnclaveCheckTest, ThePermissionsSubjectIsTheCertificatesRfc2253Subject) {
  const EnclavePaths paths = EnclavePathsIn(Add("controller1", "controller"));
  const PermissionsGrant grant = ParsePermissions(ReadTextFile(paths.permissions_xml));
  EXPECT_EQ(grant.subject_name, OpenSslRfc2253Subject(paths.certificate));
  EXPECT_EQ(grant.subject_name, "CN=controller1,OU=controller,O=neurodmc");
  EXPECT_EQ(grant.default_action, "DENY");
  EXPECT_EQ(grant.grant_count, 1);
}

TEST_F(EnclaveCheckTest, ACertificateOfAnotherKeystoresCaIsNamed) {
  const fs::path enclave = Add("plant1", "plant");
  const fs::path other = OtherKeystore();
  IdentityOptions same;
  same.name = "plant1";
  same.role = "plant";
  const EnclavePaths foreign = EnclavePathsIn(AddIdentity(other, same));
  const EnclavePaths paths = EnclavePathsIn(enclave);
  fs::copy_file(foreign.certificate, paths.certificate, fs::copy_options::overwrite_existing);
  fs::copy_file(foreign.private_key, paths.private_key, fs::copy_options::overwrite_existing);

  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  ASSERT_EQ(problems.size(), 1u) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kCertificateFile, "signed by another CA")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, AnExpiredCertificateIsNamedWithItsDate) {
  IdentityOptions options;
  options.name = "plant1";
  options.role = "plant";
  const auto now = std::chrono::system_clock::now();
  options.validity = {now - 10 * kDay, now - kDay};
  const std::vector<EnclaveProblem> problems = CheckEnclave(AddIdentity(keystore_, options));
  EXPECT_TRUE(
      HasProblem(problems, kCertificateFile, "expired on " + FormatUtc(options.validity.not_after)))
      << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, "expired on")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, ACertificateNotYetValidIsNamedWithItsDate) {
  IdentityOptions options;
  options.name = "plant1";
  options.role = "plant";
  const auto now = std::chrono::system_clock::now();
  options.validity = {now + 2 * kDay, now + 10 * kDay};
  const std::vector<EnclaveProblem> problems = CheckEnclave(AddIdentity(keystore_, options));
  EXPECT_TRUE(HasProblem(problems, kCertificateFile,
                         "not valid until " + FormatUtc(options.validity.not_before)))
      << Describe(problems);
}

TEST_F(EnclaveCheckTest, OneChangedByteOfTheSignedPermissionsBreaksTheSignature) {
  const fs::path enclave = Add("monitor1", "monitor");
  const fs::path file = EnclavePathsIn(enclave).permissions;
  std::string signed_text = ReadTextFile(file);
  const std::size_t at = signed_text.find("<default>DENY</default>");
  ASSERT_NE(at, std::string::npos);
  signed_text[at + 12] = 'Z';  // DENY → DENZ, inside the signed text
  WritePublic(file, signed_text);

  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, "broken signature")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, PermissionsSignedByAnotherCaAreNamed) {
  const fs::path enclave = Add("plant1", "plant");
  const EnclavePaths paths = EnclavePathsIn(enclave);
  WritePublic(paths.permissions,
              SignWithKeystoreCa(OtherKeystore(), ReadTextFile(paths.permissions_xml)));
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  ASSERT_EQ(problems.size(), 1u) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, "signed by another CA")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, AGovernanceOfAnotherCaIsNamed) {
  const fs::path enclave = Add("plant1", "plant");
  const fs::path other = OtherKeystore();
  IdentityOptions options;
  options.name = "plant1";
  options.role = "plant";
  fs::copy_file(EnclavePathsIn(AddIdentity(other, options)).governance,
                EnclavePathsIn(enclave).governance, fs::copy_options::overwrite_existing);
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  ASSERT_EQ(problems.size(), 1u) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kGovernanceFile, "signed by another CA")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, EachMissingFileIsNamed) {
  for (const char* file : {kIdentityCaFile, kPermissionsCaFile, kGovernanceFile, kCertificateFile,
                           kPrivateKeyFile, kPermissionsXmlFile, kPermissionsFile}) {
    const fs::path enclave = Add("plant1", "plant");
    fs::remove(enclave / file);
    const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
    EXPECT_TRUE(HasProblem(problems, file, "missing")) << file << ":\n" << Describe(problems);
    fs::remove_all(enclave);
  }
}

TEST_F(EnclaveCheckTest, AMissingFolderIsNamed) {
  const std::vector<EnclaveProblem> problems = CheckEnclave(keystore_ / "nobody");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].reason, "no such folder");
}

TEST_F(EnclaveCheckTest, ASubjectInAnotherOrderIsNamedWithBothOrders) {
  const fs::path enclave = Add("plant1", "plant");
  const EnclavePaths paths = EnclavePathsIn(enclave);
  const std::string subject = "CN=plant1,OU=plant,O=neurodmc";
  const std::string reversed = "O=neurodmc,OU=plant,CN=plant1";
  const auto now = std::chrono::system_clock::now();
  const std::string permissions =
      PermissionsXml("plant1", reversed, {now - kDay, now + kDay}, *FindRole("plant"));
  WritePublic(paths.permissions_xml, permissions);
  WritePublic(paths.permissions, SignWithKeystoreCa(keystore_, permissions));

  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  ASSERT_EQ(problems.size(), 1u) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, reversed)) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, subject)) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, "-nameopt RFC2253")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, ASubjectOfAnotherIdentityIsNamed) {
  const fs::path enclave = Add("plant1", "plant");
  const EnclavePaths paths = EnclavePathsIn(enclave);
  const auto now = std::chrono::system_clock::now();
  const std::string permissions = PermissionsXml("plant2", "CN=plant2,OU=plant,O=neurodmc",
                                                 {now - kDay, now + kDay}, *FindRole("plant"));
  WritePublic(paths.permissions_xml, permissions);
  WritePublic(paths.permissions, SignWithKeystoreCa(keystore_, permissions));
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, "is not the subject of cert.pem"))
      << Describe(problems);
}

TEST_F(EnclaveCheckTest, GrantsOfNoRoleAreNamed) {
  const fs::path enclave = Add("plant1", "plant");
  const EnclavePaths paths = EnclavePathsIn(enclave);
  Role wider = *FindRole("plant");
  wider.publish.push_back("neurodmc/operator_command");
  const auto now = std::chrono::system_clock::now();
  const std::string permissions =
      PermissionsXml("plant1", "CN=plant1,OU=plant,O=neurodmc", {now - kDay, now + kDay}, wider);
  WritePublic(paths.permissions_xml, permissions);
  WritePublic(paths.permissions, SignWithKeystoreCa(keystore_, permissions));
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  ASSERT_EQ(problems.size(), 1u) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPermissionsFile, "are no role's")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, AReadableCopyThatDiffersFromTheSignedOneIsNamed) {
  const fs::path enclave = Add("plant1", "plant");
  const fs::path copy = EnclavePathsIn(enclave).permissions_xml;
  WritePublic(copy, ReadTextFile(copy) + "<!-- edited -->\n");
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  ASSERT_EQ(problems.size(), 1u) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPermissionsXmlFile, "differs")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, AKeyOfAnotherIdentityIsNamed) {
  const fs::path enclave = Add("plant1", "plant");
  const fs::path other = Add("plant2", "plant");
  fs::copy_file(EnclavePathsIn(other).private_key, EnclavePathsIn(enclave).private_key,
                fs::copy_options::overwrite_existing);
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  ASSERT_EQ(problems.size(), 1u) << Describe(problems);
  EXPECT_TRUE(HasProblem(problems, kPrivateKeyFile, "does not match cert.pem"))
      << Describe(problems);
}

TEST_F(EnclaveCheckTest, PrivateKeysAreWrittenForTheirOwnerOnly) {
  const fs::path enclave = Add("plant1", "plant");
  for (const fs::path& key :
       {EnclavePathsIn(enclave).private_key, KeystorePathsIn(keystore_).ca_private_key}) {
    struct stat status {};
    ASSERT_EQ(::stat(key.c_str(), &status), 0) << key;
    EXPECT_EQ(status.st_mode & 07777, 0600u) << key;
  }
  fs::permissions(EnclavePathsIn(enclave).private_key, fs::perms::group_read,
                  fs::perm_options::add);
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  EXPECT_TRUE(HasProblem(problems, kPrivateKeyFile, "chmod 600")) << Describe(problems);
}

TEST_F(EnclaveCheckTest, RequireValidEnclaveNamesTheFolderAndEveryProblem) {
  const fs::path enclave = Add("plant1", "plant");
  fs::remove(EnclavePathsIn(enclave).governance);
  fs::remove(EnclavePathsIn(enclave).private_key);
  try {
    RequireValidEnclave(enclave);
    FAIL() << "an enclave without governance and key was accepted";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("security enclave " + enclave.string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("governance.p7s: missing"), std::string::npos) << message;
    EXPECT_NE(message.find("key.pem: missing"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace neurodmc::keystore::testing
