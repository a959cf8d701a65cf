#pragma once

// OpenSSL's objects as unique_ptrs, and its error queue as text: the keystore's .cc files
// share these so that every early return frees what it made.

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <memory>
#include <string>

namespace neurodmc::keystore {

template <class T, void (*Free)(T*)>
struct OpenSslFree {
  void operator()(T* object) const { Free(object); }
};

inline void FreeBio(BIO* bio) { BIO_free_all(bio); }

using BioPtr = std::unique_ptr<BIO, OpenSslFree<BIO, FreeBio>>;
using X509Ptr = std::unique_ptr<X509, OpenSslFree<X509, X509_free>>;
using EvpPkeyPtr = std::unique_ptr<EVP_PKEY, OpenSslFree<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, OpenSslFree<PKCS7, PKCS7_free>>;
using X509StorePtr = std::unique_ptr<X509_STORE, OpenSslFree<X509_STORE, X509_STORE_free>>;
using X509StoreCtxPtr =
    std::unique_ptr<X509_STORE_CTX, OpenSslFree<X509_STORE_CTX, X509_STORE_CTX_free>>;

/// A memory BIO holding a copy of @p text.
BioPtr MemoryBio(const std::string& text);

/// Everything written into the memory BIO @p bio so far.
std::string BioText(BIO* bio);

/// The reasons on OpenSSL's error queue (emptying it), or "no OpenSSL error" if none.
std::string OpenSslErrors();

}  // namespace neurodmc::keystore
