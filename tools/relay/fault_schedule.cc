#include "tools/relay/fault_schedule.h"

#include <random>

namespace neurodmc::relay {

namespace {

Rng StreamOf(std::uint64_t seed, std::uint64_t stream) {
  // seed_seq's mixing is fixed by the standard: the same faults on every platform.
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(stream)};
  return Rng(sequence);
}

}  // namespace

const char* ToString(Fate fate) {
  switch (fate) {
    case Fate::kForward:
      return "forward";
    case Fate::kDrop:
      return "drop";
    case Fate::kDuplicate:
      return "duplicate";
    case Fate::kReorder:
      return "reorder";
    case Fate::kDelay:
      return "delay";
  }
  return "unknown";
}

FaultSchedule::FaultSchedule(const FaultSpec& spec, std::uint64_t stream)
    : spec_(spec), rng_(StreamOf(spec.seed, stream)) {}

Fate FaultSchedule::Next() {
  // One draw per sample even on a clean path: the fates of a run do not shift when one
  // share changes from zero.
  double draw = UniformReal(rng_, 0.0, 1.0);
  if ((draw -= spec_.loss) < 0.0) return Fate::kDrop;
  if ((draw -= spec_.duplicate) < 0.0) return Fate::kDuplicate;
  if ((draw -= spec_.reorder) < 0.0) return Fate::kReorder;
  if ((draw -= spec_.delay) < 0.0) return Fate::kDelay;
  return Fate::kForward;
}

int FaultSchedule::HoldFor(Fate fate) const {
  if (fate == Fate::kReorder) return 1;
  if (fate == Fate::kDelay) return spec_.delay_samples;
  return 0;
}

}  // namespace neurodmc::relay
