#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace neurodmc::plant {

/// What the loop is asked to follow and to reject, sample by sample: row k of each matrix
/// is sample k (deviation variables, held over the sample).
struct SignalSchedule {
  Eigen::MatrixXd disturbance;  ///< samples × nd
  Eigen::MatrixXd setpoint;     ///< samples × ny
  int num_samples() const { return static_cast<int>(disturbance.rows()); }
};

/// `num_steps` consecutive segments of equal length (the last takes the remainder) over
/// `num_samples`; in each, every channel holds a level drawn uniformly from
/// [−amplitude_i, amplitude_i]. Draws come from `seed` in a fixed order (segment-major).
/// @throws std::invalid_argument when num_steps is not in [1, num_samples] or an
/// amplitude is negative or non-finite.
Eigen::MatrixXd RandomSteps(int num_samples, int num_steps, const Eigen::VectorXd& amplitude,
                            std::uint64_t seed);

/// A training pattern (Fig. 4a): random disturbance steps, set points held at zero.
/// The same seed gives the same cycle, so repeating it repeats the pattern.
struct TrainingPatternSpec {
  int num_samples = 0;  ///< one cycle
  int num_steps = 0;    ///< M consecutive random steps in the cycle
  Eigen::VectorXd disturbance_amplitude;
  std::uint64_t seed = 0;
};
SignalSchedule MakeTrainingPattern(const TrainingPatternSpec& spec, int num_outputs);

/// Random set-point and disturbance steps together (Fig. 9): every cycle draws new
/// levels from a seed derived from (seed, cycle).
struct RandomCycleSpec {
  int num_samples = 0;
  int num_steps = 0;
  Eigen::VectorXd disturbance_amplitude;
  Eigen::VectorXd setpoint_amplitude;
  std::uint64_t seed = 0;
};
SignalSchedule MakeRandomCycle(const RandomCycleSpec& spec, int cycle);

/// The longest pattern ReadPatternCsv reads, in samples (35 days at 30 s, 200 at 3 min):
/// patterns are held in memory, and a longer one is a time column in another unit.
inline constexpr int kMaxPatternSamples = 100'000;

/// Reads a pattern from CSV: a header line, then rows `time, d_1..d_nd[, r_1..r_ny]`
/// with rising times starting at 0. Sample k takes the last row whose time is ≤ k·T
/// (zero-order hold); the pattern lasts until the last row's time, i.e.
/// round(t_last / T) samples (at least one, at most kMaxPatternSamples). Without set-point
/// columns the set points are zero.
/// @throws std::runtime_error naming the file, the line and the reason.
SignalSchedule ReadPatternCsv(const std::string& path, double sample_time, int num_disturbances,
                              int num_outputs);

}  // namespace neurodmc::plant
