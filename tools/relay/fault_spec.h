#pragma once

#include <cstdint>
#include <string>

namespace neurodmc::relay {

/// What a faulty path does to the samples that cross it: each sample meets at most one
/// fault, drawn from these shares (their sum at most 1; the rest goes through as sent).
struct FaultSpec {
  double loss = 0.0;       ///< share of samples dropped
  double duplicate = 0.0;  ///< share of samples sent twice
  double reorder = 0.0;    ///< share held back and sent after the next sample
  double delay = 0.0;      ///< share held back and sent after `delay_samples` more samples
  int delay_samples = 2;   ///< how many later samples overtake a delayed one
  std::uint64_t seed = 1;  ///< the same seed and arrivals give the same faults

  bool any() const { return loss > 0.0 || duplicate > 0.0 || reorder > 0.0 || delay > 0.0; }
};

/// @throws config::ConfigError (naming the option) for a share outside [0, 1], shares that
///         add up to more than 1, or a delay of fewer than 1 sample.
void Validate(const FaultSpec& spec);

/// One line for the log: "loss 10 %, duplicate 5 %, ..." or "none".
std::string Describe(const FaultSpec& spec);

}  // namespace neurodmc::relay
