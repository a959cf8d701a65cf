// neurodmc-cyclone-plant (Cyclone DDS) in closed loop with neurodmc-controller (Fast DDS).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "plant/cyclone/cyclone_entities.h"
#include "tests/integration/process_test_support.h"
#include "tests/support/test_domain.h"

namespace neurodmc::testing {
namespace {

using namespace std::chrono_literals;

// Its exit code; one still running after `timeout` is stopped (and fails the test).
int ExitCode(process::ChildProcess& child, std::chrono::seconds timeout) {
  const std::optional<int> code = child.Wait(timeout);
  return code ? *code : child.Stop();
}

// An unsecured Cyclone participant on a loop's domain that keeps what it hears of the loop:
// the measurements and disturbances of the plant, and the controls of the controller.
class Outsider {
 public:
  Outsider(int domain, std::string loop_id)
      : loop_id_(std::move(loop_id)),
        participant_(domain),
        measurements_(participant_),
        disturbances_(participant_),
        controls_(participant_) {}
  // The samples of the loop received (and not yet counted) since the last call. Each reader
  // keeps up to 1024 per loop.
  long TakePlantSamples() { return TakeOfLoop(measurements_) + TakeOfLoop(disturbances_); }
  long TakeControls() { return TakeOfLoop(controls_); }

 private:
  template <class T>
  long TakeOfLoop(cyclone::Reader<T>& reader) {
    long taken = 0;
    reader.Take([&](const T& sample) { taken += loop_id_ == sample.loop_id; });
    return taken;
  }

