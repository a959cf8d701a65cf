// The Wood-Berry loop of three processes, secured by DDS Security (tools/keystore): it
// learns exactly as unsecured, an unsecured participant on its domain hears nothing and
// gets nothing in, and a capture of its packets holds no plaintext. Each verdict has its
// negative control: the same loop unsecured, where the capture and the intruder do see.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/integration/log_database.h"
#include "tests/network/lockstep_loop.h"
#include "tests/network/packet_capture.h"
#include "tests/security/intruder.h"
#include "tests/security/test_keystore.h"

namespace neurodmc::testing {
namespace {

// Each process with its own identity from @p keystore (plant, controller, monitor).
LoopPlacement Secured(const std::string& keystore) {
  LoopPlacement where;
  where.plant_args = {"--security", keystore + "/plant"};
  where.controller_args = {"--security", keystore + "/controller"};
  where.monitor_args = {"--security", keystore + "/monitor"};
  return where;
}

std::string MakeLoopKeystore(const std::string& folder,
                             const std::vector<std::string>& init_flags = {}) {
  return MakeTestKeystore(
      folder, {{"plant", "plant"}, {"controller", "controller"}, {"monitor", "monitor"}},
      init_flags);
}

// The 8-byte encodings of every CV value the monitor logged: what a reader of the wire
// would find in an unencrypted Measurement.
std::vector<std::string> EncodedMeasurements(const std::string& db) {
  std::vector<std::string> encoded;
  // One per sample: a lockstep plant re-offers an unanswered sample (the same values again).
  for (const std::string& y :
       LogDatabase(db).Column("SELECT y FROM measurement WHERE rx IN (SELECT min(rx) FROM "
                              "measurement GROUP BY seq)")) {
    for (const auto& value : nlohmann::json::parse(y)) {
      encoded.push_back(EncodedDouble(value.get<double>()));
    }
  }
  return encoded;
}

// The attacker's controls and set points that the monitor logged (it logs every sample of
// the loop it is given, from any writer).
long InjectedSamplesLogged(const std::string& db) {
  const LogDatabase log(db);
  return log.Number("SELECT COUNT(*) FROM control_action WHERE json_extract(u, '$[0]') = " +
                    std::to_string(Intruder::kInjectedControl)) +
         log.Number("SELECT COUNT(*) FROM set_point WHERE json_extract(r, '$[0]') = " +
                    std::to_string(Intruder::kInjectedSetPoint));
}

struct CapturedRun {
  LoopResult loop;
  std::string capture;         // the pcap bytes
  long intruder_heard = 0;     // samples an unsecured participant received
  int intruder_matched = 0;    // secured endpoints it was paired with
  std::string capture_report;  // tcpdump's log
};

// One lockstep run over UDP (what a capture on loopback can see), captured, with an
// unsecured listener on its domain.
CapturedRun RunCaptured(const std::string& folder, LoopPlacement where, int cycles,
                        const std::string& loop_id) {
  const int domain = TestDomain();
  where.transport = {"--udp"};
  CapturedRun run;
  PacketCapture capture(folder + "/loop.pcap", domain);
  if (!capture.ready()) {
    ADD_FAILURE() << capture.why_not();
    return run;
  }
  {
    Intruder listener(domain, loop_id, /*inject=*/false);
    run.loop = RunLockstepLoop(folder, domain, loop_id, cycles, where);
    run.intruder_heard = listener.heard();
    run.intruder_matched = listener.peak_matched();
  }
  run.capture = capture.Stop();
  run.capture_report = capture.Report();
  return run;
}

TEST(SecuredLoopTest, LearnsAsUnsecuredAndPutsNoPlaintextOnTheWire) {
  const int cycles = 2;
  const std::string open_folder = TestFolder("secured_loop_open");
  const std::string secure_folder = TestFolder("secured_loop_secure");
  // The loop ids are the plaintext looked for: one of each run's own.
  const std::string open_loop = TestLoopId("plain-loop");
  const std::string secure_loop = TestLoopId("secret-loop");

  const CapturedRun open = RunCaptured(open_folder, LoopPlacement{}, cycles, open_loop);
  ExpectEqualsInProcess(open.loop, open_folder, cycles);
  const CapturedRun secure =
      RunCaptured(secure_folder, Secured(MakeLoopKeystore(secure_folder)), cycles, secure_loop);
  ExpectEqualsInProcess(secure.loop, secure_folder, cycles);
  ASSERT_FALSE(HasFailure());

  // The same numbers: the ISE of every cycle and CV, and every learned weight.
  EXPECT_LE(MaxRelativeDifference(IsePerCycle(secure.loop.summary), IsePerCycle(open.loop.summary)),
            kWireRoundOff);
  EXPECT_LE(MaxRelativeDifference(NumbersAfterHeader(secure_folder + "/weights.txt"),
                                  NumbersAfterHeader(open_folder + "/weights.txt")),
            kWireRoundOff);

  // Unsecured, the wire shows the loop id and the measurements, and a stranger hears them.
  const std::vector<std::string> open_values = EncodedMeasurements(open_folder + "/log.sqlite");
  ASSERT_EQ(open_values.size(), cycles * 300u * 2) << "2 CVs a sample";
  EXPECT_NE(open.capture.find(open_loop), std::string::npos) << open.capture_report;
  EXPECT_GE(CountFound(open.capture, open_values), static_cast<long>(open_values.size() * 9 / 10))
      << open.capture_report;
  EXPECT_GE(open.intruder_heard, cycles * 300L) << "the negative control heard nothing";

  // Secured: neither the loop id nor any CV value, and the stranger is paired with nothing.
  const std::vector<std::string> secure_values = EncodedMeasurements(secure_folder + "/log.sqlite");
  ASSERT_EQ(secure_values.size(), cycles * 300u * 2);
  EXPECT_GT(secure.capture.size(), open.capture.size() / 2)
      << "the secured loop's packets were not captured\n"
      << secure.capture_report;
  EXPECT_EQ(secure.capture.find(secure_loop), std::string::npos)
      << "the loop id is in plaintext on the wire";
  EXPECT_EQ(CountFound(secure.capture, secure_values), 0) << "CV values in plaintext on the wire";
  EXPECT_EQ(secure.intruder_heard, 0);
  EXPECT_EQ(secure.intruder_matched, 0);
  std::cout << "capture: " << open.capture.size() << " bytes unsecured, " << secure.capture.size()
            << " bytes secured; " << CountFound(open.capture, open_values) << "/"
            << open_values.size() << " CV values found unsecured, 0 secured\n";
}

// The faster governance (init --protection payload: submessages in the clear, payloads
// encrypted) still shows neither the loop id (the key travels as its MD5 hash) nor a value.
TEST(SecuredLoopTest, PayloadProtectionPutsNoPlaintextOnTheWireEither) {
  const int cycles = 2;  // ExpectEqualsInProcess checks that learning lowered the ISE
  const std::string folder = TestFolder("secured_loop_payload");
  const std::string loop = TestLoopId("payload-loop");
  const CapturedRun run = RunCaptured(
      folder, Secured(MakeLoopKeystore(folder, {"--protection", "payload"})), cycles, loop);
  ExpectEqualsInProcess(run.loop, folder, cycles);
  const std::vector<std::string> values = EncodedMeasurements(folder + "/log.sqlite");
  ASSERT_EQ(values.size(), cycles * 300u * 2);
  EXPECT_GT(run.capture.size(), 100000u) << run.capture_report;
  EXPECT_EQ(run.capture.find(loop), std::string::npos) << "the loop id is in plaintext";
  EXPECT_EQ(CountFound(run.capture, values), 0) << "CV values in plaintext on the wire";
  EXPECT_EQ(run.intruder_heard, 0);
  EXPECT_EQ(run.intruder_matched, 0);
}

TEST(SecuredLoopTest, AnUnsecuredParticipantCannotInjectControlsSetPointsOrCommands) {
  const int cycles = 2;
  const std::string folder = TestFolder("secured_loop_injected");
  const std::string loop = TestLoopId("injected");
  const int domain = TestDomain();
  LoopPlacement where = Secured(MakeLoopKeystore(folder));
  LoopResult run;
  long injected = 0;
  int matched = 0;
  long heard = 0;
  {
    Intruder attacker(domain, loop, /*inject=*/true);
    run = RunLockstepLoop(folder, domain, loop, cycles, where);
    injected = attacker.injected();
    matched = attacker.peak_matched();
    heard = attacker.heard();
  }
  // Every written control, set point and command (LEARNING_OFF, MANUAL, RESET_WEIGHTS) would
  // change the ISE or the weights: the run equals the in-process one, so none got in.
  ExpectEqualsInProcess(run, folder, cycles);
  EXPECT_GT(injected, 100) << "the attacker did not write";
  EXPECT_EQ(matched, 0);
  EXPECT_EQ(heard, 0);
  EXPECT_EQ(InjectedSamplesLogged(folder + "/log.sqlite"), 0);
  EXPECT_TRUE(FileContains(folder + "/controller.log", "(0 rejected"))
      << ReadFile(folder + "/controller.log");
}

// The negative control of the one above: unsecured, the same attacker does get in.
TEST(SecuredLoopTest, UnsecuredTheSameAttackerChangesTheRun) {
  const int cycles = 1;
  const std::string folder = TestFolder("open_loop_injected");
  const std::string loop = TestLoopId("open-injected");
  const int domain = TestDomain();
  LoopResult run;
  int matched = 0;
  long heard = 0;
  {
    Intruder attacker(domain, loop, /*inject=*/true);
    run = RunLockstepLoop(folder, domain, loop, cycles, LoopPlacement{});
    matched = attacker.peak_matched();
    heard = attacker.heard();
  }
  EXPECT_GT(matched, 0);
  EXPECT_GT(heard, 0);
  EXPECT_GT(InjectedSamplesLogged(folder + "/log.sqlite"), 0)
      << "the attacker's samples reached no one: the secured test would not see them\n"
      << run.logs;
}

}  // namespace
}  // namespace neurodmc::testing
