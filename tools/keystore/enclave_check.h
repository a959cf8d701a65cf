#pragma once

// Checks one enclave folder the way Fast DDS will use it, and names every problem by file,
// so that a process can say what is wrong before Fast DDS refuses its participant with a
// generic error. No OpenSSL here: processes include this.

#include <filesystem>
#include <string>
#include <vector>

namespace neurodmc::keystore {

struct EnclaveProblem {
  std::string file;    ///< the enclave's file name ("cert.pem"), or the folder
  std::string reason;  ///< what is wrong, for a person
};

/// What `neurodmc-keystore check` prints: the problems, and for a good enclave who it is.
struct EnclaveReport {
  std::vector<EnclaveProblem> problems;
  std::string subject;  ///< the certificate's subject, RFC 2253
  std::string role;     ///< the role its grants match
  std::string expires;  ///< when the first of its certificates or permissions expires, UTC
};

EnclaveReport InspectEnclave(const std::filesystem::path& enclave);

/// Every problem of @p enclave; empty when Fast DDS should accept it.
std::vector<EnclaveProblem> CheckEnclave(const std::filesystem::path& enclave);

/// @throws std::runtime_error("security enclave DIR: FILE: reason; FILE: reason") naming
/// every problem, unless there is none.
void RequireValidEnclave(const std::filesystem::path& enclave);

}  // namespace neurodmc::keystore
