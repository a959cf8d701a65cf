// The checkpoint file: the weights and a ControllerNode's memory, bit for bit, and old
// weight files; clear errors for files that are cut short, garbled or of another loop.
#include "controller/app/controller_checkpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "learner/weight_file.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/support/test_folder.h"

namespace neurodmc::controller {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// Bit for bit, so that −0 and 0 differ.
::testing::AssertionResult SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure()
           << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  }
  if (std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) != 0) {
    return ::testing::AssertionFailure() << "\n" << a << "\nvs\n" << b;
  }
  return ::testing::AssertionSuccess();
}

void ExpectSameMemory(const NodeMemory& a, const NodeMemory& b) {
  EXPECT_TRUE(SameBits(a.dmc.free_response, b.dmc.free_response));
  EXPECT_TRUE(SameBits(a.dmc.u_dmc, b.dmc.u_dmc));
  EXPECT_TRUE(SameBits(a.dmc.last_disturbance, b.dmc.last_disturbance));
  ASSERT_EQ(a.learner.has_value(), b.learner.has_value());
  if (a.learner) {
    EXPECT_TRUE(SameBits(a.learner->bpp.history, b.learner->bpp.history));
    EXPECT_EQ(a.learner->bpp.newest, b.learner->bpp.newest);
    EXPECT_TRUE(SameBits(a.learner->bpp.input, b.learner->bpp.input));
    EXPECT_EQ(a.learner->has_previous, b.learner->has_previous);
    ASSERT_EQ(a.learner->previous_pass.size(), b.learner->previous_pass.size());
    for (std::size_t l = 0; l < a.learner->previous_pass.size(); ++l) {
      EXPECT_TRUE(SameBits(a.learner->previous_pass[l], b.learner->previous_pass[l])) << l;
    }
  }
  EXPECT_TRUE(SameBits(a.u, b.u));
  EXPECT_TRUE(SameBits(a.in_force, b.in_force));
  EXPECT_TRUE(SameBits(a.u_network, b.u_network));
  EXPECT_TRUE(SameBits(a.point.outputs, b.point.outputs));
  EXPECT_TRUE(SameBits(a.point.inputs, b.point.inputs));
  EXPECT_TRUE(SameBits(a.point.disturbances, b.point.disturbances));
  EXPECT_EQ(a.point.capture_outputs, b.point.capture_outputs);
  EXPECT_EQ(a.point.capture_inputs, b.point.capture_inputs);
  EXPECT_EQ(a.point.capture_disturbances, b.point.capture_disturbances);
  ASSERT_EQ(a.setpoint.has_value(), b.setpoint.has_value());
  if (a.setpoint) {
    EXPECT_TRUE(SameBits(*a.setpoint, *b.setpoint));
  }
  EXPECT_EQ(a.last_used, b.last_used);
  EXPECT_EQ(a.first_step, b.first_step);
  EXPECT_EQ(a.last_move_trusted, b.last_move_trusted);
  EXPECT_EQ(a.automatic, b.automatic);
  EXPECT_EQ(a.learning, b.learning);
  const NodeCounters& c = a.counters;
  const NodeCounters& d = b.counters;
  EXPECT_EQ(c.samples, d.samples);
  EXPECT_EQ(c.rejected, d.rejected);
  EXPECT_EQ(c.late, d.late);
  EXPECT_EQ(c.held, d.held);
  EXPECT_EQ(c.overridden, d.overridden);
  EXPECT_EQ(c.rollbacks, d.rollbacks);
  EXPECT_EQ(c.constrained, d.constrained);
  EXPECT_EQ(c.qp_failures, d.qp_failures);
  EXPECT_EQ(c.guarded, d.guarded);
}

void ExpectSameWeights(const learner::Mlp& a, const learner::Mlp& b) {
  ASSERT_EQ(a.layer_sizes(), b.layer_sizes());
  ASSERT_EQ(a.has_bias(), b.has_bias());
  for (std::size_t l = 0; l < a.weights().size(); ++l) {
    EXPECT_TRUE(SameBits(a.weights()[l], b.weights()[l])) << "layer " << l;
  }
}

