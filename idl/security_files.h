#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

namespace neurodmc::dds {

/// The six files of one DDS Security identity (an "enclave", tools/keystore): the CA that
/// signs identities, this participant's certificate and private key, the CA that signs
/// permissions, the signed governance of the domains and this participant's signed
/// permissions. All empty: an unsecured participant.
struct SecurityFiles {
  std::string identity_ca;
  std::string certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;

  bool empty() const {
    return identity_ca.empty() && certificate.empty() && private_key.empty() &&
           permissions_ca.empty() && governance.empty() && permissions.empty();
  }
};

/// Turns @p qos into a secured participant's: Fast DDS's builtin plugins (PKI-DH
/// authentication, Access-Permissions access control, AES-GCM-GMAC cryptography) with the
/// files of @p files. What is protected (discovery, liveliness, data) is the governance's to
/// say, not the participant's.
/// @throws std::runtime_error when a path is empty (half an identity is a mistake, not an
///         unsecured participant).
void UseSecurity(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos* qos);

}  // namespace neurodmc::dds
