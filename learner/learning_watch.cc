#include "learner/learning_watch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

#include "learner/demand.h"

namespace neurodmc::learner {
namespace {

// The index of a warning in kAllLearningWarnings.
std::size_t IndexOf(LearningWarning warning) {
  std::size_t i = 0;
  while (i + 1 < std::size(kAllLearningWarnings) && kAllLearningWarnings[i] != warning) ++i;
  return i;
}

// The settings, once checked (cv_scale is checked where it is inverted).
WatchSettings ValidatedWatch(WatchSettings s, int num_mvs, int num_cvs) {
  const auto require = [](bool condition, const char* field, const char* rule, double value) {
    RequireSetting(condition, "LearningWatch", field, rule, value);
  };
  if (num_mvs < 1 || num_cvs < 1) {
    throw std::invalid_argument("LearningWatch: num_mvs and num_cvs must be at least 1, got " +
                                std::to_string(num_mvs) + " and " + std::to_string(num_cvs));
  }
  require(s.window >= 2, "window", "at least 2 (0, the supervisor's, is for ResolveWatchSettings)",
          s.window);
  // Written as !(x > bound) rejects NaN as well.
  require(s.bound > 0.0 && s.bound < 1.0, "bound", "in (0, 1) (|tanh| < 1)", s.bound);
  require(s.bound_share >= 0.0 && s.bound_share < 1.0, "bound_share", "in [0, 1)", s.bound_share);
  require(std::isfinite(s.worsen_factor) && s.worsen_factor > 1.0, "worsen_factor",
          "finite and > 1", s.worsen_factor);
  require(std::isfinite(s.training_rise_factor) && s.training_rise_factor >= 1.0,
          "training_rise_factor", "finite and >= 1", s.training_rise_factor);
  require(s.worsen_windows >= 1, "worsen_windows", "at least 1", s.worsen_windows);
  require(std::isfinite(s.tracking_reference) && s.tracking_reference >= 0.0, "tracking_reference",
          "finite and >= 0 (0: from the first window)", s.tracking_reference);
  require(std::isfinite(s.tracking_rms_floor) && s.tracking_rms_floor >= 0.0, "tracking_rms_floor",
          "finite and >= 0", s.tracking_rms_floor);
  return s;
}

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

// MV j's name, or its number from 1; its output scale as text.
std::string NameOf(const std::vector<std::string>& mv_names, int j) {
  const auto index = static_cast<std::size_t>(j);
  return index < mv_names.size() ? mv_names[index] : std::to_string(j + 1);
}
std::string ScaleOf(const Eigen::VectorXd& output_scale, int j) {
  return j < output_scale.size() ? Format("%.6g", output_scale[j]) : std::string("?");
}

}  // namespace

const char* ToString(LearningWarning warning) {
  switch (warning) {
    case kOutputAtBound:
      return "output_at_bound";
    case kLearningWorsens:
      return "learning_worsens";
  }
  return "unknown";
}

WatchSettings ResolveWatchSettings(WatchSettings watch, const SupervisorSettings& supervisor) {
  if (watch.window == 0) watch.window = supervisor.window;
  if (watch.cv_scale.size() == 0) watch.cv_scale = supervisor.cv_scale;
  if (watch.tracking_reference == 0.0) watch.tracking_reference = supervisor.tracking_reference;
  return watch;
}

LearningWatch::LearningWatch(int num_mvs, int num_cvs, WatchSettings settings)
    : settings_(ValidatedWatch(std::move(settings), num_mvs, num_cvs)),
      num_mvs_(num_mvs),
      num_cvs_(num_cvs),
      training_(num_mvs_),
      tracking_(num_cvs_, InverseCvScale(settings_.cv_scale, num_cvs_, "LearningWatch")),
      at_bound_samples_(Eigen::VectorXi::Zero(num_mvs_)),
      bound_share_(Eigen::VectorXd::Zero(num_mvs_)),
      at_bound_(Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(num_mvs_, false)),
      ever_at_bound_(Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(num_mvs_, false)) {
  Restart();
}

void LearningWatch::ClearWindow() {
  training_.Clear();
  tracking_.Clear();
  at_bound_samples_.setZero();
}

void LearningWatch::Restart() {
  ClearWindow();
  idle_samples_ = 0;
  windows_ = 0;
  reference_ = settings_.tracking_reference;
  has_reference_ = reference_ > 0.0;
  has_previous_training_ = false;
  previous_training_rms_ = 0.0;
  worse_windows_ = 0;
}

std::uint64_t LearningWatch::active_samples(LearningWarning warning) const {
  return active_samples_[IndexOf(warning)];
}

WatchEvents LearningWatch::Set(LearningWarnings warnings) {
  WatchEvents events;
  events.raised = warnings & ~warnings_;
  events.cleared = warnings_ & ~warnings;
  warnings_ = warnings;
  return events;
}

WatchEvents LearningWatch::Observe(const WatchSample& sample) {
  if (!settings_.enabled) return {};
  Demand(sample.network_output.size() == num_mvs_, "network_output has one entry per MV");
  Demand(sample.training_error.size() == num_mvs_, "training_error has one entry per MV");
  Demand(sample.tracking_error.size() == num_cvs_, "tracking_error has one entry per CV");
  WatchEvents events;
  if (!sample.learning) {
    // A gap drops the partial window; a whole window's worth of it ends the warnings.
    ClearWindow();
    if (++idle_samples_ >= settings_.window && warnings_ != 0) {
      events = Set(0);
      at_bound_.setConstant(false);
      worse_windows_ = 0;
    }
  } else {
    idle_samples_ = 0;
    for (int j = 0; j < num_mvs_; ++j) {
      if (std::abs(sample.network_output[j]) >= settings_.bound) ++at_bound_samples_[j];
    }
    training_.Add(sample.training_error);
    tracking_.Add(sample.tracking_error);  // divided by cv_scale
    if (training_.samples() >= settings_.window) events = EndWindow();
  }
  for (LearningWarning w : kAllLearningWarnings) {
    if (active(w)) ++active_samples_[IndexOf(w)];
  }
  return events;
}

WatchEvents LearningWatch::EndWindow() {
  const double n = static_cast<double>(training_.samples());
  const double training_rms = training_.Rms();
  const double tracking_rms = tracking_.Rms();
  bool any_at_bound = false;
  for (int j = 0; j < num_mvs_; ++j) {
    bound_share_[j] = at_bound_samples_[j] / n;
    at_bound_[j] = bound_share_[j] > settings_.bound_share;
    any_at_bound = any_at_bound || at_bound_[j];
  }
  if (any_at_bound) ever_at_bound_ = ever_at_bound_ || at_bound_;
  ClearWindow();
  ++windows_;

  // A NaN error makes the window worse (the comparisons are written so).
  last_tracking_worse_ = false;
  if (has_reference_) {
    const double limit =
        settings_.worsen_factor * std::max(reference_, settings_.tracking_rms_floor);
    last_tracking_worse_ = !(tracking_rms <= limit);
  } else if (!std::isfinite(tracking_rms)) {
    last_tracking_worse_ = true;
  } else {
    // The first window after the (re)start: the reference.
    reference_ = tracking_rms;
    has_reference_ = true;
  }
  // ΔU_d against the window before (none after the (re)start).
  const double before = has_previous_training_ ? last_training_rms_ : 0.0;
  last_training_rose_ = any_at_bound && has_previous_training_ &&
                        !(training_rms <= settings_.training_rise_factor * before);
  previous_training_rms_ = before;
  has_previous_training_ = true;
  last_training_rms_ = training_rms;
  last_tracking_rms_ = tracking_rms;

  const bool worse = last_tracking_worse_ || last_training_rose_;
  worse_windows_ = worse ? worse_windows_ + 1 : 0;
  LearningWarnings warnings = 0;
  if (any_at_bound) warnings |= kOutputAtBound;
  if (worse_windows_ >= settings_.worsen_windows) warnings |= kLearningWorsens;
  return Set(warnings);
}

std::string LearningWatch::Describe(LearningWarning warning,
                                    const std::vector<std::string>& mv_names,
                                    const Eigen::VectorXd& output_scale) const {
  const std::string window = std::to_string(settings_.window);
  if (warning == kOutputAtBound) {
    std::string text;
    for (int j = 0; j < num_mvs_; ++j) {
      if (!at_bound_[j]) continue;
      text += text.empty() ? "" : "; ";
      text += "the network's output for MV " + NameOf(mv_names, j) +
              " sat at its bound (|tanh| ≥ " + Format("%.3g", settings_.bound) + ") for " +
              Format("%.0f", 100.0 * bound_share_[j]) + " % of the last " + window +
              " samples: its output_scale (" + ScaleOf(output_scale, j) +
              ") is too small for the feedforward this plant needs (|U_n| < output_scale)";
    }
    return text + "; raise learner.output_scale or leave it to the model";
  }
  std::string text = "learning makes control worse: over the last " +
                     std::to_string(worse_windows_) + " windows of " + window + " samples";
  if (last_tracking_worse_) {
    text +=
        " the tracking error RMS (r − y over cv_scale) rose to " +
        Format("%.6g", last_tracking_rms_) + ", " +
        Format("%.3g", last_tracking_rms_ / std::max(reference_, settings_.tracking_rms_floor)) +
        " × that of the first learning window (" + Format("%.6g", reference_) + "; warning above " +
        Format("%.3g", settings_.worsen_factor) + " ×)";
  }
  if (last_training_rose_) {
    text += last_tracking_worse_ ? ", and" : "";
    text += " the RMS of ΔU_d / output_scale rose " +
            Format("%.3g", last_training_rms_ / std::max(previous_training_rms_, 1e-300)) +
            " × over the window before while the network's output sat at its bound";
  }
  if (!last_tracking_worse_ && !last_training_rose_) {
    text += " the control was worse than at the start of learning";
  }
  return text +
         "; lower learner.learning_rate, check learner.output_scale, or turn learning off "
         "(LEARNING_OFF)";
}

std::string LearningWatch::DescribeWindowSoFar(const std::vector<std::string>& mv_names,
                                               const Eigen::VectorXd& output_scale) const {
  std::string text;
  for (int j = 0; j < num_mvs_; ++j) {
    if (at_bound_samples_[j] == 0) continue;
    text += text.empty() ? "" : "; ";
    text += "the network's output for MV " + NameOf(mv_names, j) + " was at its bound (|tanh| ≥ " +
            Format("%.3g", settings_.bound) + ") on " + std::to_string(at_bound_samples_[j]) +
            " of the last " + std::to_string(training_.samples()) +
            " learning samples: its output_scale (" + ScaleOf(output_scale, j) +
            ") may be too small for the feedforward this plant needs";
  }
  return text;
}

std::string LearningWatch::DescribeClear(LearningWarning warning) const {
  const std::string window = std::to_string(settings_.window);
  if (idle_samples_ >= settings_.window) {
    return std::string(ToString(warning)) + " cleared: learning was off for " + window + " samples";
  }
  if (warning == kOutputAtBound) {
    return "output_at_bound cleared: no MV's network output sat at its bound for more than " +
           Format("%.0f", 100.0 * settings_.bound_share) + " % of the last " + window + " samples";
  }
  return "learning_worsens cleared: the last window of " + window +
         " samples was no worse than the start of learning (tracking error RMS " +
         Format("%.3g", last_tracking_rms_ / std::max(reference_, settings_.tracking_rms_floor)) +
         " × the first window's)";
}

}  // namespace neurodmc::learner
