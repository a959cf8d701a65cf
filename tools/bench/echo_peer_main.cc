// neurodmc-bench-echo: the bare Fast DDS peer that neurodmc-bench-loop compares the
// controller against. It is the controller process with the control computation taken out:
//
//   Reader<Measurement> ─┐
//   Reader<Disturbance> ─┴→ EchoPeer: pair by sequence number → Writer<ControlAction> (same
//                                     sizes)           [→ Writer<ControllerStatus>, --status]
//
// Same idl layer, same participant profile, same topics and QoS profiles, and the reply is
// written inside the reader's listener, as the controller does. The answer carries u,
// u_dmc and u_network with as many values as the measurement has CVs (2 for Wood-Berry),
// so the bytes on the wire match the controller's.
//
// With --minimal it is instead the pong side of the minimal ping-pong (MinimalPingPong):
// nothing of ours, default QoS, one small message each way.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <string>
#include <vector>

#include "tools/bench/echo_peer.h"
#include "tools/bench/minimal_ping_pong.h"
#include "tools/process/process_support.h"

int main(int argc, char** argv) {
  CLI::App app{
      "neurodmc-bench-echo: the bare DDS peer of neurodmc-bench-loop. Answers each "
      "Measurement + Disturbance pair of a sequence number with a ControlAction of the "
      "same sizes, from inside the reader listener, and computes nothing."};
  neurodmc::process::CommonOptions common;
  bool status = false;
  std::string qos;
  std::vector<std::string> loops;
  neurodmc::process::AddCommonOptions(app, &common, /*config_required=*/false);
  app.add_flag("--status", status,
               "also publish a ControllerStatus per sample, as the controller does");
  app.add_option("--qos", qos, "QoS profile XML (default: the one shipped)");
  app.add_option("--loop", loops,
                 "a loop to answer; repeat for more, as for neurodmc-controller (default: "
                 "--loop-id)");
  bool minimal = false;
  app.add_flag("--minimal", minimal,
               "be the pong side of the minimal Fast DDS ping-pong instead (default QoS, "
               "topics of its own; --loop-id, --status and --qos do not apply)");
  if (const auto code = neurodmc::process::ParseCommandLine(app, argc, argv)) return *code;
  return neurodmc::process::RunProcess("neurodmc-bench-echo", [&] {
    neurodmc::process::SetUpLogging("bench-echo", common.log_level);
    neurodmc::process::ShutdownSignal::Install();
    if (minimal) {
      neurodmc::bench::MinimalPingPong pong(common.domain,
                                            neurodmc::bench::MinimalPingPong::Side::kPong);
      while (!neurodmc::process::ShutdownSignal::WaitFor(std::chrono::milliseconds(200))) {
      }
      spdlog::info("minimal pong stopped after {} replies", pong.answered());
      return neurodmc::process::kExitOk;
    }
    if (loops.empty()) loops.push_back(common.loop_id);
    neurodmc::bench::EchoPeer peer(common.domain, loops, qos, status);
    peer.Run();
    return neurodmc::process::kExitOk;
  });
}