// Values a short decimal form would not carry back.
Eigen::VectorXd Awkward(int n, double offset) {
  Eigen::VectorXd v(n);
  const double specials[] = {1.0 / 3.0,
                             std::numeric_limits<double>::denorm_min(),
                             -0.0,
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(),
                             0.1,
                             -2.5e-300};
  for (int i = 0; i < n; ++i) v[i] = specials[i % 7] + (i % 7 < 3 ? 0.0 : offset * i);
  return v;
}

// Every field set, none to its default.
NodeMemory EveryField() {
  NodeMemory m;
  m.dmc = {Awkward(80, 1e-3), Awkward(2, 2e-3), Awkward(1, 3e-3)};
  learner::LearnerMemory learner;
  learner.bpp.history = Eigen::MatrixXd(1, 4);
  learner.bpp.history << 1.0 / 7.0, -0.0, 3.25, std::numeric_limits<double>::denorm_min();
  learner.bpp.newest = 2;
  learner.bpp.input = Awkward(4, 4e-3);
  learner.has_previous = true;
  learner.previous_pass = {Awkward(4, 5e-3), Awkward(10, 6e-3), Awkward(2, 7e-3)};
  m.learner = learner;
  m.u = Awkward(2, 8e-3);
  m.in_force = Awkward(2, 9e-3) * 0.5;
  m.u_network = Awkward(2, 1e-2) * -1.0;
  m.point = {Eigen::Vector2d(96.25, 0.5),
             Eigen::Vector2d(1.95, 1.71),
             Eigen::VectorXd::Constant(1, 2.45),
             true,
             true,
             true};
  m.setpoint = Eigen::Vector2d(96.0 + 1.0 / 3.0, 0.4999999999999999);
  m.last_used = std::numeric_limits<std::uint64_t>::max() - 1;
  m.first_step = false;
  m.last_move_trusted = true;
  m.automatic = false;
  m.learning = true;
  m.counters = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  return m;
}

learner::Mlp Network() {
  learner::Mlp network({4, 10, 2});
  network.InitializeRandom(3, 0.4);
  network.mutable_weights()[0](0, 0) = -0.0;
  network.mutable_weights()[1](1, 9) = 1.0 / 3.0;
  return network;
}

class ControllerCheckpointTest : public ::testing::Test {
 protected:
  std::string folder_ = testing::TestFolder("controller-checkpoint");
  std::string path_ = folder_ + "/checkpoint.txt";

  // Loading @p path must throw std::runtime_error naming the file and @p reason.
  static void ExpectLoadError(const std::string& path, const std::string& reason) {
    try {
      LoadCheckpoint(path);
      ADD_FAILURE() << "expected std::runtime_error for " << path;
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("'" + path + "'"), std::string::npos) << message;
      EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
  }
};

TEST_F(ControllerCheckpointTest, EveryFieldComesBackBitForBit) {
  const NodeMemory memory = EveryField();
  const learner::Mlp network = Network();
  SaveCheckpoint(path_, network, memory, "wood berry/100%");
  EXPECT_EQ(ReadText(path_).substr(0, 19), "neurodmc-weights 2\n");
  const Checkpoint loaded = LoadCheckpoint(path_);
  EXPECT_EQ(loaded.loop_id, "wood berry/100%");
  ExpectSameWeights(loaded.network, network);
  ASSERT_TRUE(loaded.memory.has_value());
  ExpectSameMemory(*loaded.memory, memory);

  // The other values of the optional and boolean fields.
  NodeMemory other = memory;
  other.learner.reset();
  other.setpoint.reset();
  other.last_used.reset();
  other.first_step = true;
  other.last_move_trusted = false;
  other.automatic = true;
  other.learning = false;
  other.point.capture_inputs = false;
  SaveCheckpoint(path_, network, other, "a", learner::Durability::kAtomicOnly);
  const Checkpoint again = LoadCheckpoint(path_);
  EXPECT_EQ(again.loop_id, "a");
  ExpectSameMemory(*again.memory, other);
  // And the learner's own reader takes the weights of a checkpoint (--weights FILE).
  ExpectSameWeights(learner::LoadWeights(path_), network);
}

