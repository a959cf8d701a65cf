#include "learner/model_timing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::learner {

namespace {

// A first-order lag is within 5 % of its final value after 3 τ.
constexpr int kSettlingTimeConstants = 3;

int HorizonOf(const Eigen::MatrixXd& steps, int num_outputs) {
  if (num_outputs < 1 || steps.rows() == 0 || steps.rows() % num_outputs != 0) {
    throw std::invalid_argument("model timing: " + std::to_string(steps.rows()) +
                                " rows are not a whole number of samples of " +
                                std::to_string(num_outputs) + " CVs");
  }
  return static_cast<int>(steps.rows() / num_outputs);
}

}  // namespace

std::vector<ElementTiming> TimingOf(const Eigen::MatrixXd& steps, int num_outputs) {
  const int horizon = HorizonOf(steps, num_outputs);
  const Eigen::Index columns = steps.cols();
  const Eigen::MatrixXd settled = steps.bottomRows(num_outputs);
  const double largest = settled.cwiseAbs().maxCoeff();
  std::vector<ElementTiming> timing(static_cast<std::size_t>(num_outputs * columns));
  for (int i = 0; i < num_outputs; ++i) {
    for (Eigen::Index c = 0; c < columns; ++c) {
      ElementTiming& t = timing[static_cast<std::size_t>(i * columns + c)];
      t.gain = settled(i, c);
      t.responds = std::abs(t.gain) > 1e-6 * largest;
      if (!t.responds) continue;
      int start = horizon, rise = horizon;
      for (int j = 1; j <= horizon; ++j) {
        const double s = std::abs(steps((j - 1) * num_outputs + i, c));
        if (start == horizon && s > 0.02 * std::abs(t.gain)) start = j - 1;
        if (s >= 0.632 * std::abs(t.gain)) {
          rise = j;
          break;
        }
      }
      t.dead_time = std::min(start, horizon);
      t.time_constant = std::max(0, rise - t.dead_time);
    }
  }
  return timing;
}

std::vector<int> DelaysFromModel(const Eigen::MatrixXd& input_steps,
                                 const Eigen::MatrixXd& disturbance_steps, int num_outputs,
                                 int min_delays, int max_delays) {
  const std::vector<ElementTiming> u = TimingOf(input_steps, num_outputs);
  const std::vector<ElementTiming> d = TimingOf(disturbance_steps, num_outputs);
  const Eigen::Index nu = input_steps.cols(), nd = disturbance_steps.cols();
  int newest_needed = 0;
  for (int i = 0; i < num_outputs; ++i) {
    // The CV's fastest MV: the network's U_n(k) reaches it after that dead time.
    int fastest = -1;
    for (Eigen::Index j = 0; j < nu; ++j) {
      const ElementTiming& t = u[static_cast<std::size_t>(i * nu + j)];
      if (t.responds && (fastest < 0 || t.dead_time < fastest)) fastest = t.dead_time;
    }
    if (fastest < 0) continue;
    for (Eigen::Index l = 0; l < nd; ++l) {
      const ElementTiming& t = d[static_cast<std::size_t>(i * nd + l)];
      if (!t.responds) continue;
      // The cancelling feedforward −G_d/G_u is a lead-lag behind the dead-time lead: its
      // answer to a step in D settles within 5 % after three of the disturbance's time
      // constants, so the network needs D's history over the lead plus 3 τ.
      newest_needed = std::max(newest_needed, std::max(0, t.dead_time - fastest) +
                                                  kSettlingTimeConstants * t.time_constant);
    }
  }
  const int count = std::clamp(newest_needed + 1, min_delays, max_delays);
  std::vector<int> delays(static_cast<std::size_t>(count));
  for (int n = 0; n < count; ++n) delays[static_cast<std::size_t>(n)] = n;
  return delays;
}

}  // namespace neurodmc::learner
