#pragma once

#include <chrono>
#include <cstdint>

namespace neurodmc::bench {

/// One burst through a lossy link (neurodmc-bench-repair).
struct RepairTrialOptions {
  int domain = 0;
  int loops = 100;         ///< loops sampled together
  int rounds = 5;          ///< samples of each loop, written back to back
  double loss = 0.05;      ///< share of the packets carrying user data that the link drops
  std::uint32_t seed = 1;  ///< of the drops
  std::chrono::milliseconds timeout{10000};  ///< how long to wait for the last sample
};

/// What came of it.
struct RepairTrial {
  int dropped = 0;        ///< packets the link dropped (first sends and repairs)
  int received = 0;       ///< distinct samples the reader got
  bool complete = false;  ///< every sample, within the timeout
  double seconds = 0.0;   ///< from the last write to the last sample (or to the timeout)
};

/// A writer of the shipped control-path profile sends loops × rounds Measurements through
/// a UDPv4 transport that drops a share of the packets carrying user data (Fast DDS's test
/// transport, seeded), to a reader of the shipped profile over plain UDPv4, both in this
/// process: how long the reliable protocol takes to repair what was lost. A reader hands a
/// writer's samples over in order, so every loop waits for a lost sample. Intra-process
/// delivery is switched off for the whole process while the trial runs (samples between two
/// participants of one process would bypass the transport), so run nothing else on DDS
/// meanwhile. The QoS profile file is the usual one ($NEURODMC_QOS_FILE to compare another).
/// @throws std::runtime_error when Fast DDS refuses an entity or the two never match.
RepairTrial RunRepairTrial(const RepairTrialOptions& options);

}  // namespace neurodmc::bench
