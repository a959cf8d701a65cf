#pragma once

#include <map>
#include <memory>
#include <string>

#include "common/time_scale.h"
#include "controller/app/loop_instance.h"
#include "controller/app/loop_spec.h"

namespace neurodmc::controller {

/// How a controller process builds its loops (its command line's loop options).
struct LoopOptions {
  std::string weights;          ///< load the network from this file at start ({loop}: the loop id)
  std::string checkpoint;       ///< save it here periodically and at exit ({loop}: the loop id)
  int checkpoint_every = 100;   ///< samples between checkpoints (0: only at exit)
  std::string kind = "neural";  ///< neural (DMC + network), dmc, or ffdmc
  bool no_learning = false;     ///< start with learning off
  bool clocked = false;         ///< step on the controller's own period
  double period = 0.0;          ///< clocked: the period in s (0: the plant's sample time)
  double time_scale = kDefaultTimeScale;  ///< clocked: plant seconds per wall-clock second
  double max_age = 0.0;                   ///< clocked: both age limits in s (0: two periods)
  double max_measurement_age = 0.0;       ///< clocked: overrides max_age for the measurement
  double max_disturbance_age = 0.0;       ///< clocked: overrides max_age for the disturbance
  bool standby = false;                   ///< a hot standby of the controller that drives
  /// A hot standby's wait for the primary's answer, in wall-clock s (0: half the plant's
  /// sample time / time_scale).
  double takeover_timeout = 0.0;
};

/// Builds each loop from its scenario: everything that can be wrong fails here, before the
/// transport exists.
class LoopBuilder {
 public:
  explicit LoopBuilder(LoopOptions options);
  ~LoopBuilder();
  LoopBuilder(const LoopBuilder&) = delete;
  LoopBuilder& operator=(const LoopBuilder&) = delete;

  /// @throws config::ConfigError for a bad scenario, weights that do not fit its network,
  /// or (clocked) a period other than that of the loops built before.
  std::unique_ptr<LoopInstance> Build(const LoopSpec& spec);

  /// Clocked: the period all loops share, in wall-clock seconds; 0 when triggered.
  double period_s() const { return period_s_; }

 private:
  struct Prototype;  // a scenario file's parse and controller, copied into each of its loops
  const Prototype& PrototypeFor(const std::string& scenario_path);

  const LoopOptions options_;
  double period_s_ = 0.0;
  std::map<std::string, std::unique_ptr<Prototype>> prototypes_;
};

}  // namespace neurodmc::controller
