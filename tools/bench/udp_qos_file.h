#pragma once

#include <string>

namespace neurodmc::bench {

/// A copy of the shipped QoS file in which the UDPv4-only participant profile is the
/// default one, so that every process (they all create dds::kParticipantProfile) uses UDP
/// loopback instead of shared memory. The file is removed when this goes out of scope.
class UdpQosFile {
 public:
  /// Writes @p path from @p shipped (the QoS file every process would find).
  /// @throws std::runtime_error when @p shipped lacks one of the two profiles or a file
  ///         cannot be read or written.
  UdpQosFile(const std::string& shipped, std::string path);
  ~UdpQosFile();
  UdpQosFile(const UdpQosFile&) = delete;
  UdpQosFile& operator=(const UdpQosFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace neurodmc::bench
