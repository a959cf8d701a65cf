#pragma once

// DDS Security (the OMG builtins PKI-DH, Access-Permissions, AES-GCM-GMAC) for a Cyclone DDS
// participant, from a keystore enclave: the folder neurodmc-keystore makes for one process
// (tools/keystore), which the Fast DDS processes take with --security as well. Cyclone loads
// its plugins from the participant's "dds.sec." QoS properties; their library paths are
// the ones of the Cyclone DDS this was built with (found by CMake, not on dlopen's path).

#include <string>

#include "plant/cyclone/cyclone_qos.h"

namespace neurodmc::cyclone {

/// Whether this build's Cyclone DDS ships the security plugins.
bool SecurityAvailable();

/// The participant QoS that makes a secured participant from @p enclave's files: the
/// three plugins, the identity CA, certificate and key, the permissions CA, the signed
/// governance and permissions, as file: URIs with absolute paths.
/// @throws std::runtime_error when security is not available, or naming each file of the
///         enclave that is missing, expired, wrongly signed or not this identity's
///         (keystore::RequireValidEnclave).
Qos SecureParticipantQos(const std::string& enclave);

}  // namespace neurodmc::cyclone
