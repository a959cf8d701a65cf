#pragma once

// A capture of the UDP packets of one DDS domain on the loopback interface, by tcpdump (run
// as a child and ended by PID), and a search of what it caught for given bytes: the proof
// that a secured loop puts no plaintext on the wire, and that an unsecured one does.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/integration/process_test_support.h"
#include "tests/network/program_path.h"
#include "tools/process/child_process.h"

namespace neurodmc::testing {

// The RTPS port range of a domain (the standard mapping: PB 7400, DG 250): every discovery
// and user-traffic port of its participants, multicast and unicast.
inline std::string DomainPortFilter(int domain) {
  const int base = 7400 + 250 * domain;
  return "udp portrange " + std::to_string(base) + "-" + std::to_string(base + 249);
}

class PacketCapture {
 public:
  // Starts tcpdump on `lo` for @p domain's ports, writing to @p pcap_path, and waits until it
  // listens. Call ready() after: it is false when tcpdump is missing or may not capture.
  PacketCapture(const std::string& pcap_path, int domain)
      : pcap_path_(pcap_path), log_path_(pcap_path + ".log") {
    const std::string tcpdump = FindOnPath("tcpdump");
    if (tcpdump.empty()) {
      why_not_ = "tcpdump is not installed (Debian package tcpdump)";
      return;
    }
    // -U: each packet is written as it comes, so that what Stop() reads is complete;
    // -s 0: whole packets; -n: no name lookups.
    child_.emplace(std::vector<std::string>{tcpdump, "-i", "lo", "-n", "-U", "-s", "0", "-w",
                                            pcap_path_, DomainPortFilter(domain)},
                   log_path_);
    ready_ =
        WaitUntil([&] { return FileContains(log_path_, "listening on") || child_->Finished(); },
                  std::chrono::seconds(20));
    ready_ = ready_ && !child_->Finished();
    if (!ready_) why_not_ = "tcpdump did not start capturing:\n" + ReadFile(log_path_);
  }
  ~PacketCapture() {
    if (child_) child_->Stop();
  }
  PacketCapture(const PacketCapture&) = delete;
  PacketCapture& operator=(const PacketCapture&) = delete;

  bool ready() const { return ready_; }
  const std::string& why_not() const { return why_not_; }

  // Ends tcpdump (SIGTERM: it flushes and closes the file) and returns the capture's bytes.
  std::string Stop() {
    if (child_) child_->Stop();
    std::ifstream in(pcap_path_, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // tcpdump's own count of the packets it caught ("N packets captured"), after Stop().
  std::string Report() const { return ReadFile(log_path_); }

 private:
  std::string pcap_path_;
  std::string log_path_;
  std::optional<process::ChildProcess> child_;
  bool ready_ = false;
  std::string why_not_;
};

// The 8 bytes of @p value as CDR puts a double on the wire of this (little-endian) machine.
inline std::string EncodedDouble(double value) {
  std::string bytes(sizeof value, '\0');
  std::memcpy(bytes.data(), &value, sizeof value);
  return bytes;
}

// How many of @p needles occur in @p haystack.
inline long CountFound(const std::string& haystack, const std::vector<std::string>& needles) {
  return static_cast<long>(std::count_if(needles.begin(), needles.end(), [&](const std::string& n) {
    return haystack.find(n) != std::string::npos;
  }));
}

}  // namespace neurodmc::testing
