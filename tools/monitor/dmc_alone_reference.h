#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace neurodmc::monitor {

/// One cycle of a DMC-alone run: its number and its ISE per CV.
struct ReferenceCycle {
  int cycle = 0;
  Eigen::VectorXd ise;
};

/// The ISE per cycle of a DMC-alone run, from the summary.json its export wrote (one loop's,
/// or {"loops": [...]}, where the loop @p loop_id is taken). The monitor cannot compute this
/// itself: the pattern is the plant's, so the reference is a real DMC-alone run, measured
/// the same way.
/// @throws std::runtime_error when the file cannot be read, holds no such loop, or its
///         cycles have not @p num_outputs values each.
std::vector<ReferenceCycle> ReadDmcAloneReference(const std::string& summary_json,
                                                  const std::string& loop_id, int num_outputs);

}  // namespace neurodmc::monitor
