#include "tools/keystore/governance_xml.h"

namespace neurodmc::keystore {

Protection ParseProtection(const std::string& text) {
  if (text == "full") return Protection::kFull;
  if (text == "payload") return Protection::kPayload;
  throw std::invalid_argument("unknown protection '" + text + "': full or payload");
}

std::string GovernanceXml(Protection protection) {
  // rtps_protection_kind NONE: the payloads (and in full, the submessages) are already
  // encrypted per topic, and whole-message protection would only add a second encryption
  // on every datagram.
  const std::string metadata = protection == Protection::kFull ? "ENCRYPT" : "NONE";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range>
          <min>)" +
         std::to_string(kFirstSecuredDomain) +
         R"(</min>
          <max>)" +
         std::to_string(kLastSecuredDomain) +
         R"(</max>
        </id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>)" +
         metadata + R"(</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

}  // namespace neurodmc::keystore