TEST_F(ControllerCheckpointTest, ANodeRestoredFromTheFileGoesOnBitForBit) {
  ControllerNode original(testing::WoodBerryNeuralDmc(true), true);
  original.OnSetPoint(Eigen::Vector2d(0.5, -0.2));
  auto sample = [](int k) {
    return std::make_pair(Eigen::Vector2d(0.3 * std::sin(0.1 * k), 0.2 * std::cos(0.07 * k)),
                          Eigen::VectorXd::Constant(1, 0.5 * std::sin(0.05 * k)).eval());
  };
  Eigen::VectorXd applied = Eigen::Vector2d::Zero();
  for (int k = 0; k < 50; ++k) {
    const auto [y, d] = sample(k);
    original.OnDisturbance(k, d);
    const auto out = original.OnMeasurement(k, 3.0 * k, y, applied);
    ASSERT_TRUE(out && out->stepped);
    applied = *out->u;
  }
  SaveCheckpoint(path_, original.controller().learner().network(), original.memory(), "loop");
  const Checkpoint loaded = LoadCheckpoint(path_);

  ControllerNode restarted(testing::WoodBerryNeuralDmc(true), false);
  ASSERT_EQ(MemoryMisfit(*loaded.memory, restarted), "");
  restarted.mutable_controller().mutable_learner().mutable_network() = loaded.network;
  restarted.Restore(*loaded.memory);
  // A re-offer of the last sample is answered with the same control.
  const auto [y49, d49] = sample(49);
  const auto again = restarted.OnMeasurement(49, 147.0, y49, applied);
  ASSERT_TRUE(again && again->publish_control && !again->stepped);
  EXPECT_TRUE(SameBits(*again->u, original.u()));
  for (int k = 50; k < 100; ++k) {
    const auto [y, d] = sample(k);
    original.OnDisturbance(k, d);
    restarted.OnDisturbance(k, d);
    const auto a = original.OnMeasurement(k, 3.0 * k, y, applied);
    const auto b = restarted.OnMeasurement(k, 3.0 * k, y, applied);
    ASSERT_TRUE(a && b && a->stepped && b->stepped);
    ASSERT_TRUE(SameBits(*a->u, *b->u)) << "sample " << k;
    applied = *a->u;
  }
  ExpectSameWeights(restarted.controller().learner().network(),
                    original.controller().learner().network());
  EXPECT_EQ(restarted.counters().samples, original.counters().samples);
}

TEST_F(ControllerCheckpointTest, AnOldWeightFileLoadsAsTheWeightsAlone) {
  const learner::Mlp network = Network();
  learner::SaveWeights(network, path_);
  EXPECT_EQ(ReadText(path_).substr(0, 19), "neurodmc-weights 1\n");
  const Checkpoint loaded = LoadCheckpoint(path_);
  ExpectSameWeights(loaded.network, network);
  EXPECT_FALSE(loaded.memory.has_value());
  EXPECT_EQ(loaded.loop_id, "");
}

TEST_F(ControllerCheckpointTest, AFileCutShortAnywhereGivesAClearError) {
  SaveCheckpoint(path_, Network(), EveryField(), "loop");
  const std::string full = ReadText(path_);
  const std::string cut = folder_ + "/cut.txt";
  const std::size_t memory = full.find("node_memory");
  ASSERT_NE(memory, std::string::npos);
  for (const std::size_t length :
       {std::size_t{0}, std::size_t{7}, full.size() / 4, memory, memory + 5,
        (memory + full.size()) / 2, full.size() - 5, full.size() - 2}) {
    SCOPED_TRACE("length " + std::to_string(length) + " of " + std::to_string(full.size()));
    WriteText(cut, full.substr(0, length));
    ExpectLoadError(cut, "");
  }
  WriteText(cut, full.substr(0, full.rfind("end ")));  // without its closing "end"
  ExpectLoadError(cut, "ends where 'end' was expected");
  ExpectLoadError(folder_ + "/absent.txt", "No such file");
}

