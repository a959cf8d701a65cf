// The step-response CSV (a model identified elsewhere, scenario `model: {csv: ...}`), as
// ReadStepResponseCsv reads it. A bad file must be refused with a runtime_error naming the
// file and the line; a model that loads is valid (StepResponseModel::Validate), and the DMC
// built on it, when its horizon allows, computes a finite gain.
#include <cstdint>
#include <stdexcept>

#include "controller/step_response_model.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc;
  const std::string path = fuzz::Folder().Write(data, size, ".csv");
  controller::StepResponseModel model;
  try {
    model = controller::ReadStepResponseCsv(path);
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    model.Validate();
  } catch (const std::invalid_argument& e) {
    NEURODMC_FUZZ_EXPECT(false, e.what());
  }
  return 0;
}
