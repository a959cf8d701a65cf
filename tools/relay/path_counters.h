#pragma once

#include <cstdint>

namespace neurodmc::relay {

/// What a faulty path did, since it started. Every sample received is, in the end, sent
/// (once, or twice when duplicated), dropped, lost to a blackout, or still held.
struct PathCounters {
  std::uint64_t received = 0;        ///< samples that came in
  std::uint64_t sent = 0;            ///< writes made on the far side (a duplicate counts twice)
  std::uint64_t dropped = 0;         ///< lost on purpose (the loss share)
  std::uint64_t duplicated = 0;      ///< sent a second time
  std::uint64_t reordered = 0;       ///< held back behind the next sample
  std::uint64_t delayed = 0;         ///< held back behind several samples
  std::uint64_t overflowed = 0;      ///< to be held, but the hold was full: sent at once
  std::uint64_t blacked_out = 0;     ///< received, or held, while the path forwarded nothing
  std::uint64_t write_failures = 0;  ///< writes the far side refused
};

}  // namespace neurodmc::relay
