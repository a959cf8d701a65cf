#include "tank_options.h"

#include <CLI/CLI.hpp>

namespace mixing_tank {

void AddTankOptions(CLI::App& app, TankOptions& options) {
  app.add_option("--domain", options.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--loop-id", options.loop_id, "the loop's key on every topic")
      ->capture_default_str();
  app.add_option("--qos", options.qos_file, "the neurodmc QoS profile file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_flag("--udp", options.udp, "UDPv4 only (no shared-memory segments)");
  app.add_option("--security", options.security,
                 "DDS Security: the enclave folder KEYSTORE/NAME that neurodmc-keystore add "
                 "made for this plant (role plant)")
      ->envname("NEURODMC_SECURITY")
      ->check(CLI::ExistingDirectory);
  auto* scale = app.add_option("--time-scale", options.time_scale,
                               "plant minutes run this many times faster than the wall clock")
                    ->check(CLI::PositiveNumber)
                    ->capture_default_str();
  app.add_option("--period", options.period_s,
                 "wall-clock seconds per 30-s sample (instead of --time-scale)")
      ->check(CLI::PositiveNumber)
      ->excludes(scale);
  app.add_option("--cycles", options.cycles,
                 "60-min cycles of the disturbance pattern (0: until stopped)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--pattern", options.pattern, "cold-supply temperature: steps, sine or hold")
      ->check(CLI::IsMember({"steps", "sine", "hold"}))
      ->capture_default_str();
  app.add_option("--level-setpoint", options.level_setpoint, "m")
      ->check(CLI::Range(0.1, 1.9))
      ->capture_default_str();
  app.add_option("--temperature-setpoint", options.temperature_setpoint, "°C")
      ->check(CLI::Range(25.0, 75.0))
      ->capture_default_str();
  app.add_flag(
      "--open-loop", options.open_loop,
      "no controller: the flows stay at the operating point (the disturbance's own effect)");
  app.add_option("--summary", options.summary,
                 "write a JSON summary (ISE per cycle, control counts) at exit");
  app.add_option("--wait-readers", options.wait_readers,
                 "measurement readers to wait for before the first sample (controller + monitors)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--discovery-timeout", options.discovery_timeout,
                 "seconds to wait for the controller")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--first-control-timeout", options.first_control_timeout,
                 "seconds to wait for the answer to the first sample")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

}  // namespace mixing_tank
