#include "tools/keystore/smime.h"

#include <openssl/err.h>
#include <openssl/pem.h>

#include <stdexcept>

#include "tools/keystore/certificate.h"

namespace neurodmc::keystore {

namespace {

struct ParsedSmime {
  Pkcs7Ptr pkcs7;
  BioPtr signed_data;  // the detached content
};

ParsedSmime ReadSmime(const std::string& smime) {
  BioPtr in = MemoryBio(smime);
  BIO* signed_data = nullptr;
  Pkcs7Ptr pkcs7(SMIME_read_PKCS7(in.get(), &signed_data));
  return {std::move(pkcs7), BioPtr(signed_data)};
}

X509StorePtr StoreOf(X509* ca) {
  X509StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) {
    throw std::runtime_error("cannot make a certificate store: " + OpenSslErrors());
  }
  return store;
}

// Whether @p signer is certified by the store's CA, dates aside (an expired signer is
// PKCS7_verify's to report).
bool CertifiedBy(X509_STORE* store, X509* signer) {
  X509StoreCtxPtr context(X509_STORE_CTX_new());
  if (!context || X509_STORE_CTX_init(context.get(), store, signer, nullptr) != 1) return false;
  X509_STORE_CTX_set_flags(context.get(), X509_V_FLAG_NO_CHECK_TIME);
  return X509_verify_cert(context.get()) == 1;
}

}  // namespace

std::string SignSmime(const std::string& text, X509* signer, EVP_PKEY* key) {
  // PKCS7_STREAM: the content is read once, while SMIME_write_PKCS7 writes it beside the
  // signature; SHA-256 is OpenSSL 3's default digest for an EC key.
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  BioPtr in = MemoryBio(text);
  Pkcs7Ptr pkcs7(PKCS7_sign(signer, key, nullptr, in.get(), flags));
  if (!pkcs7) throw std::runtime_error("cannot sign: " + OpenSslErrors());
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!out || SMIME_write_PKCS7(out.get(), pkcs7.get(), in.get(), flags) != 1) {
    throw std::runtime_error("cannot write the signed text: " + OpenSslErrors());
  }
  return BioText(out.get());
}

SmimeVerdict VerifySmime(const std::string& smime, X509* ca) {
  using Status = SmimeVerdict::Status;
  ERR_clear_error();
  SmimeVerdict verdict;
  {
    // First the signature alone (PKCS7_NOVERIFY: whoever the signer is).
    ParsedSmime parsed = ReadSmime(smime);
    if (!parsed.pkcs7 || !parsed.signed_data) {
      verdict.detail = "not an S/MIME signed document (" + OpenSslErrors() + ")";
      return verdict;
    }
    BioPtr out(BIO_new(BIO_s_mem()));
    if (PKCS7_verify(parsed.pkcs7.get(), nullptr, nullptr, parsed.signed_data.get(), out.get(),
                     PKCS7_TEXT | PKCS7_NOVERIFY) != 1) {
      verdict.status = Status::kBrokenSignature;
      verdict.detail = "broken signature: the signed text or its signature was changed (" +
                       OpenSslErrors() + ")";
      return verdict;
    }
    X509StorePtr store = StoreOf(ca);
    STACK_OF(X509)* signers = PKCS7_get0_signers(parsed.pkcs7.get(), nullptr, 0);
    const bool certified = signers != nullptr && sk_X509_num(signers) > 0 &&
                           CertifiedBy(store.get(), sk_X509_value(signers, 0));
    const std::string signer_subject = signers != nullptr && sk_X509_num(signers) > 0
                                           ? SubjectRfc2253(sk_X509_value(signers, 0))
                                           : std::string("nobody");
    sk_X509_free(signers);
    if (!certified) {
      ERR_clear_error();
      verdict.status = Status::kOtherCa;
      verdict.detail = "signed by another CA: the signer '" + signer_subject +
                       "' is not certified by '" + SubjectRfc2253(ca) + "'";
      return verdict;
    }
  }
  // Then exactly what Fast DDS does (Permissions.cpp: load_signed_file).
  ParsedSmime parsed = ReadSmime(smime);
  X509StorePtr store = StoreOf(ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!parsed.pkcs7 || !parsed.signed_data ||
      PKCS7_verify(parsed.pkcs7.get(), nullptr, store.get(), parsed.signed_data.get(), out.get(),
                   PKCS7_TEXT) != 1) {
    verdict.status = Status::kRefused;
    verdict.detail = "the signature is refused: " + OpenSslErrors();
    return verdict;
  }
  verdict.status = Status::kOk;
  verdict.content = BioText(out.get());
  return verdict;
}

}  // namespace neurodmc::keystore
