#pragma once

// One process's permissions document (OMG DDS Security 1.1 schema, as Fast DDS 2.9 reads
// it): one grant for the certificate's subject, valid as long as the certificate, on
// domains 0..230, allowing its role's topics by name and denying everything else. And the
// reading back of such a document, for `check`.

#include <string>
#include <vector>

#include "tools/keystore/roles.h"
#include "tools/keystore/validity.h"

namespace neurodmc::keystore {

/// The permissions of @p grant_name: @p subject (RFC 2253, as SubjectRfc2253 prints the
/// certificate's) may publish and subscribe to what @p role lists, during @p validity.
std::string PermissionsXml(const std::string& grant_name, const std::string& subject,
                           const Validity& validity, const Role& role);

/// What `check` needs of a permissions document (its first grant).
struct PermissionsGrant {
  std::string subject_name;
  std::string not_before;  ///< as written
  std::string not_after;
  std::vector<std::string> publish;  ///< topics of every allow rule
  std::vector<std::string> subscribe;
  std::string default_action;  ///< "DENY" or "ALLOW"
  int grant_count = 0;
};

/// Reads @p xml. @throws std::runtime_error saying what is missing or malformed.
PermissionsGrant ParsePermissions(const std::string& xml);

}  // namespace neurodmc::keystore
