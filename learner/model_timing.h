#pragma once

#include <Eigen/Core>
#include <vector>

namespace neurodmc::learner {

/// When and how fast one element of a step-response model answers, in samples.
struct ElementTiming {
  double gain = 0.0;      ///< the settled value (the model's last coefficient)
  int dead_time = 0;      ///< samples before |S_j| first exceeds 2 % of |gain|
  int time_constant = 0;  ///< samples from then until |S_j| reaches 63 % of |gain|
  bool responds = false;  ///< false: |gain| is negligible against the model's largest
};

/// @p steps: the step-response coefficients (horizon · ny) × columns, rows i·ny … i·ny+ny−1
/// holding S_{i+1} (controller::StepResponseModel's layout). One timing per (CV, column),
/// row-major: timing[i · columns + c].
std::vector<ElementTiming> TimingOf(const Eigen::MatrixXd& steps, int num_outputs);

/// The BPP's delays, 0 … n (n + 1 per disturbance), from the model (learner/LEARNING.md,
/// "The window"): n covers, for every CV and disturbance, the disturbance's dead time
/// beyond the CV's fastest MV plus three of the disturbance's time constants (the
/// cancelling feedforward settles within 5 %), between min_delays and max_delays delays.
std::vector<int> DelaysFromModel(const Eigen::MatrixXd& input_steps,
                                 const Eigen::MatrixXd& disturbance_steps, int num_outputs,
                                 int min_delays = 4, int max_delays = 32);

}  // namespace neurodmc::learner
