#pragma once

#include <cstdint>

#include "common/random.h"
#include "tools/relay/fault_spec.h"

namespace neurodmc::relay {

/// What happens to one sample on a faulty path.
enum class Fate {
  kForward,    ///< sent on as it came
  kDrop,       ///< lost
  kDuplicate,  ///< sent twice
  kReorder,    ///< held back behind the next sample
  kDelay,      ///< held back behind FaultSpec::delay_samples samples
};

/// The name of a fate, for logs and summaries ("drop", ...).
const char* ToString(Fate fate);

/// The seeded fault of every sample of one path, in arrival order: one uniform draw per
/// sample against the spec's shares. Each path has its own stream of the seed, so the faults
/// of one topic do not depend on how many samples another topic carried.
class FaultSchedule {
 public:
  /// @p spec must be valid (Validate); @p stream tells the paths of one relay apart.
  FaultSchedule(const FaultSpec& spec, std::uint64_t stream);

  /// The fate of the next sample.
  Fate Next();
  /// How many later samples overtake a sample of @p fate: 1 for kReorder, delay_samples for
  /// kDelay, 0 otherwise.
  int HoldFor(Fate fate) const;

 private:
  FaultSpec spec_;
  Rng rng_;
};

}  // namespace neurodmc::relay
