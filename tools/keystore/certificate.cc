#include "tools/keystore/certificate.h"

#include <openssl/asn1.h>
#include <openssl/bn.h>
#include <openssl/ec.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>

#include <ctime>
#include <stdexcept>

#include "tools/keystore/text_file.h"

namespace neurodmc::keystore {

namespace {

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error(what + ": " + OpenSslErrors());
}

void AddExtension(X509* certificate, X509* issuer, int nid, const char* value) {
  X509V3_CTX context;
  X509V3_set_ctx_nodb(&context);
  X509V3_set_ctx(&context, issuer, certificate, nullptr, nullptr, 0);
  X509_EXTENSION* extension = X509V3_EXT_conf_nid(nullptr, &context, nid, value);
  if (extension == nullptr) Fail(std::string("cannot make the extension ") + value);
  const int added = X509_add_ext(certificate, extension, -1);
  X509_EXTENSION_free(extension);
  if (added != 1) Fail(std::string("cannot add the extension ") + value);
}

// A random positive 127-bit serial: unique without a serial file to keep.
void SetRandomSerial(X509* certificate) {
  BIGNUM* serial = BN_new();
  const bool ok = serial != nullptr && BN_rand(serial, 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) &&
                  BN_to_ASN1_INTEGER(serial, X509_get_serialNumber(certificate)) != nullptr;
  BN_free(serial);
  if (!ok) Fail("cannot make a serial number");
}

void SetTime(ASN1_TIME* field, TimePoint time) {
  if (ASN1_TIME_set(field, std::chrono::system_clock::to_time_t(time)) == nullptr) {
    Fail("cannot set a certificate time");
  }
}

TimePoint FromAsn1Time(const ASN1_TIME* time) {
  std::tm utc{};
  if (time == nullptr || ASN1_TIME_to_tm(time, &utc) != 1) return TimePoint{};
  return std::chrono::system_clock::from_time_t(timegm(&utc));
}

}  // namespace

EvpPkeyPtr GenerateEcKey() {
  EvpPkeyPtr key(EVP_EC_gen("prime256v1"));
  if (!key) Fail("cannot generate an EC prime256v1 key");
  return key;
}

void AddNameEntries(const NameEntries& entries, X509_NAME* name) {
  for (const auto& [field, value] : entries) {
    if (X509_NAME_add_entry_by_txt(name, field.c_str(), MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                   0) != 1) {
      Fail("cannot put " + field + "=" + value + " in a certificate's subject");
    }
  }
}

X509Ptr IssueCertificate(const CertificateRequest& request) {
  if (request.key == nullptr) throw std::invalid_argument("IssueCertificate: no key");
  if ((request.issuer == nullptr) != (request.issuer_key == nullptr)) {
    throw std::invalid_argument("IssueCertificate: an issuer needs its key, and only then");
  }
  X509Ptr certificate(X509_new());
  if (!certificate || X509_set_version(certificate.get(), X509_VERSION_3) != 1) {
    Fail("cannot make a certificate");
  }
  SetRandomSerial(certificate.get());
  AddNameEntries(request.subject, X509_get_subject_name(certificate.get()));
  X509* issuer = request.issuer != nullptr ? request.issuer : certificate.get();
  EVP_PKEY* issuer_key = request.issuer_key != nullptr ? request.issuer_key : request.key;
  if (X509_set_issuer_name(certificate.get(), X509_get_subject_name(issuer)) != 1 ||
      X509_set_pubkey(certificate.get(), request.key) != 1) {
    Fail("cannot fill a certificate");
  }
  SetTime(X509_getm_notBefore(certificate.get()), request.validity.not_before);
  SetTime(X509_getm_notAfter(certificate.get()), request.validity.not_after);
  if (request.is_ca) {
    // digitalSignature too: the CA itself signs the governance and permissions (S/MIME),
    // and PKCS7_verify checks the signer's key usage.
    AddExtension(certificate.get(), issuer, NID_basic_constraints, "critical,CA:TRUE");
    AddExtension(certificate.get(), issuer, NID_key_usage,
                 "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    AddExtension(certificate.get(), issuer, NID_basic_constraints, "critical,CA:FALSE");
    AddExtension(certificate.get(), issuer, NID_key_usage, "critical,digitalSignature");
  }
  AddExtension(certificate.get(), issuer, NID_subject_key_identifier, "hash");
  if (request.issuer != nullptr) {
    AddExtension(certificate.get(), issuer, NID_authority_key_identifier, "keyid:always");
  }
  if (X509_sign(certificate.get(), issuer_key, EVP_sha256()) <= 0)
    Fail("cannot sign a certificate");
  return certificate;
}

std::string SubjectRfc2253(const X509* certificate) {
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!out) Fail("cannot allocate a buffer");
  // Fast DDS's flags (PKIDH.cpp): RFC 2253 but bytes above 0x7f left unescaped.
  X509_NAME_print_ex(out.get(), X509_get_subject_name(certificate), 0,
                     XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return BioText(out.get());
}

TimePoint NotBefore(const X509* certificate) {
  return FromAsn1Time(X509_get0_notBefore(certificate));
}

TimePoint NotAfter(const X509* certificate) {
  return FromAsn1Time(X509_get0_notAfter(certificate));
}

std::string SubjectField(const X509* certificate, const char* field) {
  const X509_NAME* name = X509_get_subject_name(certificate);
  const int nid = OBJ_txt2nid(field);
  const int index = nid == NID_undef ? -1 : X509_NAME_get_index_by_NID(name, nid, -1);
  if (index < 0) return "";
  const ASN1_STRING* data = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, index));
  unsigned char* utf8 = nullptr;
  const int length = ASN1_STRING_to_UTF8(&utf8, data);
  if (length < 0) return "";
  std::string value(reinterpret_cast<const char*>(utf8), static_cast<std::size_t>(length));
  OPENSSL_free(utf8);
  return value;
}

std::string CertificatePem(const X509* certificate) {
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!out || PEM_write_bio_X509(out.get(), certificate) != 1) Fail("cannot write a certificate");
  return BioText(out.get());
}

std::string PrivateKeyPem(const EVP_PKEY* key) {
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!out ||
      PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    Fail("cannot write a private key");
  }
  return BioText(out.get());
}

X509Ptr ParseCertificatePem(const std::string& pem) {
  BioPtr in = MemoryBio(pem);
  return X509Ptr(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
}

EvpPkeyPtr ParsePrivateKeyPem(const std::string& pem) {
  BioPtr in = MemoryBio(pem);
  // An empty password, as Fast DDS gives: an encrypted key fails here as it would there.
  char empty[] = "";
  return EvpPkeyPtr(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, empty));
}

X509Ptr LoadCertificate(const std::filesystem::path& file) {
  X509Ptr certificate = ParseCertificatePem(ReadTextFile(file));
  if (!certificate) Fail(file.string() + ": not a PEM certificate");
  return certificate;
}

EvpPkeyPtr LoadPrivateKey(const std::filesystem::path& file) {
  EvpPkeyPtr key = ParsePrivateKeyPem(ReadTextFile(file));
  if (!key) Fail(file.string() + ": not an unencrypted PEM private key");
  return key;
}

}  // namespace neurodmc::keystore
