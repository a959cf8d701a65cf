// The weight and checkpoint files (learner/weight_file.h, controller_checkpoint.h), as a
// controller reads them at start (--checkpoint, --weights), and what it does with one that
// loads: the network into a Wood-Berry node when its shape fits, the memory restored when it
// fits (MemoryMisfit), then one sample stepped. A bad file must be refused with a
// runtime_error naming the reason (the one exception they declare); one that loads holds
// finite weights, and the node restored from it answers with finite MVs.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include "controller/app/controller_checkpoint.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace neurodmc;
  static const controller::ControllerNode prototype(testing::WoodBerryNeuralDmc(true), true);
  const std::string path = fuzz::Folder().Write(data, size, ".weights");
  std::optional<controller::Checkpoint> loaded;
  try {
    loaded = controller::LoadCheckpoint(path);
  } catch (const std::runtime_error&) {
    return 0;
  }
  const controller::Checkpoint& checkpoint = *loaded;
  for (const Eigen::MatrixXd& w : checkpoint.network.weights()) {
    NEURODMC_FUZZ_EXPECT(w.allFinite(), "a loaded network has finite weights");
  }
  const learner::Mlp& expected = prototype.controller().learner().network();
  if (checkpoint.network.layer_sizes() != expected.layer_sizes() ||
      checkpoint.network.has_bias() != expected.has_bias()) {
    return 0;  // the loop builder refuses it with a ConfigError
  }
  controller::ControllerNode node = prototype;
  node.mutable_controller().mutable_learner().mutable_network() = checkpoint.network;
  std::uint64_t next = 0;
  if (checkpoint.memory && controller::MemoryMisfit(*checkpoint.memory, node).empty()) {
    node.Restore(*checkpoint.memory);
    if (checkpoint.memory->last_used) next = *checkpoint.memory->last_used + 1;
  }
  static_cast<void>(node.OnDisturbance(next, Eigen::VectorXd::Constant(1, 0.3)));
  const std::optional<controller::NodeOutput> out =
      node.OnMeasurement(next, 3.0 * static_cast<double>(next), Eigen::Vector2d(0.1, -0.2));
  if (out && out->u != nullptr) {
    NEURODMC_FUZZ_EXPECT(out->u->allFinite(), "a restored node answers with finite MVs");
  }
  return 0;
}
