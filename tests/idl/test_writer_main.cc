// neurodmc_idl_test_writer DOMAIN LOOP_ID PARENT_PID
//
// A measurement writer in a process of its own, for the liveliness test: it publishes
// MakeMeasurement(LOOP_ID, k) every 20 ms over UDP only (so that the kill -9 the test ends
// it with leaves no shared-memory segment behind), and exits by itself when its parent is
// gone or after 60 s, so that a failed test leaves no writer running.
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include "idl/participant.h"
#include "idl/typed_writer.h"
#include "tests/idl/test_support.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DOMAIN LOOP_ID PARENT_PID\n", argv[0]);
    return 2;
  }
  const pid_t parent = static_cast<pid_t>(std::atol(argv[3]));
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) return 3;  // The parent died before prctl took effect.
  try {
    neurodmc::dds::ParticipantOptions options;
    options.profile = neurodmc::dds::kParticipantUdpProfile;
    options.name = "neurodmc_idl_test_writer";
    neurodmc::dds::Participant participant(std::atoi(argv[1]), options);
    neurodmc::dds::TypedWriter<neurodmc::Measurement> writer(participant);
    const std::string loop = argv[2];
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (std::uint64_t k = 0; std::chrono::steady_clock::now() < end && getppid() == parent; ++k) {
      if (!writer.Write(neurodmc::dds::testing::MakeMeasurement(loop, k))) {
        std::fprintf(stderr, "write %llu failed\n", static_cast<unsigned long long>(k));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the publishing period
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "neurodmc_idl_test_writer: %s\n", e.what());
    return 1;
  }
  return 0;
}
