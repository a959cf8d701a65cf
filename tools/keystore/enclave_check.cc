#include "tools/keystore/enclave_check.h"

#include <openssl/err.h>
#include <sys/stat.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "tools/keystore/certificate.h"
#include "tools/keystore/enclave_layout.h"
#include "tools/keystore/permissions_xml.h"
#include "tools/keystore/roles.h"
#include "tools/keystore/smime.h"
#include "tools/keystore/validity.h"

namespace neurodmc::keystore {

namespace fs = std::filesystem;

namespace {

// The components of an RFC 2253 name, trimmed of spaces, in order: how Fast DDS compares a
// grant's subject_name with the certificate's (Permissions.cpp, rfc2253_string_compare).
std::vector<std::string> NameComponents(const std::string& name) {
  std::vector<std::string> components;
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find(',', start);
    if (end == std::string::npos) end = name.size();
    std::string component = name.substr(start, end - start);
    component.erase(0, component.find_first_not_of(' '));
    component.erase(component.find_last_not_of(' ') + 1);
    components.push_back(component);
    start = end + 1;
  }
  return components;
}

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text.empty() ? "nothing" : text;
}

std::string WithoutCarriageReturns(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  return text;
}

// One inspection: collects the problems as it goes, each check skipping what an earlier
// problem made unknowable (no CA, no signature check).
class Inspection {
 public:
  explicit Inspection(const fs::path& enclave) : enclave_(enclave) {}

  EnclaveReport Run() {
    std::error_code error;
    if (!fs::is_directory(enclave_, error)) {
      Problem(enclave_.string(), "no such folder");
      return std::move(report_);
    }
    for (const char* file : {kIdentityCaFile, kPermissionsCaFile, kGovernanceFile, kCertificateFile,
                             kPrivateKeyFile, kPermissionsXmlFile, kPermissionsFile}) {
      Read(file);
    }
    const X509Ptr identity_ca = Certificate(kIdentityCaFile);
    const X509Ptr permissions_ca = Certificate(kPermissionsCaFile);
    const X509Ptr certificate = Certificate(kCertificateFile);
    if (certificate && identity_ca) CheckIssuer(certificate.get(), identity_ca.get());
    CheckPrivateKey(certificate.get());
    if (permissions_ca) {
      CheckGovernance(permissions_ca.get());
      CheckPermissions(permissions_ca.get(), certificate.get());
    }
    if (certificate) report_.subject = SubjectRfc2253(certificate.get());
    if (expires_) report_.expires = FormatUtc(*expires_);
    return std::move(report_);
  }

 private:
  void Problem(const std::string& file, const std::string& reason) {
    report_.problems.push_back({file, reason});
  }

  void Read(const char* file) {
    const fs::path path = enclave_ / file;
    std::error_code error;
    if (!fs::exists(path, error)) {
      Problem(file, "missing");
      return;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      Problem(file, std::string("not readable: ") + std::strerror(errno));
      return;
    }
    std::ostringstream content;
    content << in.rdbuf();
    text_[file] = content.str();
  }

  const std::string* Text(const char* file) const {
    const auto it = text_.find(file);
    return it != text_.end() ? &it->second : nullptr;
  }

  void CheckDates(const std::string& file, TimePoint not_before, TimePoint not_after) {
    const TimePoint now = std::chrono::system_clock::now();
    if (now < not_before) Problem(file, "not valid until " + FormatUtc(not_before));
    if (now > not_after) Problem(file, "expired on " + FormatUtc(not_after));
    if (!expires_ || not_after < *expires_) expires_ = not_after;
  }

  X509Ptr Certificate(const char* file) {
    const std::string* text = Text(file);
    if (text == nullptr) return nullptr;
    X509Ptr certificate = ParseCertificatePem(*text);
    if (!certificate) {
      Problem(file, "not a PEM certificate (" + OpenSslErrors() + ")");
      return nullptr;
    }
    CheckDates(file, NotBefore(certificate.get()), NotAfter(certificate.get()));
    // The algorithms Fast DDS 2.9 takes (Permissions.cpp, PKIDH.cpp: get_signature_algorithm).
    const int nid = X509_get_signature_nid(certificate.get());
    if (nid != NID_ecdsa_with_SHA256 && nid != NID_sha256WithRSAEncryption &&
        nid != NID_sha1WithRSAEncryption) {
      Problem(file, std::string("signed with ") + OBJ_nid2sn(nid) +
                        ", which Fast DDS does not accept (ecdsa-with-SHA256 or "
                        "sha256WithRSAEncryption)");
    }
    return certificate;
  }

