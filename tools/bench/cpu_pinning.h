#pragma once

namespace neurodmc::bench {

/// Where the loop benchmark runs: this process on one CPU, both peers on another, so that
/// both series get the same placement (unpinned, each peer keeps whatever placement it
/// happened to get for the whole run, which on 2 cores moved the ratio by ±15 %).
struct BenchCpus {
  int plant = -1;  ///< this process; -1: not pinned
  int peers = -1;  ///< the controller and the echo; -1: not pinned
  bool pinned() const { return plant >= 0; }
};

/// Pins this process (its calling thread now, and so every thread started after) to the
/// first CPU it may use, and names the second for the peers. Pins nothing when fewer than
/// two CPUs are allowed.
/// @throws std::runtime_error when the pinning fails.
BenchCpus PinForBench();

}  // namespace neurodmc::bench
