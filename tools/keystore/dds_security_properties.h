#pragma once

// The DomainParticipant properties that turn on DDS Security's builtin plugins (PKI-DH
// authentication, Access-Permissions, AES-GCM-GMAC encryption) with one enclave's files.
// Plain name/value pairs, so that this needs neither Fast DDS nor OpenSSL: the caller puts
// them into DomainParticipantQos::properties().

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace neurodmc::keystore {

using DdsProperty = std::pair<std::string, std::string>;

/// The dds.sec.* properties of the enclave folder @p enclave; every path is absolute and
/// given as a file:// URI, the only form the builtin plugins read.
std::vector<DdsProperty> DdsSecurityProperties(const std::filesystem::path& enclave);

}  // namespace neurodmc::keystore
