#include "tools/process/transport_options.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "tools/keystore/enclave_check.h"
#include "tools/keystore/enclave_layout.h"

namespace neurodmc::process {

void AddTransportOptions(CLI::App& app, TransportOptions* options) {
  app.add_option("--qos", options->qos, "QoS profile XML (default: the one shipped)");
  app.add_flag("--udp", options->udp,
               "UDPv4 only (no shared-memory segments left behind if the process is killed)");
  app.add_option("--discovery-server", options->discovery_server,
                 "discover peers through the Fast DDS Discovery Server at ADDRESS:PORT "
                 "instead of multicast");
  app.add_option("--security", options->security,
                 "DDS Security: this process's enclave folder KEYSTORE/NAME, made by "
                 "neurodmc-keystore add (authenticated, access-controlled and encrypted; "
                 "peers must be secured by the same keystore's CA)")
      ->envname("NEURODMC_SECURITY");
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
  if (!options.security.empty()) participant.security = CheckedSecurityFiles(options.security);
  return participant;
}

dds::SecurityFiles CheckedSecurityFiles(const std::string& enclave) {
  keystore::RequireValidEnclave(enclave);
  const keystore::EnclaveReport identity = keystore::InspectEnclave(enclave);
  spdlog::info("DDS Security: {} (role {}, valid until {}) from {}", identity.subject,
               identity.role, identity.expires, enclave);
  const keystore::EnclavePaths paths = keystore::EnclavePathsIn(enclave);
  return {paths.identity_ca.string(),    paths.certificate.string(), paths.private_key.string(),
          paths.permissions_ca.string(), paths.governance.string(),  paths.permissions.string()};
}

}  // namespace neurodmc::process
