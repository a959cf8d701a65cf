#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <fastrtps/utils/fixed_size_string.hpp>
#include <string_view>

namespace neurodmc::dds {

/// The longest loop id the wire carries (`@key string<64> loop_id`, idl/README.md).
inline constexpr std::size_t kMaxLoopIdLength = 64;

/// A wire message's loop id as a view: no copy, no allocation; valid while the message is.
/// For the per-sample path, where `loop_id().to_string()` would allocate.
inline std::string_view LoopIdView(
    const eprosima::fastrtps::fixed_string<kMaxLoopIdLength>& loop_id) {
  return {loop_id.c_str(), loop_id.size()};
}

/// Writes @p loop_id (cut at kMaxLoopIdLength characters) into a wire loop id, without
/// allocating. Not fixed_string::assign(data, n): in Fast DDS 2.9 it copies n characters and
/// no terminating NUL, while the wire reads up to the NUL, so a message reused for loop "a"
/// after loop "abc" went out as "abc"'s. Assigning a terminated C string copies the NUL too.
inline void SetLoopId(std::string_view loop_id,
                      eprosima::fastrtps::fixed_string<kMaxLoopIdLength>* wire) {
  char terminated[kMaxLoopIdLength + 1];
  const std::size_t n = std::min(loop_id.size(), kMaxLoopIdLength);
  std::memcpy(terminated, loop_id.data(), n);
  terminated[n] = '\0';
  *wire = terminated;
}

}  // namespace neurodmc::dds
