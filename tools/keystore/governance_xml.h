#pragma once

// The domain governance every neurodmc keystore signs (OMG DDS Security 1.1 schema, as
// Fast DDS 2.9 reads it): on domains 0..230 only authenticated participants with
// permissions join; discovery, liveliness and every topic's metadata and data are
// encrypted; every topic's readers and writers need a grant.

#include <stdexcept>
#include <string>

namespace neurodmc::keystore {

/// The domains that the governance and the permissions cover: 0..230. Fast DDS allows
/// domains up to 232, but Cyclone DDS refuses a governance or permissions file that names a
/// domain above 230 ("Can not parse governance file"), and one keystore serves both.
inline constexpr int kFirstSecuredDomain = 0;
inline constexpr int kLastSecuredDomain = 230;

/// What the governance protects besides discovery and liveliness (always encrypted).
enum class Protection {
  /// Every topic's submessages (metadata: sequence numbers, key hashes, heartbeats) and its
  /// payloads encrypted: what every vendor's participant can join, Cyclone DDS too.
  kFull,
  /// Payloads encrypted, submessages in the clear: about 1.7 times the unsecured round trip
  /// instead of 2.5 (Fast DDS 2.9). A Cyclone DDS 0.10 reader then never gets a Fast DDS
  /// writer's data (plant/cyclone/README.md): for loops of Fast DDS processes only.
  kPayload,
};

/// "full" or "payload"; @throws std::invalid_argument for another.
Protection ParseProtection(const std::string& text);

/// The governance document (XML text).
std::string GovernanceXml(Protection protection = Protection::kFull);

}  // namespace neurodmc::keystore
