#include "cold_feed_pattern.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace mixing_tank {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

PatternKind ParsePatternKind(const std::string& name) {
  if (name == "steps") return PatternKind::kSteps;
  if (name == "sine") return PatternKind::kSine;
  if (name == "hold") return PatternKind::kHold;
  throw std::invalid_argument("unknown pattern '" + name + "' (expected steps, sine or hold)");
}

double ColdFeedPattern::At(double t_min) const {
  // The phase within the cycle; the small offset keeps t = 15.0 in the second quarter.
  const double phase = std::fmod(t_min + 1e-9, kCycleMin) / kCycleMin;
  switch (kind_) {
    case PatternKind::kSteps: {
      // Ends at the steady state, so every cycle starts from where the first one did.
      static constexpr std::array<double, 4> kOffsets{4.0, -3.0, 3.0, 0.0};
      return steady_state_ +
             kOffsets[static_cast<std::size_t>(phase * kOffsets.size()) % kOffsets.size()];
    }
    case PatternKind::kSine:
      return steady_state_ + 4.0 * std::sin(2.0 * kPi * phase);
    case PatternKind::kHold:
      return steady_state_;
  }
  return steady_state_;
}

}  // namespace mixing_tank
