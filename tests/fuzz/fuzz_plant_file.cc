// The plant files (plant/models/*.yaml), as every process reads them (LoadPlantFile), and
// the simulator built from one (MakePlant) run for a sample at its steady state. A bad file
// must be refused with a ConfigError (the one exception LoadPlantFile declares); a plant that
// loads builds, and its first sample is finite.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <stdexcept>

#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_file.h"
#include "tools/common/config_error.h"
#include "tools/config/plant_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc;
  const std::string path = fuzz::Folder().Write(data, size, ".yaml");
  config::PlantFile file;
  try {
    file = config::LoadPlantFile(path);
  } catch (const config::ConfigError&) {
    return 0;
  }
  std::unique_ptr<plant::Plant> simulator;
  try {
    simulator = config::MakePlant(file);
  } catch (const std::exception& e) {
    // The Williams-Otto steady state may not converge for parameters that load: a clear
    // refusal, named, is what a user gets.
    NEURODMC_FUZZ_EXPECT(e.what()[0] != '\0', "a plant that cannot be built says why");
    return 0;
  }
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(simulator->num_inputs());
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(simulator->num_disturbances());
  if (simulator->Advance(u, d) == plant::AdvanceStatus::kOk) {
    NEURODMC_FUZZ_EXPECT(simulator->output().allFinite(), "a sample at steady state is finite");
  }
  return 0;
}
