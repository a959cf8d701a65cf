#pragma once

#include <stdexcept>
#include <string>

namespace neurodmc::keystore {

/// A request the keystore will not carry out as asked (it would overwrite a CA or an
/// enclave, a bad name, an unknown role, narrowing to a loop): the user's to change, so
/// neurodmc-keystore exits 2 on it, as on a bad command line.
class KeystoreRefusal : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace neurodmc::keystore
