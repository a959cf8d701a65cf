#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <cstddef>
#include <string>

namespace neurodmc::dds {

/// A DataWriter's GUID, as a reader sees it (SampleInfo::publication_handle) or as the writer
/// has it (TypedWriter::publication_handle()), in 32 hex digits: one id per writer, which
/// orders writers as their GUIDs. Written into @p id, whose capacity is reused: after the
/// first call on a string, no allocation (the per-sample path of a hot standby, which hears
/// the primary's status every sample).
inline void FormatWriterId(const eprosima::fastrtps::rtps::InstanceHandle_t& handle,
                           std::string* id) {
  static constexpr char kDigits[] = "0123456789abcdef";
  id->resize(32);
  for (std::size_t i = 0; i < 16; ++i) {  // the 12-octet GUID prefix, then the entity id
    (*id)[2 * i] = kDigits[handle.value[i] >> 4];
    (*id)[2 * i + 1] = kDigits[handle.value[i] & 0x0f];
  }
}

/// FormatWriterId into a new string. Allocates: not for a per-sample path.
inline std::string WriterId(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  std::string id;
  FormatWriterId(handle, &id);
  return id;
}

}  // namespace neurodmc::dds
