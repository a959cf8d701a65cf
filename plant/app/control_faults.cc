#include "plant/app/control_faults.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace neurodmc::plant {

ControlFaults::ControlFaults(ControlFaultSpec spec, int num_inputs)
    : spec_(std::move(spec)), random_(spec_.seed) {
  if (!(spec_.hold_fraction >= 0.0 && spec_.hold_fraction <= 1.0)) {
    throw std::invalid_argument("the share of held controls must be in [0, 1], not " +
                                std::to_string(spec_.hold_fraction));
  }
  if (spec_.clip_min.size() == 0 && spec_.clip_max.size() == 0) return;
  if (spec_.clip_min.size() != num_inputs || spec_.clip_max.size() != num_inputs) {
    throw std::invalid_argument("the clip limits need one minimum and one maximum per MV (" +
                                std::to_string(num_inputs) + " MVs)");
  }
  if (!spec_.clip_min.allFinite() || !spec_.clip_max.allFinite() ||
      (spec_.clip_min.array() > spec_.clip_max.array()).any()) {
    throw std::invalid_argument("the clip limits must be finite, each minimum ≤ its maximum");
  }
}

void ControlFaults::Apply(const Eigen::VectorXd& previous, Eigen::VectorXd* u) {
  if (spec_.hold_fraction > 0.0) {
    // 53 random bits as a double in [0, 1): the same sequence on every platform.
    const double draw = static_cast<double>(random_() >> 11) * 0x1.0p-53;
    if (draw < spec_.hold_fraction) {
      *u = previous;
      ++held_;
      return;
    }
  }
  if (spec_.clip_min.size() == 0) return;
  const Eigen::VectorXd& lo = spec_.clip_min;
  const Eigen::VectorXd& hi = spec_.clip_max;
  bool clipped = false;
  for (Eigen::Index i = 0; i < u->size(); ++i) {
    const double before = (*u)[i];
    (*u)[i] = std::min(hi[i], std::max(lo[i], before));
    clipped = clipped || (*u)[i] != before;
  }
  if (clipped) ++clipped_;
}

}  // namespace neurodmc::plant
