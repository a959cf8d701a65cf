#pragma once

// Two hosts on one machine: two network namespaces joined by a veth pair, each with its
// own loopback and one address on a /24 of its own. Nothing but that cable joins them.
// Names and addresses come from the PID, so parallel test processes do not meet.
// RAII: the destructor deletes both namespaces (the veth pair goes with them), also when
// the test fails; a constructor that fails half-way deletes what it made.

#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "tests/network/program_path.h"
#include "tests/support/run_command.h"

namespace neurodmc::testing {

// `ip netns add` was refused: no root, no CAP_SYS_ADMIN, or a container that forbids
// namespaces. The one reason a network test skips.
class NamespacesForbidden : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One end of the pair: the namespace, its interface and its address.
struct NamespaceHost {
  std::string name;
  std::string device;
  std::string address;
};

class NetworkNamespacePair {
 public:
  // Multicast needs a route: without one, sending to 239.255.0.1 (SIMPLE discovery) fails
  // with "network unreachable", and only unicast (e.g. a Discovery Server) crosses.
  enum class Multicast { kRouted, kUnrouted };

  // @throws NamespacesForbidden if the machine forbids namespaces, std::runtime_error with
  //         the failing command and its output for anything else.
  explicit NetworkNamespacePair(Multicast multicast) {
    const long id = static_cast<long>(getpid());
    const std::string subnet =
        "10." + std::to_string(1 + (id / 256) % 254) + "." + std::to_string(id % 256) + ".";
    a_ = {"neurodmc-" + std::to_string(id) + "-a", "nd" + std::to_string(id) + "a", subnet + "1"};
    b_ = {"neurodmc-" + std::to_string(id) + "-b", "nd" + std::to_string(id) + "b", subnet + "2"};
    ip_ = FindOnPath("ip");
    if (ip_.empty()) throw std::runtime_error("`ip` is not on PATH: install iproute2");
    // Leftovers of an earlier process with this PID that was killed before its cleanup.
    RunCommand(ip_ + " netns del " + a_.name, true);
    RunCommand(ip_ + " netns del " + b_.name, true);
    const CommandResult added = RunCommand(ip_ + " netns add " + a_.name, true);
    if (added.exit_code != 0) {
      throw NamespacesForbidden("this machine forbids network namespaces (`ip netns add` said: " +
                                Trimmed(added.output) + ")");
    }
    created_.push_back(a_.name);
    try {
      Run("netns add " + b_.name);
      created_.push_back(b_.name);
      Run("link add " + a_.device + " netns " + a_.name + " type veth peer name " + b_.device +
          " netns " + b_.name);
      for (const NamespaceHost* host : {&a_, &b_}) {
        Run("-n " + host->name + " link set lo up");
        Run("-n " + host->name + " addr add " + host->address + "/24 dev " + host->device);
        Run("-n " + host->name + " link set " + host->device + " up");
        if (multicast == Multicast::kRouted) {
          Run("-n " + host->name + " route add 224.0.0.0/4 dev " + host->device);
        }
      }
    } catch (...) {
      DeleteNamespaces();
      throw;
    }
  }
  ~NetworkNamespacePair() { DeleteNamespaces(); }
  NetworkNamespacePair(const NetworkNamespacePair&) = delete;
  NetworkNamespacePair& operator=(const NetworkNamespacePair&) = delete;

  const NamespaceHost& a() const { return a_; }
  const NamespaceHost& b() const { return b_; }

  // The argv prefix that runs a program in @p host's namespace. `ip netns exec` execs the
  // program (no fork), so the PID that ChildProcess gets and ends is the program's own.
  std::vector<std::string> In(const NamespaceHost& host) const {
    return {ip_, "netns", "exec", host.name};
  }

  // Whether process @p pid runs in @p host's namespace (same network namespace inode).
  static bool Runs(pid_t pid, const NamespaceHost& host) {
    struct stat of_process {
    }, of_namespace{};
    return stat(("/proc/" + std::to_string(pid) + "/ns/net").c_str(), &of_process) == 0 &&
           stat(("/run/netns/" + host.name).c_str(), &of_namespace) == 0 &&
           of_process.st_ino == of_namespace.st_ino && of_process.st_dev == of_namespace.st_dev;
  }

 private:
  static std::string Trimmed(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    return text;
  }
  void Run(const std::string& arguments) const {
    const CommandResult result = RunCommand(ip_ + " " + arguments, true);
    if (result.exit_code != 0) {
      throw std::runtime_error("`ip " + arguments + "` failed: " + Trimmed(result.output));
    }
  }
  // A namespace whose processes are all gone disappears with its interfaces; the test ends
  // its processes (by PID) before this runs.
  void DeleteNamespaces() {
    for (const std::string& name : created_) RunCommand(ip_ + " netns del " + name, true);
    created_.clear();
  }

  std::string ip_;
  NamespaceHost a_, b_;
  std::vector<std::string> created_;
};

}  // namespace neurodmc::testing
