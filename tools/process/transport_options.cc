#include "tools/process/transport_options.h"

#include <CLI/CLI.hpp>

namespace neurodmc::process {

void AddTransportOptions(CLI::App& app, TransportOptions* options) {
  app.add_option("--qos", options->qos, "QoS profile XML (default: the one shipped)");
  app.add_flag("--udp", options->udp,
               "UDPv4 only (no shared-memory segments left behind if the process is killed)");
  app.add_option("--discovery-server", options->discovery_server,
                 "discover peers through the Fast DDS Discovery Server at ADDRESS:PORT "
                 "instead of multicast");
}

dds::ParticipantOptions ToParticipantOptions(const TransportOptions& options,
                                             const std::string& name) {
  dds::ParticipantOptions participant;
  participant.qos_file = options.qos;
  participant.profile = options.udp ? dds::kParticipantUdpProfile : dds::kParticipantProfile;
  participant.name = name;
  participant.discovery_server = options.discovery_server;
  // Every process creates all its readers and writers first, then enables the participant.
  participant.enable_later = true;
  return participant;
}

}  // namespace neurodmc::process
