// The scenario files (tools/scenarios/*.yaml): the whole scenario as the controller, the
// experiments and the launcher read it (LoadScenario), and the plant's part as the plant
// reads it (LoadPlantScenario), then the DMC model it asks for (BuildModel). A bad file
// must be refused with a ConfigError naming the file (the one exception they declare, which
// every process turns into exit code 2); anything else escaping, a crash, a hang or running
// out of memory is a finding. A model that builds is valid (finite, consistent sizes).
#include <cstdint>
#include <stdexcept>

#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_file.h"
#include "tools/config/config_node.h"
#include "tools/config/plant_scenario.h"
#include "tools/config/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc;
  const std::string path = fuzz::Folder().Write(data, size, ".yaml");
  try {
    const config::Scenario scenario = config::LoadScenario(path);
    const controller::StepResponseModel model = config::BuildModel(scenario);
    try {
      model.Validate();
    } catch (const std::invalid_argument& e) {
      NEURODMC_FUZZ_EXPECT(false, e.what());
    }
  } catch (const config::ConfigError&) {
  }
  try {
    static_cast<void>(config::LoadPlantScenario(path));
  } catch (const config::ConfigError&) {
  }
  return 0;
}
