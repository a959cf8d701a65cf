// The plant's input from the wire: ControlAction records, decoded as Fast DDS's reader
// decodes them, offered to the loop's mailbox as the reader's listener offers them
// (plant::OfferControl), and the held control applied to the simulator as the simulated
// source applies it (absolute u minus the steady state). The first byte picks the plant:
// the paper's Wood-Berry column or the Williams-Otto reactor.
//
// Beyond crashes and sanitizer reports, it checks after every record:
// - the held control is always finite and of the plant's length (the hold refuses the rest);
// - a sample the simulator accepts leaves a finite measurement (the plant publishes it);
//   one it refuses leaves the measurement as it was.
#include <spdlog/spdlog.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "control_actionPubSubTypes.h"
#include "plant/app/fast_dds_plant_ports.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/wire_records.h"
#include "tools/config/plant_file.h"

namespace neurodmc::fuzz {
namespace {

const std::string kLoopId = "fuzz";

const config::PlantFile& PlantFileOf(bool williams_otto) {
  static const config::PlantFile wood_berry = config::LoadPlantFile(
      std::string(NEURODMC_SOURCE_DIR) + "/plant/models/wood_berry_paper.yaml");
  static const config::PlantFile reactor =
      config::LoadPlantFile(std::string(NEURODMC_SOURCE_DIR) + "/plant/models/williams_otto.yaml");
  return williams_otto ? reactor : wood_berry;
}

}  // namespace
}  // namespace neurodmc::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc;
  using namespace neurodmc::fuzz;
  if (size == 0) return 0;
  // Built once each (the reactor's steady state is solved at construction), reset per input.
  static const std::unique_ptr<plant::Plant> simulators[2] = {config::MakePlant(PlantFileOf(false)),
                                                              config::MakePlant(PlantFileOf(true))};
  const bool williams_otto = (data[0] & 1) != 0;
  const config::PlantFile& file = PlantFileOf(williams_otto);
  const config::SteadyState steady = config::SteadyStateOf(file);
  plant::Plant* simulator = simulators[williams_otto ? 1 : 0].get();
  simulator->Reset();
  plant::ControlMailbox mailbox(steady.inputs);
  Eigen::VectorXd u = steady.inputs;
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(simulator->num_disturbances());
  std::uint64_t sample = 0;
  for (const WireRecord& record : SplitRecords(data + 1, size - 1)) {
    neurodmc::ControlAction action;
    if (!Decode<neurodmc::ControlActionPubSubType>(record, &action)) continue;
    static_cast<void>(
        plant::OfferControl(action, kLoopId, &mailbox, std::chrono::steady_clock::now()));
    // The plant's next sample, with whatever control it holds (answered or not).
    static_cast<void>(mailbox.Take(sample, &u));
    NEURODMC_FUZZ_EXPECT(u.size() == simulator->num_inputs() && u.allFinite(),
                         "the held control is finite and of the plant's length");
    const Eigen::VectorXd before = simulator->output();
    if (simulator->Advance(u - steady.inputs, d) == plant::AdvanceStatus::kOk) {
      NEURODMC_FUZZ_EXPECT(simulator->output().allFinite(),
                           "an accepted sample leaves a finite measurement");
    } else {
      NEURODMC_FUZZ_EXPECT(simulator->output() == before,
                           "a refused sample leaves the measurement as it was");
    }
    ++sample;
  }
  return 0;
}
