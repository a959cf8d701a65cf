// The disturbance-pattern CSV (`--disturbance-csv`, scenario patterns), as ReadPatternCsv
// reads it for one disturbance and two set points at a sample time of 3 min. A bad file must
// be refused with a runtime_error naming the file and the line; a pattern that loads has at
// least one sample, finite values, and the shape asked for.
#include <cstdint>
#include <stdexcept>

#include "plant/signal_pattern.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc;
  const std::string path = fuzz::Folder().Write(data, size, ".csv");
  try {
    const plant::SignalSchedule pattern = plant::ReadPatternCsv(path, 3.0, 1, 2);
    NEURODMC_FUZZ_EXPECT(pattern.num_samples() >= 1, "a pattern has a sample");
    NEURODMC_FUZZ_EXPECT(pattern.disturbance.cols() == 1 && pattern.setpoint.cols() == 2 &&
                             pattern.setpoint.rows() == pattern.disturbance.rows(),
                         "a pattern has the shape asked for");
    NEURODMC_FUZZ_EXPECT(pattern.disturbance.allFinite() && pattern.setpoint.allFinite(),
                         "a pattern is finite");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