  // X509_verify_cert against a store of the identity CA alone, as PKI-DH does, but with the
  // dates left out: they are reported on their own, with the date.
  void CheckIssuer(X509* certificate, X509* ca) {
    X509StorePtr store(X509_STORE_new());
    X509StoreCtxPtr context(X509_STORE_CTX_new());
    if (!store || !context || X509_STORE_add_cert(store.get(), ca) != 1 ||
        X509_STORE_CTX_init(context.get(), store.get(), certificate, nullptr) != 1) {
      Problem(kCertificateFile, "cannot be verified: " + OpenSslErrors());
      return;
    }
    X509_STORE_CTX_set_flags(context.get(), X509_V_FLAG_NO_CHECK_TIME |
                                                X509_V_FLAG_CHECK_SS_SIGNATURE |
                                                X509_V_FLAG_POLICY_CHECK);
    if (X509_verify_cert(context.get()) == 1) return;
    const int error = X509_STORE_CTX_get_error(context.get());
    ERR_clear_error();
    switch (error) {
      case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
      case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
      case X509_V_ERR_UNABLE_TO_VERIFY_LEAF_SIGNATURE:
      case X509_V_ERR_CERT_SIGNATURE_FAILURE:
      case X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT:
      case X509_V_ERR_SELF_SIGNED_CERT_IN_CHAIN: {
        BioPtr issuer_name(BIO_new(BIO_s_mem()));
        X509_NAME_print_ex(issuer_name.get(), X509_get_issuer_name(certificate), 0,
                           XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
        const std::string issuer = BioText(issuer_name.get());
        const std::string identity_ca = SubjectRfc2253(ca);
        Problem(kCertificateFile,
                "signed by another CA: its issuer is '" + issuer + "', the CA of " +
                    kIdentityCaFile + " is '" + identity_ca + "'" +
                    (issuer == identity_ca ? " (the same name, but another key)" : ""));
        return;
      }
      default:
        Problem(kCertificateFile, std::string("refused by the CA of ") + kIdentityCaFile + ": " +
                                      X509_verify_cert_error_string(error));
    }
  }

  void CheckPrivateKey(X509* certificate) {
    const std::string* text = Text(kPrivateKeyFile);
    if (text == nullptr) return;
    struct stat status {};
    if (::stat((enclave_ / kPrivateKeyFile).c_str(), &status) == 0 &&
        (status.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
      char mode[8];
      std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(status.st_mode & 07777));
      Problem(kPrivateKeyFile, std::string("open to others than its owner (mode ") + mode +
                                   "): chmod 600 " + kPrivateKeyFile);
    }
    const EvpPkeyPtr key = ParsePrivateKeyPem(*text);
    if (!key) {
      ERR_clear_error();
      Problem(kPrivateKeyFile,
              "not an unencrypted PEM private key (Fast DDS reads it without a password)");
      return;
    }
    if (certificate != nullptr && X509_check_private_key(certificate, key.get()) != 1) {
      ERR_clear_error();
      Problem(kPrivateKeyFile,
              std::string("does not match ") + kCertificateFile + " (the key of another identity)");
    }
  }

  // The signed text of @p file, verified against the permissions CA; a problem if it is not.
  std::optional<std::string> SignedContent(const char* file, X509* ca) {
    const std::string* text = Text(file);
    if (text == nullptr) return std::nullopt;
    SmimeVerdict verdict = VerifySmime(*text, ca);
    if (verdict.status == SmimeVerdict::Status::kOk) return std::move(verdict.content);
    std::string reason = verdict.detail;
    if (verdict.status == SmimeVerdict::Status::kOtherCa) {
      reason += std::string(" (the CA of ") + kPermissionsCaFile + ")";
    }
    Problem(file, reason);
    return std::nullopt;
  }

  void CheckGovernance(X509* ca) {
    const std::optional<std::string> content = SignedContent(kGovernanceFile, ca);
    if (!content) return;
    tinyxml2::XMLDocument document;
    const tinyxml2::XMLElement* root = nullptr;
    if (document.Parse(content->data(), content->size()) == tinyxml2::XML_SUCCESS) {
      root = document.RootElement();
    }
    if (root == nullptr || std::string(root->Name()) != "dds" ||
        root->FirstChildElement("domain_access_rules") == nullptr) {
      Problem(kGovernanceFile,
              "signed, but not a governance document "
              "(<dds><domain_access_rules>)");
    }
  }

  void CheckSubject(const std::string& granted, X509* certificate) {
    const std::string subject = SubjectRfc2253(certificate);
    const std::vector<std::string> granted_parts = NameComponents(granted);
    const std::vector<std::string> subject_parts = NameComponents(subject);
    if (granted_parts == subject_parts) return;
    std::vector<std::string> granted_sorted = granted_parts;
    std::vector<std::string> subject_sorted = subject_parts;
    std::sort(granted_sorted.begin(), granted_sorted.end());
    std::sort(subject_sorted.begin(), subject_sorted.end());
    if (granted_sorted == subject_sorted) {
      Problem(kPermissionsFile,
              "subject_name '" + granted + "' is the certificate's subject '" + subject +
                  "' in another order: Fast DDS compares them in the order `openssl x509 "
                  "-noout -subject -nameopt RFC2253` prints (most specific first), and "
                  "refuses the participant");
    } else {
      Problem(kPermissionsFile, "subject_name '" + granted + "' is not the subject of " +
                                    kCertificateFile + " '" + subject + "'");
    }
  }

  void CheckPermissions(X509* ca, X509* certificate) {
    const std::optional<std::string> content = SignedContent(kPermissionsFile, ca);
    if (!content) return;
    PermissionsGrant grant;
    try {
      grant = ParsePermissions(*content);
    } catch (const std::exception& e) {
      Problem(kPermissionsFile, std::string("signed, but not a permissions document: ") + e.what());
      return;
    }
    if (certificate != nullptr) CheckSubject(grant.subject_name, certificate);
    TimePoint not_before{};
    TimePoint not_after{};
    if (!ParseXmlDateTimeLikeFastDds(grant.not_before, &not_before) ||
        !ParseXmlDateTimeLikeFastDds(grant.not_after, &not_after)) {
      Problem(kPermissionsFile, "validity '" + grant.not_before + "' .. '" + grant.not_after +
                                    "' is not YYYY-MM-DDThh:mm:ss");
    } else {
      CheckDates(kPermissionsFile, not_before, not_after);
    }
    if (grant.default_action != "DENY") {
      Problem(kPermissionsFile, "default '" + grant.default_action +
                                    "': every topic not named would be allowed (expected DENY)");
    }
    const std::optional<Role> role = RoleOfGrants(grant.publish, grant.subscribe);
    if (!role) {
      Problem(kPermissionsFile, "its grants (publish: " + Join(grant.publish) +
                                    "; subscribe: " + Join(grant.subscribe) + ") are no role's (" +
                                    RoleNames(", ") + ")");
    } else {
      report_.role = role->name;
      const std::string unit =
          certificate != nullptr ? SubjectField(certificate, "OU") : role->name;
      if (unit != role->name) {
        Problem(kPermissionsFile, std::string("grants the topics of role ") + role->name +
                                      ", but the certificate is OU=" + unit);
      }
    }
    if (const std::string* readable = Text(kPermissionsXmlFile);
        readable != nullptr &&
        WithoutCarriageReturns(*readable) != WithoutCarriageReturns(*content)) {
      Problem(kPermissionsXmlFile, std::string("differs from what ") + kPermissionsFile +
                                       " signs (Fast DDS reads only the signed one)");
    }
  }

  fs::path enclave_;
  EnclaveReport report_;
  std::map<std::string, std::string> text_;  // file name → content
  std::optional<TimePoint> expires_;
};

}  // namespace

EnclaveReport InspectEnclave(const fs::path& enclave) { return Inspection(enclave).Run(); }

std::vector<EnclaveProblem> CheckEnclave(const fs::path& enclave) {
  return InspectEnclave(enclave).problems;
}

void RequireValidEnclave(const fs::path& enclave) {
  const std::vector<EnclaveProblem> problems = CheckEnclave(enclave);
  if (problems.empty()) return;
  std::string message = "security enclave " + enclave.string() + ": ";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    message += (i ? "; " : "") + problems[i].file + ": " + problems[i].reason;
  }
  throw std::runtime_error(message);
}

}  // namespace neurodmc::keystore
