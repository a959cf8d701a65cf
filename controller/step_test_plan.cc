#include "controller/step_test_plan.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace neurodmc::controller {

StepTestPlan::StepTestPlan(StepTestSettings settings) : settings_(std::move(settings)) {
  const auto nu = settings_.base.size();
  if (nu == 0) throw std::invalid_argument("step test: no MV to step (the base is empty)");
  if (settings_.step.size() != nu) {
    throw std::invalid_argument("step test: need one step per MV (" + std::to_string(nu) +
                                "), got " + std::to_string(settings_.step.size()));
  }
  if (!settings_.base.allFinite()) throw std::invalid_argument("step test: the base is not finite");
  for (Eigen::Index j = 0; j < nu; ++j) {
    if (!std::isfinite(settings_.step(j)) || settings_.step(j) == 0.0) {
      throw std::invalid_argument("step test: the step of MV " + std::to_string(j + 1) +
                                  " must be finite and non-zero, got " +
                                  std::to_string(settings_.step(j)));
    }
  }
  if (settings_.hold < 1) {
    throw std::invalid_argument("step test: hold must be ≥ 1 sample, got " +
                                std::to_string(settings_.hold));
  }
  if (settings_.repeats < 1) {
    throw std::invalid_argument("step test: repeats must be ≥ 1, got " +
                                std::to_string(settings_.repeats));
  }
  if (settings_.settle < 0) {
    throw std::invalid_argument("step test: settle must be ≥ 0 samples, got " +
                                std::to_string(settings_.settle));
  }

  if (settings_.settle > 0) segments_.push_back({0, settings_.settle, -1, 0, 0.0});
  int start = settings_.settle;
  const std::vector<double> directions =
      settings_.both_directions ? std::vector<double>{1.0, -1.0} : std::vector<double>{1.0};
  for (int j = 0; j < static_cast<int>(nu); ++j) {
    for (int repeat = 0; repeat < settings_.repeats; ++repeat) {
      for (double direction : directions) {
        segments_.push_back({start, settings_.hold, j, repeat, direction * settings_.step(j)});
        start += settings_.hold;
        segments_.push_back({start, settings_.hold, j, repeat, 0.0});
        start += settings_.hold;
      }
    }
  }
  inputs_.resize(start, nu);
  for (const StepTestSegment& segment : segments_) {
    for (int k = segment.start; k < segment.start + segment.samples; ++k) {
      inputs_.row(k) = settings_.base.transpose();
      if (segment.input >= 0) inputs_(k, segment.input) += segment.offset;
    }
  }
}

Eigen::VectorXd StepTestPlan::InputAt(long k) const {
  if (k < 0 || k >= total_samples()) return settings_.base;
  return inputs_.row(k).transpose();
}

const StepTestSegment& StepTestPlan::SegmentAt(long k) const {
  // Segments are in order of their start: the last one starting at or before k.
  const auto after = std::upper_bound(
      segments_.begin(), segments_.end(), k,
      [](long sample, const StepTestSegment& segment) { return sample < segment.start; });
  return after == segments_.begin() ? segments_.front() : *(after - 1);
}

std::string StepTestPlan::Describe(const StepTestSegment& segment,
                                   const std::vector<std::string>& input_names) const {
  if (segment.input < 0) return "settling at the base";
  const auto j = static_cast<std::size_t>(segment.input);
  const std::string name = j < input_names.size() ? input_names[j] : "u" + std::to_string(j + 1);
  std::ostringstream text;
  if (segment.offset == 0.0) {
    text << name << " back at the base";
  } else {
    text << name << " " << std::showpos << segment.offset << std::noshowpos;
  }
  text << " (repeat " << segment.repeat + 1 << "/" << settings_.repeats << ")";
  return text.str();
}

}  // namespace neurodmc::controller
