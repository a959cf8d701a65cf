#include "tools/keystore/openssl_handles.h"

#include <openssl/err.h>

#include <stdexcept>

namespace neurodmc::keystore {

BioPtr MemoryBio(const std::string& text) {
  // A read-write memory BIO with its own copy (BIO_new_mem_buf would only borrow the text).
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (!bio || (!text.empty() && BIO_write(bio.get(), text.data(), static_cast<int>(text.size())) !=
                                    static_cast<int>(text.size()))) {
    throw std::runtime_error("OpenSSL could not allocate a buffer: " + OpenSslErrors());
  }
  return bio;
}

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string();
}

std::string OpenSslErrors() {
  std::string text;
  while (const unsigned long code = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(code, buffer, sizeof buffer);
    text += (text.empty() ? "" : "; ") + std::string(buffer);
  }
  return text.empty() ? "no OpenSSL error" : text;
}

}  // namespace neurodmc::keystore
