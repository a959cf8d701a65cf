#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "plant/app/control_faults.h"
#include "plant/app/plant_ports.h"
#include "plant/app/plant_sample.h"
#include "plant/app/run_clock.h"
#include "plant/app/sample_source.h"
#include "tools/metrics/cycle_accumulator.h"

namespace neurodmc::plant {

/// How a PlantRunner runs.
struct PlantRunnerOptions {
  /// Sample k + 1 only once the control answering sample k has come; otherwise real time,
  /// paced by the source's ticks.
  bool lockstep = false;
  /// How long a sample waits for its answer (lockstep, and sample 0 in real time) before the
  /// run ends in kTimeout; also the bound of a set point's acknowledgment in lockstep.
  std::chrono::nanoseconds timeout = std::chrono::seconds(10);
  /// An unanswered sample is published again this often: a controller that (re)started
  /// after it was published, or whose readers had not matched yet, missed it.
  std::chrono::nanoseconds reoffer_every = std::chrono::seconds(1);
  /// Appended to the timeout's error message, e.g. " (is the controller running ...?)".
  std::string timeout_hint;
  /// Info lines at every tenth of the run and at every cycle's end.
  bool log_progress = true;
  /// Publish the applied MVs with every measurement (idl/README.md, "Applied-MV readback");
  /// false: none (the controller assumes its own), for a comparison.
  bool readback = true;
  /// What the plant does to the controls it gets (held, clipped); none when null. Must
  /// outlive the runner.
  ControlFaults* faults = nullptr;
};

/// How a run ended, or that it goes on.
enum class PlantRunStatus {
  kRunning,      ///< samples remain
  kDone,         ///< every sample was run
  kStopped,      ///< a stop was requested
  kTimeout,      ///< a sample was not answered within the timeout
  kWriteFailed,  ///< a publication failed
  kPlantFailed,  ///< the source could not apply a control (the simulator failed)
};

/// The process exit code (process::ExitCode) of a run that ended so: 0 for kDone and
/// kStopped, 3 for kTimeout, 1 for a failure.
int ExitCodeOf(PlantRunStatus status);

/// What a run did so far.
struct PlantRunResult {
  PlantRunStatus status = PlantRunStatus::kRunning;
  long published = 0;  ///< samples published (a re-offered one counts once)
  long reoffers = 0;   ///< publications of a sample that had gone unanswered
  long applied = 0;    ///< samples whose control was applied
  long late = 0;       ///< real time: samples whose control had not come by their tick
  /// Real time: samples the simulator itself published late (its process stalled), so that
  /// its schedule slipped to leave the controller its period (see Step()).
  long slips = 0;
  std::vector<Eigen::VectorXd> ise_per_cycle;  ///< per CV: T · Σ (r − y)² over each cycle
  Eigen::VectorXd u;                           ///< the absolute u last applied
};

/// The loop of every plant-side process, transport-free. Per sample k:
/// 1. the set point, when it changed (in lockstep acknowledged before the sample goes out);
/// 2. the sample: disturbance, then measurement;
/// 3. in lockstep, and for sample 0 in real time too (discovery is not symmetric: the first
///    samples can reach a controller whose readers have not matched yet), the handshake:
///    wait for the answer, publish the sample again every reoffer_every, give up after
///    timeout; real time starts its clock at the answer to sample 0;
/// 4. in real time, wait for the sample's tick (an absolute schedule from that start, which
///    slips when the simulator itself published late, so that the controller always has a
///    whole period); a due control that has not come by then is late: the MVs in force
///    stay, and it is stale when it comes (never applied at a later tick, where the
///    controller's record of its moves does not have it);
/// 5. the ISE of the sample (noise-free y against r, as the in-process experiments sum it);
/// 6. apply the control (the simulator advances), after the faults when there are;
///    what was applied goes out with the next sample as its readback.
/// However the run ends (done, stopped, failed), the ports announce its end.
/// The ports and the clock are all it sees of the world.
class PlantRunner {
 public:
  /// The source, the ports and the clock must outlive the runner.
  PlantRunner(SampleSource& source, PlantPorts& ports, RunClock& clock, PlantRunnerOptions options);

  /// Runs the samples that remain, to the end, a stop or a failure.
  const PlantRunResult& Run();
  /// Runs one sample; returns kRunning while samples remain, else how the run ended.
  PlantRunStatus Step();

  const PlantRunResult& result() const { return result_; }
  /// The sample run last (what went on the wire).
  const PlantSample& sample() const { return sample_; }

 private:
  PlantRunStatus Handshake();
  bool AwaitAnswer(RunTime deadline);
  void AddToCost();
  PlantRunStatus Finish(PlantRunStatus status);

  SampleSource& source_;
  PlantPorts& ports_;
  RunClock& clock_;
  const PlantRunnerOptions options_;
  const SourceShape shape_;
  metrics::CycleAccumulator cost_;
  const Eigen::VectorXd no_move_;  // the plant sees no ΔU_d
  PlantSample sample_;
  Eigen::VectorXd published_setpoint_;
  Eigen::VectorXd in_force_;  // the MVs applied until this sample
  Eigen::VectorXd held_;      // the control held by the ports at this sample's tick
  // The newest sample whose tick passed without its control: controls answering it or an
  // older sample are stale (see Step()).
  std::optional<std::uint64_t> stale_through_;
  RunTime start_{};
  long next_ = 0;
  PlantRunResult result_;
};

}  // namespace neurodmc::plant
