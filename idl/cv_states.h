#pragma once

#include <cstdint>
#include <vector>

namespace neurodmc::dds {

/// The codes of ControllerStatus.cv_state (idl/controller_status.idl), for readers of the
/// status: the controller's CvState (controller/cv_health.h) sends them.
inline constexpr const char* kCvStateNames[] = {"GOOD", "PRED", "DROP", "SHED"};

/// The name of CV @p i's state in @p states: "-" when not known, "?" for a reserved code.
inline const char* CvStateName(const std::vector<std::uint8_t>& states, std::size_t i) {
  if (i >= states.size()) return "-";
  return states[i] < std::size(kCvStateNames) ? kCvStateNames[states[i]] : "?";
}

}  // namespace neurodmc::dds
