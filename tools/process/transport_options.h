#pragma once

#include <string>

#include "idl/participant.h"

namespace CLI {
class App;  // CLI11's parser; only the .cc that adds the options includes it (5 s a file)
}  // namespace CLI

namespace neurodmc::process {

/// How a process reaches its peers: --qos, --udp, --discovery-server.
struct TransportOptions {
  std::string qos;   ///< QoS profile file; empty: the one shipped
  bool udp = false;  ///< UDPv4 only (no shared memory)
  std::string
      discovery_server;  ///< "address:port" of a Fast DDS Discovery Server; empty: multicast
};
void AddTransportOptions(CLI::App& app, TransportOptions* options);

/// The Participant options these transport options ask for, under @p name.
dds::ParticipantOptions ToParticipantOptions(const TransportOptions& options,
                                             const std::string& name);

}  // namespace neurodmc::process
