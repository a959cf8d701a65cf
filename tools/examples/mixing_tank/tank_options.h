#pragma once

// The mixing-tank plant's settings and their command line (CLI11).

#include <string>

namespace CLI {  // NOLINT(readability-identifier-naming): CLI11 names it
class App;       // declared only: the .cc that adds the options includes CLI11
}  // namespace CLI

namespace mixing_tank {

struct TankOptions {
  int domain = 0;
  std::string loop_id = "mixing-tank";
  std::string qos_file = MIXING_TANK_DEFAULT_QOS_FILE;  // the installed neurodmc profiles
  bool udp = false;
  std::string security;  // a DDS Security enclave folder (neurodmc-keystore add); empty: none
  double time_scale = 1.0;
  double period_s = 0.0;  // 0: from --time-scale
  int cycles = 0;
  std::string pattern = "steps";
  double level_setpoint = 1.0;
  double temperature_setpoint = 50.0;
  bool open_loop = false;
  std::string summary;
  int wait_readers = 1;
  double discovery_timeout = 15.0;
  double first_control_timeout = 10.0;
};

// Adds every option of the plant to `app`, bound to `options`.
void AddTankOptions(CLI::App& app, TankOptions& options);

}  // namespace mixing_tank
