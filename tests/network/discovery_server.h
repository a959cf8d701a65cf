#pragma once

// A Fast DDS Discovery Server for a test: started as a process of its own, ended by PID.
//
// `fastdds discovery -i 0 -l ADDRESS -p PORT` (fastdds-tools) is a Python wrapper that runs
// fast-discovery-server as its child and does not pass SIGTERM on: ending the wrapper's PID
// leaves the server running. So the test runs fast-discovery-server itself, with the same
// arguments (the wrapper finds it beside itself, as we do on $PATH).

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/network/program_path.h"
#include "tests/support/wait_until.h"
#include "tools/process/child_process.h"

namespace neurodmc::testing {

// A UDP port of its own for each test process (the PID) and each server in it (offset).
// 7400 + 250 k + 200 is a port of domain k's range that the standard RTPS mapping gives to
// no participant (participant ids would have to reach 95), and k < 100 keeps it below the
// ephemeral ports (32768 and up) that the kernel hands out to other sockets.
inline int DiscoveryServerTestPort(int offset = 0) {
  const int k = 20 + static_cast<int>((getpid() * 7 + offset) % 80);
  return 7400 + 250 * k + 200;
}

// The fast-discovery-server binary; throws when fastdds-tools is missing.
inline std::string DiscoveryServerBinary() {
  const std::string path = FindOnPath("fast-discovery-server");
  if (path.empty()) {
    throw std::runtime_error(
        "fast-discovery-server is not on PATH: install fastdds-tools (it provides "
        "`fastdds discovery`)");
  }
  return path;
}

// fast-discovery-server has no SIGTERM handler: ChildProcess::Stop's SIGTERM ends it at once
// (128 + 15), where a hung server would need the SIGKILL that follows (128 + 9).
inline constexpr int kServerEndedBySigterm = 128 + SIGTERM;

// Server id 0 (the GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 that Participant's
// --discovery-server clients expect) listening on ADDRESS:PORT over UDPv4.
class DiscoveryServer {
 public:
  // @p prefix runs the server elsewhere, e.g. {ip, "netns", "exec", NAME}: that execs, so the
  // PID is still the server's own.
  DiscoveryServer(std::string address, int port, std::string log_path,
                  std::vector<std::string> prefix = {})
      : address_(std::move(address)),
        port_(port),
        log_path_(Fresh(std::move(log_path))),
        process_(Command(prefix, address_, port_), log_path_) {}

  // "ADDRESS:PORT", the value of --discovery-server.
  std::string locator() const { return address_ + ":" + std::to_string(port_); }
  process::ChildProcess& process() { return process_; }
  std::string Log() const {
    std::ifstream in(log_path_);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  // Waits until the server reports that it runs (it has bound its port); false if it ended
  // (e.g. the port is taken) or the timeout passed.
  bool WaitUntilRunning(std::chrono::milliseconds timeout) {
    return WaitUntil(
               [&] {
                 return process_.Finished() || Log().find("Server is running") != std::string::npos;
               },
               timeout) &&
           !process_.Finished();
  }

 private:
  // The log is appended to: a stale "Server is running" must not count.
  static std::string Fresh(std::string path) {
    std::remove(path.c_str());
    return path;
  }
  static std::vector<std::string> Command(std::vector<std::string> argv, const std::string& address,
                                          int port) {
    argv.insert(argv.end(),
                {DiscoveryServerBinary(), "-i", "0", "-l", address, "-p", std::to_string(port)});
    return argv;
  }

  std::string address_;
  int port_;
  std::string log_path_;
  process::ChildProcess process_;
};

}  // namespace neurodmc::testing
