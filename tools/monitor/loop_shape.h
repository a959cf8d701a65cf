#pragma once

#include <stdexcept>
#include <string>

namespace neurodmc::monitor {

/// What the monitor must know about a loop to join its topics and sum its ISE: the sizes
/// of its vectors, the sample time T of Eq. ISE = T·Σ(r − y)², and the cycle length.
struct LoopShape {
  int num_outputs = 0;
  int num_inputs = 0;
  int num_disturbances = 0;
  double sample_time = 0.0;  ///< in the plant's time unit
  int cycle_samples = 0;     ///< samples per cycle; sequence 0 is the first of cycle 1

  /// @throws std::invalid_argument with the offending sizes.
  void Check() const {
    if (num_outputs <= 0 || num_inputs <= 0 || num_disturbances < 0 || !(sample_time > 0.0) ||
        cycle_samples <= 0) {
      throw std::invalid_argument("bad loop shape: outputs = " + std::to_string(num_outputs) +
                                  ", inputs = " + std::to_string(num_inputs) +
                                  ", disturbances = " + std::to_string(num_disturbances) +
                                  ", sample time = " + std::to_string(sample_time) +
                                  ", cycle samples = " + std::to_string(cycle_samples));
    }
  }
};

}  // namespace neurodmc::monitor
