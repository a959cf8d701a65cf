#pragma once

// The domain governance every neurodmc keystore signs (OMG DDS Security 1.1 schema, as
// Fast DDS 2.9 reads it): on domains 0..230 only authenticated participants with
// permissions join; discovery, liveliness and every topic's metadata and data are
// encrypted; every topic's readers and writers need a grant.

#include <string>

namespace neurodmc::keystore {

/// The domains that the governance and the permissions cover: 0..230. Fast DDS allows
/// domains up to 232, but Cyclone DDS refuses a governance or permissions file that names a
/// domain above 230 ("Can not parse governance file"), and one keystore serves both.
inline constexpr int kFirstSecuredDomain = 0;
inline constexpr int kLastSecuredDomain = 230;

/// The governance document (XML text).
std::string GovernanceXml();

}  // namespace neurodmc::keystore
