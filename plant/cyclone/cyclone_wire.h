#pragma once

// Between Eigen vectors and idlc's sequences and bounded strings, without copies where the
// sample only lives for one write (cf. idl/wire_vector.h on the Fast DDS side).

#include <dds/dds.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstring>
#include <string>

#include "plant/cyclone/cyclone_types.h"  // idlc's dds_sequence_double

namespace neurodmc::cyclone {

/// A sequence that lends `values`' storage to one write: Cyclone only reads it, and never
/// frees it (_release = false). `values` must outlive the write.
inline dds_sequence_double LendSequence(const Eigen::VectorXd& values) {
  dds_sequence_double sequence;
  sequence._maximum = static_cast<uint32_t>(values.size());
  sequence._length = static_cast<uint32_t>(values.size());
  sequence._buffer = const_cast<double*>(values.data());  // read-only use, see above
  sequence._release = false;
  return sequence;
}

/// A read-only view of a received sequence, valid while its sample is on loan.
inline Eigen::Map<const Eigen::VectorXd> ViewSequence(const dds_sequence_double& sequence) {
  return {sequence._buffer, static_cast<Eigen::Index>(sequence._length)};
}

/// Copies `text` into an idlc string<N> member (char[N + 1]), truncated as fastddsgen's
/// fixed_string<N> does.
template <std::size_t kSize>
void CopyBoundedString(const std::string& text, char (&out)[kSize]) {
  const std::size_t n = std::min(text.size(), kSize - 1);
  std::memcpy(out, text.data(), n);
  out[n] = '\0';
}

}  // namespace neurodmc::cyclone
