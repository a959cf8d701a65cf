#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace neurodmc::controller {

/// What a controller hears of another controller of a loop it serves: one of its
/// ControllerStatus samples, without the transport's types. It is what the arbitration (one
/// controller per loop) and a hot standby's watch on the primary need.
struct OtherControllerStatus {
  std::string writer;                 ///< its status writer: an id that orders writers
  std::uint64_t sequence_number = 0;  ///< the sample the status answers
  std::uint64_t samples = 0;          ///< the samples it has used
  std::uint32_t drive_term = 0;       ///< ControllerStatus.drive_term
  bool accepted = false;              ///< whether it used the sample
  /// The step's split and d̂: a standby that steps the same inputs computes the same.
  std::vector<double> delta_u_model, delta_u_disturbance, disturbance_estimate;
};

}  // namespace neurodmc::controller
