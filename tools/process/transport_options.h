#pragma once

#include <string>

#include "idl/participant.h"
#include "tools/process/cli_app_fwd.h"

namespace neurodmc::process {

/// How a process reaches its peers: --qos, --udp, --discovery-server, --security.
struct TransportOptions {
  std::string qos;   ///< QoS profile file; empty: the one shipped
  bool udp = false;  ///< UDPv4 only (no shared memory)
  std::string
      discovery_server;  ///< "address:port" of a Fast DDS Discovery Server; empty: multicast
  std::string security;  ///< the DDS Security enclave folder (KEYSTORE/NAME); empty: unsecured
};
void AddTransportOptions(CLI::App& app, TransportOptions* options);

/// The Participant options these transport options ask for, under @p name. The participant
/// is made to enable later (ParticipantOptions::enable_later): call Participant::Enable()
/// once the process's readers and writers exist.
/// @throws std::runtime_error naming the file and what is wrong with it when --security's
///         enclave is not a valid one (before Fast DDS, whose own message says only that it
///         could not create the participant).
dds::ParticipantOptions ToParticipantOptions(const TransportOptions& options,
                                             const std::string& name);

/// The DDS Security files of the enclave folder @p enclave (KEYSTORE/NAME), once checked.
/// @throws std::runtime_error naming each file that is missing, unreadable, expired, wrongly
///         signed or not this identity's.
dds::SecurityFiles CheckedSecurityFiles(const std::string& enclave);

}  // namespace neurodmc::process
