#pragma once

// The type support every reader and writer of ours registers: the generated PubSubType,
// with a deserialize that refuses a malformed payload instead of throwing.
//
// Why: fastddsgen 2.3's deserialize catches only Fast CDR's NotEnoughMemoryException. A
// payload whose encapsulation header names no CDR kind makes Fast CDR throw
// BadParamException out of it (read_encapsulation), and Fast DDS calls deserialize on its
// receive thread, where nothing of ours can catch it: one malformed sample from the network
// could end the process (found by tests/fuzz, fuzz_controller_inputs). Returning false makes
// Fast DDS drop the sample, as it drops one cut short.

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <new>

namespace neurodmc::dds {

template <class Generated>
class GuardedPubSubType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::bad_alloc&) {  // a sequence length the payload cannot back
      return false;
    }
  }
};

}  // namespace neurodmc::dds