TEST_F(ControllerCheckpointTest, AGarbledMemoryNamesTheLineAndTheReason) {
  SaveCheckpoint(path_, Network(), EveryField(), "loop");
  const std::string full = ReadText(path_);
  const std::string broken = folder_ + "/broken.txt";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = full;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    // Closed with "end" alone, as an older build wrote it: the checksum would refuse the
    // change first, and the memory's own checks are what is tested here.
    WriteText(broken, text.substr(0, text.rfind("end ")) + "end\n");
  };
  with("last_used 18446744073709551614", "last_used -1");
  ExpectLoadError(broken, "'-1' in 'last_used' is not a count");
  with("\nu 2 ", "\nu 3 ");
  ExpectLoadError(broken, "wrong count: 'u' says 3 values, the line has 2");
  with("in_force 2 ", "in_force 1 ");
  ExpectLoadError(broken, "'in_force' says 1 values, the line has 2");
  with("point.outputs 2 96.25", "point.outputs 2 nan");
  ExpectLoadError(broken, "non-finite value 'nan' in 'point.outputs'");
  with("point.inputs 2 ", "point.inputs 2 x");
  ExpectLoadError(broken, "in 'point.inputs' is not a number");
  with("automatic 0", "automatic 2");
  ExpectLoadError(broken, "'automatic' must be 0 or 1");
  with("first_step 0\n", "");
  ExpectLoadError(broken, "expected 'first_step', got 'last_move_trusted'");
  with("node_memory 1", "node_memory 7");
  ExpectLoadError(broken, "unsupported node memory version 7");
  with("counters.guarded 9\n", "counters.guarded 9\nsomething 1\n");
  ExpectLoadError(broken, "'something' after the node memory");
  with("learner.bpp.history 1 4 ", "learner.bpp.history 2 4 ");
  ExpectLoadError(broken, "'learner.bpp.history' is 2 x 4, the line has 4 values");
  // The line number is the file's.
  with("learning 1", "learning yes");
  std::size_t line = 1;
  for (std::size_t i = 0; i < full.find("learning 1"); ++i) line += full[i] == '\n' ? 1 : 0;
  ExpectLoadError(broken,
                  "line " + std::to_string(line) + ": malformed: 'learning' must be 0 or 1");
}

TEST_F(ControllerCheckpointTest, ANonFiniteMemoryIsNotWritten) {
  NodeMemory memory = EveryField();
  memory.in_force[1] = std::numeric_limits<double>::infinity();
  try {
    SaveCheckpoint(path_, Network(), memory, "loop");
    FAIL() << "a non-finite value was written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite value in 'in_force'"), std::string::npos)
        << e.what();
  }
}

// A memory of other sizes is refused: MemoryMisfit names the field, and Restore throws and
// changes nothing.
TEST_F(ControllerCheckpointTest, AMemoryOfOtherSizesIsRefused) {
  ControllerNode node(testing::WoodBerryNeuralDmc(true), true);
  EXPECT_EQ(MemoryMisfit(node.memory(), node), "");
  const NodeMemory before = node.memory();

  NodeMemory horizon = node.memory();
  horizon.dmc.free_response.conservativeResize(horizon.dmc.free_response.size() + 2);
  horizon.dmc.free_response.tail(2).setZero();
  EXPECT_NE(MemoryMisfit(horizon, node).find("DMC free response has"), std::string::npos)
      << MemoryMisfit(horizon, node);
  EXPECT_THROW(node.Restore(horizon), std::invalid_argument);

  NodeMemory plant = node.memory();
  plant.point.outputs = Eigen::Vector3d::Zero();
  EXPECT_NE(MemoryMisfit(plant, node)
                .find("with 3 CVs, 2 MVs and 1 measured disturbances; this "
                      "one has 2, 2 and 1"),
            std::string::npos)
      << MemoryMisfit(plant, node);
  EXPECT_THROW(node.Restore(plant), std::invalid_argument);

  NodeMemory pass = node.memory();
  pass.learner->previous_pass[1] = Eigen::VectorXd::Zero(12);
  EXPECT_NE(MemoryMisfit(pass, node).find("layers 4 12 2, this loop's network 4 10 2"),
            std::string::npos)
      << MemoryMisfit(pass, node);
  EXPECT_THROW(node.Restore(pass), std::invalid_argument);

  NodeMemory no_network = node.memory();
  no_network.learner.reset();
  EXPECT_NE(MemoryMisfit(no_network, node), "");
  EXPECT_THROW(node.Restore(no_network), std::invalid_argument);
  ExpectSameMemory(node.memory(), before);  // nothing changed
}

}  // namespace
}  // namespace neurodmc::controller
