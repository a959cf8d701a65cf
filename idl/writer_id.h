#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <cstddef>
#include <cstdio>
#include <string>

namespace neurodmc::dds {

/// A DataWriter's GUID, as a reader sees it (SampleInfo::publication_handle) or as the writer
/// has it (DataWriter::get_instance_handle()), in 32 hex digits: one id per writer, which
/// orders writers as their GUIDs. Allocates: not for a per-sample path.
inline std::string WriterId(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  std::string id;
  id.reserve(32);
  char digits[3];
  for (std::size_t i = 0; i < 16; ++i) {  // the 12-octet GUID prefix, then the entity id
    std::snprintf(digits, sizeof digits, "%02x", static_cast<unsigned>(handle.value[i]));
    id += digits;
  }
  return id;
}

}  // namespace neurodmc::dds