  std::string loop_id_;
  cyclone::Participant participant_;
  cyclone::Reader<neurodmc_Measurement> measurements_;
  cyclone::Reader<neurodmc_Disturbance> disturbances_;
  cyclone::Reader<neurodmc_ControlAction> controls_;
};

// Runs neurodmc-controller (Fast DDS) and neurodmc-cyclone-plant in lockstep for `cycles`
// cycles of 300 samples, each with its extra arguments, and checks what the loop must show
// however it is transported: every sample answered, none late or malformed, one controller,
// and the ISE of each cycle the in-process wb-train's, learning and ending at the set points. The
// plant's summary is left in folder/summary.json.
void ExpectLockstepLoopLearnsExactlyAsInProcess(const std::string& folder,
                                                const LoopCommand& command, int cycles,
                                                std::vector<std::string> controller_args,
                                                std::vector<std::string> plant_args) {
  const int samples = cycles * 300;  // 900-min cycles of 3-min samples
  controller_args.insert(controller_args.end(),
                         {"--samples", std::to_string(samples), "--checkpoint-every", "0"});
  plant_args.insert(plant_args.end(), {"--lockstep", "--cycles", std::to_string(cycles),
                                       "--summary", folder + "/summary.json"});
  process::ChildProcess controller(command("neurodmc-controller", controller_args),
                                   folder + "/controller.log");
  process::ChildProcess plant(command("neurodmc-cyclone-plant", plant_args), folder + "/plant.log");
  ASSERT_EQ(ExitCode(plant, 120s), 0) << ReadFile(folder + "/plant.log");
  ASSERT_EQ(ExitCode(controller, 30s), 0) << ReadFile(folder + "/controller.log");
  EXPECT_TRUE(FileContains(folder + "/controller.log",
                           "stopped after " + std::to_string(samples) + " samples (0 rejected"))
      << ReadFile(folder + "/controller.log");
  // It is the loop's only controller: it must know its own statuses for its own.
  EXPECT_FALSE(FileContains(folder + "/controller.log", "another controller"))
      << ReadFile(folder + "/controller.log");

  const nlohmann::json run = ReadJson(folder + "/summary.json");
  ASSERT_FALSE(run.is_discarded()) << ReadFile(folder + "/plant.log");
  EXPECT_EQ(run["samples"].get<long>(), samples);
  EXPECT_EQ(run["late"].get<long>(), 0);
  EXPECT_EQ(run["malformed_controls"].get<long>(), 0);
  std::cout << "discovery (Cyclone plant started after the controller): "
            << run["discovery_seconds"].get<double>() << " s\n";

  // The same samples as wb-train in-process: the same ISE, up to the rounding of the
  // absolute values on the wire (deviation + steady state, and back in the controller).
  const nlohmann::json reference = InProcessTraining(folder + "/in_process", cycles);
  const nlohmann::json& ise = run["ise_per_cycle"];
  ASSERT_EQ(ise.size(), static_cast<std::size_t>(cycles)) << run.dump();
  for (int c = 0; c < cycles; ++c) {
    const auto& expected = reference["ise_per_cycle"][c];
    ASSERT_EQ(ise[c].size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const double want = expected[i].get<double>();
      EXPECT_NEAR(ise[c][i].get<double>(), want, 1e-9 * std::abs(want))
          << "cycle " << c + 1 << " CV " << i;
    }
  }
  // Learning on the repeated pattern: the last cycle costs well under half the first (in
  // process 0.39 of it after 2 cycles, 0.26 after 4).
  EXPECT_LT(CycleTotal(ise[cycles - 1]), 0.5 * CycleTotal(ise[0])) << ise.dump();

  // The CVs end at their set points (x_D 96.25, x_B 0.5 mol%): within 0.02 mol%, against
  // disturbance excursions of a few tenths.
  const nlohmann::json &y = run["final_output"], &r = run["final_setpoint"];
  ASSERT_EQ(y.size(), 2u);
  EXPECT_DOUBLE_EQ(r[0].get<double>(), 96.25);
  EXPECT_DOUBLE_EQ(r[1].get<double>(), 0.5);
  for (std::size_t i = 0; i < y.size(); ++i) {
    EXPECT_NEAR(y[i].get<double>(), r[i].get<double>(), 0.02) << "CV " << i;
  }
}

TEST(CyclonePlantTest, LockstepLoopWithFastDdsControllerLearnsExactlyAsInProcess) {
  const int domain = TestDomain();
  const std::string loop_id = TestLoopId("cyclone");
  // What the secured test's outsider must not get, it gets here: the check can fail.
  Outsider outsider(domain, loop_id);
  // The outsider's readers are the plant's second: wait for the controller's too.
  ExpectLockstepLoopLearnsExactlyAsInProcess(
      TestFolder("cyclone_lockstep"), LoopCommand(domain, loop_id), 4, {}, {"--wait-readers", "2"});
  EXPECT_GT(outsider.TakePlantSamples(), 0);
  EXPECT_GT(outsider.TakeControls(), 0);
}

// The same loop under DDS Security (authentication, access control, encryption of
// discovery, liveliness and data), from a keystore of one CA: the plant on Cyclone's security
// plugins and the controller on Fast DDS's agree on the handshake, the keys and the
// protection, and a participant without security hears nothing of the loop.
// A keystore with a plant and a controller identity, each added with its own flags.
std::string MakeKeystore(const std::string& folder, const std::vector<std::string>& plant_flags,
                         const std::vector<std::string>& controller_flags) {
  const std::string keystore = folder + "/keystore";
  std::vector<std::string> plant = {"add", keystore, "plant", "--role", "plant"};
  plant.insert(plant.end(), plant_flags.begin(), plant_flags.end());
  std::vector<std::string> controller = {"add", keystore, "controller", "--role", "controller"};
  controller.insert(controller.end(), controller_flags.begin(), controller_flags.end());
  for (const auto& step : {std::vector<std::string>{"init", keystore}, plant, controller}) {
    std::vector<std::string> argv{Binary("neurodmc-keystore")};
    argv.insert(argv.end(), step.begin(), step.end());
    process::ChildProcess tool(argv, folder + "/keystore.log");
    EXPECT_EQ(ExitCode(tool, 60s), 0) << step[0] << ":\n" << ReadFile(folder + "/keystore.log");
  }
  return keystore;
}

TEST(CyclonePlantTest, SecuredLockstepLoopWithFastDdsControllerLearnsExactlyAsInProcess) {
  const std::string folder = TestFolder("cyclone_secured");
  // --cyclone: the plant requests the handshakes (see the test below).
  const std::string keystore = MakeKeystore(folder, {"--cyclone"}, {});
  ASSERT_FALSE(HasFailure());
  const int domain = TestDomain();
  const std::string loop_id = TestLoopId("cyclone-secured");
  Outsider outsider(domain, loop_id);
  // Two cycles: the handshakes and the encryption, not the learning, are what is new here.
  ExpectLockstepLoopLearnsExactlyAsInProcess(folder, LoopCommand(domain, loop_id), 2,
                                             {"--security", keystore + "/controller"},
                                             {"--security", keystore + "/plant"});
  EXPECT_EQ(ReadJson(folder + "/summary.json").value("secured", false), true)
      << ReadFile(folder + "/plant.log");
  EXPECT_EQ(outsider.TakePlantSamples(), 0);
  EXPECT_EQ(outsider.TakeControls(), 0);
}

// Why the Cyclone identity needs --cyclone (tools/keystore/handshake_order.h): given the
// lower GUID instead, the Fast DDS controller requests the handshake with DH+MODP-2048-256,
// whose public key Cyclone 0.10 cannot read, and the loop never forms.
TEST(CyclonePlantTest, SecuredHandshakeRequestedByFastDdsFailsInCyclone) {
  const std::string folder = TestFolder("cyclone_secured_wrong_order");
  const std::string keystore = MakeKeystore(folder, {}, {"--cyclone"});
  ASSERT_FALSE(HasFailure());
  const LoopCommand command(TestDomain(), TestLoopId("cyclone-order"));
  process::ChildProcess controller(
      command("neurodmc-controller", {"--security", keystore + "/controller"}),
      folder + "/controller.log");
  process::ChildProcess plant(
      command("neurodmc-cyclone-plant",
              {"--lockstep", "--cycles", "1", "--security", keystore + "/plant"}),
      folder + "/plant.log");
  EXPECT_EQ(ExitCode(plant, 60s), 3) << ReadFile(folder + "/plant.log");  // no controller
  EXPECT_TRUE(FileContains(folder + "/plant.log", "Failed to convert octet sequence to ASN1"))
      << ReadFile(folder + "/plant.log");
  controller.Stop();
}

// A second Fast DDS reader of the Cyclone plant's topics: the monitor joins the Cyclone
// measurements and set points with the controller's statuses, and its ISE is the plant's.
TEST(CyclonePlantTest, FastDdsMonitorRecordsTheCycloneLoop) {
  const int cycles = 2;
  const std::string samples = std::to_string(cycles * 300);
  const std::string folder = TestFolder("cyclone_monitor");
  const LoopCommand command(TestDomain(), TestLoopId("cyclone-mon"));
  process::ChildProcess monitor(
      command("neurodmc-monitor",
              {"--samples", samples, "--db", folder + "/monitor.sqlite", "--no-plots", "--view",
               "none", "--ready-file", folder + "/monitor.ready"}),
      folder + "/monitor.log");
  process::ChildProcess controller(
      command("neurodmc-controller", {"--samples", samples, "--checkpoint-every", "0"}),
      folder + "/controller.log");
  // The plant waits for the monitor's readers, but the controller's status of sample 0 is
  // lost unless the monitor has also matched the controller: wait for that first.
  ASSERT_TRUE(WaitUntil([&] { return std::filesystem::exists(folder + "/monitor.ready"); }, 30s))
      << ReadFile(folder + "/monitor.log");
  process::ChildProcess plant(
      command("neurodmc-cyclone-plant",
              {"--lockstep", "--cycles", std::to_string(cycles), "--wait-readers", "2", "--summary",
               folder + "/summary.json"}),
      folder + "/plant.log");
  ASSERT_EQ(ExitCode(plant, 120s), 0) << ReadFile(folder + "/plant.log");
  ASSERT_EQ(ExitCode(controller, 30s), 0) << ReadFile(folder + "/controller.log");
  ASSERT_EQ(ExitCode(monitor, 60s), 0) << ReadFile(folder + "/monitor.log");
  const nlohmann::json plant_view = ReadJson(folder + "/summary.json")["ise_per_cycle"];
  const nlohmann::json monitor_view = ReadJson(folder + "/monitor/summary.json")["ise_per_cycle"];
  ASSERT_EQ(plant_view.size(), static_cast<std::size_t>(cycles)) << plant_view.dump();
  ASSERT_EQ(monitor_view.size(), plant_view.size()) << ReadFile(folder + "/monitor.log");
  for (int c = 0; c < cycles; ++c) {
    ASSERT_EQ(monitor_view[c].size(), plant_view[c].size());
    for (std::size_t i = 0; i < plant_view[c].size(); ++i) {
      const double want = plant_view[c][i].get<double>();
      // The monitor sums (r - y)^2 of the absolute values: the same up to their rounding.
      EXPECT_NEAR(monitor_view[c][i].get<double>(), want, 1e-9 * std::abs(want))
          << "cycle " << c + 1 << " CV " << i;
    }
  }
}

TEST(CyclonePlantTest, RealTimeLoopWithFastDdsControllerLearns) {
  const int cycles = 3;
  const std::string folder = TestFolder("cyclone_real_time");
  const LoopCommand command(TestDomain(), TestLoopId("cyclone-rt"));
  process::ChildProcess controller(
      command("neurodmc-controller", {"--idle-exit", "2", "--checkpoint-every", "0"}),
      folder + "/controller.log");
  // 3-min samples at x18000: 10 ms each, 3 cycles of 300 samples in about 9 s.
  process::ChildProcess plant(command("neurodmc-cyclone-plant",
                                      {"--time-scale", "18000", "--cycles", std::to_string(cycles),
                                       "--summary", folder + "/summary.json"}),
                              folder + "/plant.log");
  ASSERT_EQ(ExitCode(plant, 120s), 0) << ReadFile(folder + "/plant.log");
  ASSERT_EQ(ExitCode(controller, 30s), 0) << ReadFile(folder + "/controller.log");
  const nlohmann::json run = ReadJson(folder + "/summary.json");
  ASSERT_FALSE(run.is_discarded()) << ReadFile(folder + "/plant.log");
  const nlohmann::json& ise = run["ise_per_cycle"];
  ASSERT_EQ(ise.size(), static_cast<std::size_t>(cycles)) << run.dump();
  EXPECT_EQ(run["malformed_controls"].get<long>(), 0);
  // A late control (a busy machine) is held, not fatal: reported, never asserted.
  std::cout << "real time at x18000: " << run["late"].get<long>() << " late controls of "
            << run["samples"].get<long>() << "\n";
  // In-process the later cycles cost 0.36 and 0.26 of the first; wall-clock timing on a
  // shared machine can disturb one cycle, so the better of the two counts.
  EXPECT_LT(std::min(CycleTotal(ise[1]), CycleTotal(ise[2])), 0.5 * CycleTotal(ise[0]))
      << ise.dump();
}

// An enclave folder with every file a secured participant reads, each holding `text`,
// but `left_out`.
std::string FakeEnclave(const std::string& folder, const std::string& text,
                        const std::string& left_out = "") {
  std::filesystem::create_directories(folder);
  for (const char* file : {"identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem",
                           "governance.p7s", "permissions.p7s"}) {
    if (file != left_out) std::ofstream(folder + "/" + file) << text;
  }
  return folder;
}

TEST(CyclonePlantTest, AMissingEnclaveFileIsRefusedByNameBeforeAnyDdsEntity) {
  const std::string folder = TestFolder("cyclone_no_permissions");
  const std::string enclave = FakeEnclave(folder + "/plant", "x", "permissions.p7s");
  process::ChildProcess plant(LoopCommand(TestDomain(), TestLoopId("nokey"))(
                                  "neurodmc-cyclone-plant", {"--lockstep", "--security", enclave}),
                              folder + "/plant.log");
  EXPECT_EQ(ExitCode(plant, 30s), 1);
  const std::string log = ReadFile(folder + "/plant.log");
  EXPECT_NE(log.find("security enclave " + enclave + ": "), std::string::npos) << log;
  EXPECT_NE(log.find("permissions.p7s: missing"), std::string::npos) << log;
  EXPECT_EQ(log.find("waiting for"), std::string::npos) << log;  // failed before DDS
}

// NEURODMC_SECURITY as --security; files that are there but that DDS Security cannot use:
// refused by the keystore's check, by file, before Cyclone is asked.
TEST(CyclonePlantTest, AnEnclaveOfUnusableFilesIsRefusedByName) {
  const std::string folder = TestFolder("cyclone_bad_enclave");
  const std::string enclave = FakeEnclave(folder + "/plant", "not a certificate\n");
  // The child inherits it; this process starts no thread of its own meanwhile.
  ASSERT_EQ(setenv("NEURODMC_SECURITY", enclave.c_str(), 1), 0);
  process::ChildProcess plant(
      LoopCommand(TestDomain(), TestLoopId("badkey"))("neurodmc-cyclone-plant", {"--lockstep"}),
      folder + "/plant.log");
  unsetenv("NEURODMC_SECURITY");
  EXPECT_EQ(ExitCode(plant, 30s), 1);
  const std::string log = ReadFile(folder + "/plant.log");
  EXPECT_NE(log.find("security enclave " + enclave + ": "), std::string::npos) << log;
  EXPECT_NE(log.find("cert.pem: "), std::string::npos) << log;
  EXPECT_EQ(log.find("waiting for"), std::string::npos) << log;
}

TEST(CyclonePlantTest, UnknownPatternIsAConfigErrorBeforeAnyDdsEntity) {
  const std::string folder = TestFolder("cyclone_bad_pattern");
  process::ChildProcess plant(LoopCommand(TestDomain(), TestLoopId("bad"))("neurodmc-cyclone-plant",
                                                                           {"--pattern", "zigzag"}),
                              folder + "/plant.log");
  EXPECT_EQ(ExitCode(plant, 30s), 2);
  const std::string log = ReadFile(folder + "/plant.log");
  EXPECT_NE(log.find("unknown pattern 'zigzag'"), std::string::npos) << log;
  EXPECT_EQ(log.find("waiting for"), std::string::npos) << log;  // failed before DDS
}

TEST(CyclonePlantTest, NoControllerIsATimeout) {
  const std::string folder = TestFolder("cyclone_no_controller");
  process::ChildProcess plant(
      LoopCommand(TestDomain(), TestLoopId("alone"))("neurodmc-cyclone-plant",
                                                     {"--lockstep", "--discovery-timeout", "1"}),
      folder + "/plant.log");
  EXPECT_EQ(ExitCode(plant, 30s), 3);
  const std::string log = ReadFile(folder + "/plant.log");
  EXPECT_NE(log.find("no controller found within 1 s"), std::string::npos) << log;
}

}  // namespace
}  // namespace neurodmc::testing
