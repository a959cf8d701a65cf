// mixing-tank-plant: a heated blending tank (mixing_tank.h) on the neurodmc wire contract,
// written the way a user writes a plant of their own: the types fastddsgen generates from
// the installed IDL, plain Fast DDS, and the installed QoS profiles; none of neurodmc's
// libraries. It runs at its own rate and never waits for the controller after the first
// sample.
//
//   ColdFeedPattern T_c(t) ──────────→ Writer<Disturbance>  T_c [°C]
//   MixingTank (RK4) → h, T(t − 1 min) → Writer<Measurement>  h [m], T [°C]
//   the set points, once at start ────→ Writer<SetPoint>  (TRANSIENT_LOCAL)
//   Reader<ControlAction> → ControlHold → F_h, F_c [L/min], held until the next one
//
// All values on the wire are absolute, in these units (the controller's plant file,
// mixing_tank_plant.yaml, names the same units and operating point).
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <exception>

#include "tank_options.h"
#include "tank_run.h"

namespace {

std::atomic<bool> g_stop{false};
void RequestStop(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using namespace mixing_tank;
  CLI::App app{
      "mixing-tank-plant: a heated blending tank (level and temperature; hot and cold "
      "flows; measured cold-supply temperature) on the neurodmc DDS contract. Run "
      "neurodmc-controller with tools/examples/mixing_tank/mixing_tank.yaml beside it."};
  TankOptions options;
  AddTankOptions(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app.help().c_str());
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mixing-tank-plant: %s (see --help)\n", e.what());
    return kExitBadInput;
  }
  struct sigaction action {};
  action.sa_handler = RequestStop;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  try {
    return RunTank(options, g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mixing-tank-plant: %s\n", e.what());
    return kExitFailure;
  }
}
