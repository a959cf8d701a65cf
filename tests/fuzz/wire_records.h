#pragma once

// A fuzz input as a sequence of wire messages, each as a reader's payload holds it: one byte
// naming the topic, two bytes of length (little-endian), then that many bytes of CDR with
// their encapsulation. A last record cut short takes what is left. The seed corpus is
// written the same way (tests/fuzz/write_seed_corpus.cc), so that mutations start from
// messages a reader accepts.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "idl/guarded_type_support.h"

namespace neurodmc::fuzz {

struct WireRecord {
  std::uint8_t topic = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

inline std::vector<WireRecord> SplitRecords(const std::uint8_t* data, std::size_t size) {
  std::vector<WireRecord> records;
  std::size_t at = 0;
  while (at < size) {
    WireRecord record;
    record.topic = data[at++];
    std::size_t length = 0;
    if (at < size) length = data[at++];
    if (at < size) length |= static_cast<std::size_t>(data[at++]) << 8;
    record.data = data + at;
    record.size = length < size - at ? length : size - at;
    at += record.size;
    records.push_back(record);
  }
  return records;
}

/// Decodes a record as the topic's reader does (the type support our readers register,
/// idl/guarded_type_support.h, whose deserialize Fast DDS calls on every sample it
/// receives). False: the reader drops it.
template <class PubSubType, class Message>
bool Decode(const WireRecord& record, Message* message) {
  static dds::GuardedPubSubType<PubSubType> type;  // its key buffer is allocated once
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(record.size));
  if (record.size > 0) std::memcpy(payload.data, record.data, record.size);
  payload.length = static_cast<std::uint32_t>(record.size);
  return type.deserialize(&payload, message);
}

/// The bytes of a record holding @p message, as a writer serializes it.
template <class PubSubType, class Message>
std::vector<std::uint8_t> Encode(std::uint8_t topic, Message message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) return {};
  std::vector<std::uint8_t> bytes = {topic, static_cast<std::uint8_t>(payload.length & 0xff),
                                     static_cast<std::uint8_t>(payload.length >> 8)};
  bytes.insert(bytes.end(), payload.data, payload.data + payload.length);
  return bytes;
}

}  // namespace neurodmc::fuzz
