#include "idl/security_files.h"

#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

namespace neurodmc::dds {

namespace {

// Fast DDS reads the files by URI; a relative path would resolve against the working folder
// of the moment, so it is made absolute here.
std::string FileUri(const std::string& what, const std::string& path) {
  if (path.empty()) {
    throw std::runtime_error("DDS Security needs the " + what + " file, and none was given");
  }
  return "file://" + std::filesystem::absolute(path).lexically_normal().string();
}

}  // namespace

void UseSecurity(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos* qos) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  const std::vector<std::pair<std::string, std::string>> properties = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", FileUri("identity CA certificate", files.identity_ca)},
      {auth + "identity_certificate", FileUri("identity certificate", files.certificate)},
      {auth + "private_key", FileUri("private key", files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", FileUri("permissions CA certificate", files.permissions_ca)},
      {access + "governance", FileUri("signed governance", files.governance)},
      {access + "permissions", FileUri("signed permissions", files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : properties) {
    qos->properties().properties().emplace_back(name, value);
  }
}

}  // namespace neurodmc::dds
