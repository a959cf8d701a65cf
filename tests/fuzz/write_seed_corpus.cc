// Writes the fuzzers' seed corpus (tests/fuzz/corpus/<fuzzer>/): inputs a reader accepts,
// from which libFuzzer's mutations start. Run it after a change to the wire or to a file
// format, and commit what it writes:
//   build/asan/tests/neurodmc_fuzz_write_seed_corpus tests/fuzz/corpus
// Wire seeds are records (wire_records.h) made from the test's wire samples; file seeds are
// the shipped scenario and plant files, and files written by our own writers.
#include <sqlite3.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "control_actionPubSubTypes.h"
#include "controller/app/controller_checkpoint.h"
#include "controller/step_response_model.h"
#include "disturbancePubSubTypes.h"
#include "measurementPubSubTypes.h"
#include "operator_commandPubSubTypes.h"
#include "set_pointPubSubTypes.h"
#include "tests/controller/wood_berry_fixture.h"
#include "tests/fuzz/wire_records.h"
#include "tests/monitor/monitor_test_support.h"
#include "tests/support/wire_samples.h"
#include "tools/modeling/plant_step_response.h"
#include "tools/monitor/monitor.h"
#include "tools/monitor/sample_log.h"

namespace {

namespace fs = std::filesystem;
using neurodmc::fuzz::Encode;
using Bytes = std::vector<std::uint8_t>;

void Put(const fs::path& file, const Bytes& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}
void Append(Bytes* to, const Bytes& bytes) { to->insert(to->end(), bytes.begin(), bytes.end()); }

Bytes Measurement(std::uint64_t k, std::vector<double> y, std::vector<double> applied = {}) {
  neurodmc::Measurement m = neurodmc::testing::WireMeasurement("fuzz", k, 3.0 * k, std::move(y));
  m.applied_u(std::move(applied));
  return Encode<neurodmc::MeasurementPubSubType>(0, m);
}
Bytes Disturbance(std::uint64_t k, double d) {
  return Encode<neurodmc::DisturbancePubSubType>(
      1, neurodmc::testing::WireDisturbance("fuzz", k, 3.0 * k, {d}));
}
Bytes SetPoint(double a, double b) {
  return Encode<neurodmc::SetPointPubSubType>(2,
                                              neurodmc::testing::WireSetPoint("fuzz", 0.0, {a, b}));
}
Bytes Command(std::uint64_t id, neurodmc::CommandKind kind) {
  neurodmc::OperatorCommand c;
  c.loop_id("fuzz");
  c.id(id);
  c.command(kind);
  return Encode<neurodmc::OperatorCommandPubSubType>(3, c);
}
const Bytes kTick = {4, 0, 0};

void ControllerInputs(const fs::path& folder) {
  // Triggered: a set point, ten lockstep samples, a duplicate, one out of order, commands.
  Bytes run = {0};
  Append(&run, SetPoint(96.5, 0.6));
  for (std::uint64_t k = 0; k < 10; ++k) {
    Append(&run, Disturbance(k, 2.45 + 0.1 * static_cast<double>(k % 3)));
    Append(&run, Measurement(k, {96.0 + 0.01 * k, 0.5 - 0.01 * k}));
  }
  Append(&run, Measurement(9, {96.1, 0.49}));
  Append(&run, Measurement(4, {96.1, 0.49}));
  Append(&run, Command(1, neurodmc::LEARNING_OFF));
  Append(&run, Command(2, neurodmc::MANUAL));
  Append(&run, Command(3, neurodmc::AUTO));
  Append(&run, Command(4, neurodmc::RESET_WEIGHTS));
  Put(folder / "triggered", run);
  // With readback: the applied MVs, once as sent, once clipped.
  Bytes readback = {0};
  for (std::uint64_t k = 0; k < 6; ++k) {
    Append(&readback, Disturbance(k, 2.45));
    Append(&readback, Measurement(k, {96.0, 0.5}, {1.95, 1.71 + (k == 3 ? 0.5 : 0.0)}));
  }
  Put(folder / "readback", readback);
  // Clocked: samples and ticks interleaved, one tick with nothing new.
  Bytes clocked = {1};
  for (std::uint64_t k = 0; k < 6; ++k) {
    Append(&clocked, Disturbance(k, 2.45));
    Append(&clocked, Measurement(k, {96.0, 0.5}));
    Append(&clocked, kTick);
  }
  Append(&clocked, kTick);
  Put(folder / "clocked", clocked);
}

void PlantControl(const fs::path& folder) {
  for (int plant = 0; plant < 2; ++plant) {
    // Wood-Berry's MVs near 1.95 / 1.71 lb/min; Williams-Otto's F_a 1.8 kg/s, T_r 654 °R.
    const std::vector<double> u0 =
        plant == 0 ? std::vector<double>{1.95, 1.71} : std::vector<double>{1.8, 654.0};
    Bytes run = {static_cast<std::uint8_t>(plant)};
    for (std::uint64_t k = 0; k < 8; ++k) {
      std::vector<double> u = u0;
      u[0] += 0.01 * static_cast<double>(k);
      Append(&run,
             Encode<neurodmc::ControlActionPubSubType>(
                 0, neurodmc::testing::WireControlAction("fuzz", k, 3.0 * k, u0, {0.0, 0.0}, u)));
    }
    Put(folder / (plant == 0 ? "wood_berry" : "williams_otto"), run);
  }
}

Bytes FileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

void CopyAll(const fs::path& from, const std::string& extension, const fs::path& to) {
  for (const auto& entry : fs::directory_iterator(from)) {
    if (entry.path().extension() == extension)
      Put(to / entry.path().filename(), FileBytes(entry.path()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " CORPUS-FOLDER (tests/fuzz/corpus)\n";
    return 2;
  }
  const fs::path corpus = argv[1];
  const fs::path source = NEURODMC_SOURCE_DIR;
  ControllerInputs(corpus / "controller_inputs");
  PlantControl(corpus / "plant_control");
  CopyAll(source / "tools" / "scenarios", ".yaml", corpus / "scenario_file");
  CopyAll(source / "plant" / "models", ".yaml", corpus / "plant_file");

  // A checkpoint of a Wood-Berry node after a few samples, and a bare weight file.
  neurodmc::controller::ControllerNode node(neurodmc::testing::WoodBerryNeuralDmc(true), true);
  for (std::uint64_t k = 0; k < 5; ++k) {
    static_cast<void>(node.OnDisturbance(k, Eigen::VectorXd::Constant(1, 0.3)));
    static_cast<void>(node.OnMeasurement(k, 3.0 * k, Eigen::Vector2d(0.1, -0.2)));
  }
  const fs::path scratch = fs::temp_directory_path() / "neurodmc-seed-corpus";
  fs::create_directories(scratch);
  const auto& network = node.controller().learner().network();
  neurodmc::controller::SaveCheckpoint((scratch / "c").string(), network, node.memory(), "fuzz",
                                       neurodmc::learner::Durability::kAtomicOnly);
  Put(corpus / "checkpoint_file" / "checkpoint", FileBytes(scratch / "c"));
  // The same closed with "end" alone, as older builds wrote it: a mutation of a file with a
  // checksum is refused by it, one of this loads, so the fuzzer reaches the restore too.
  const Bytes sealed = FileBytes(scratch / "c");
  const std::string text(sealed.begin(), sealed.end());
  const std::string legacy = text.substr(0, text.rfind("end ")) + "end\n";
  Put(corpus / "checkpoint_file" / "checkpoint_without_checksum",
      Bytes(legacy.begin(), legacy.end()));
  neurodmc::learner::SaveWeights(network, (scratch / "w").string(), {},
                                 neurodmc::learner::Durability::kAtomicOnly);
  Put(corpus / "checkpoint_file" / "weights", FileBytes(scratch / "w"));

  // The paper's Wood-Berry model as a step-response CSV, cut to 12 coefficients (small
  // inputs mutate faster; the reader's paths are the same).
  neurodmc::controller::WriteStepResponseCsv(
      neurodmc::modeling::SampleStepResponse(neurodmc::testing::WoodBerryPaper(), 3.0, 12),
      (scratch / "m.csv").string());
  Put(corpus / "step_response_csv" / "wood_berry.csv", FileBytes(scratch / "m.csv"));

  const std::string pattern = "time,d1,r1,r2\n0,0,0,0\n30,0.2,0.1,0\n60,-0.1,0.1,-0.05\n90,0,0,0\n";
  Put(corpus / "pattern_csv" / "steps.csv", Bytes(pattern.begin(), pattern.end()));
  const std::string bare = "time,d1\n0,0\n9,1.5\n21,0\n";
  Put(corpus / "pattern_csv" / "disturbance_only.csv", Bytes(bare.begin(), bare.end()));

  // A small sample log: four samples of one loop, every topic.
  {
    using namespace neurodmc::monitor;
    using namespace neurodmc::monitor::testing;
    const fs::path db = scratch / "log.sqlite";
    fs::remove(db);
    SampleLog log(db.string(), SmallMeta("fuzz"));
    Monitor monitor({"fuzz", false, SmallShape(4)}, &log);
    monitor.Receive(MakeSetPoint("fuzz", 0.0, 0.5, 0.25));
    for (std::uint64_t k = 0; k < 4; ++k) {
      monitor.Receive(MakeDisturbance("fuzz", k));
      monitor.Receive(MakeMeasurement("fuzz", k));
      monitor.Receive(MakeControlAction("fuzz", k));
      monitor.Receive(MakeStatus("fuzz", k));
    }
    monitor.Finish();
    log.Close();
    // Rewritten with SQLite's smallest pages, out of WAL mode: a few kilobytes, not 64, so
    // that mutations land in the log's content rather than in empty pages.
    sqlite3* handle = nullptr;
    if (sqlite3_open(db.string().c_str(), &handle) != SQLITE_OK ||
        sqlite3_exec(handle, "PRAGMA journal_mode=DELETE; PRAGMA page_size=512; VACUUM;", nullptr,
                     nullptr, nullptr) != SQLITE_OK) {
      std::cerr << "cannot shrink the sample log: " << sqlite3_errmsg(handle) << "\n";
      return 1;
    }
    sqlite3_close(handle);
    Put(corpus / "sample_log" / "four_samples.sqlite", FileBytes(db));
  }
  fs::remove_all(scratch);
  std::cout << "wrote the seed corpus into " << corpus.string() << "\n";
  return 0;
}
