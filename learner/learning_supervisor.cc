#include "learner/learning_supervisor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "learner/demand.h"
#include "learner/window_rms.h"

namespace neurodmc::learner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The RMS over every weight, bias weights included; NaN when any weight is not finite (an
// overflowing sum of finite weights stays +Inf, so "exploded", not "non-finite").
double WeightRms(const std::vector<Eigen::MatrixXd>& weights) {
  double sum = 0.0;
  Eigen::Index count = 0;
  for (const Eigen::MatrixXd& w : weights) {
    const double squares = w.squaredNorm();
    // One pass in the common case: a finite sum of squares means finite weights.
    if (!std::isfinite(squares) && !w.allFinite()) return std::numeric_limits<double>::quiet_NaN();
    sum += squares;
    count += w.size();
  }
  return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
}

void Require(bool condition, const std::string& field, const std::string& rule, double value) {
  RequireSetting(condition, "LearningSupervisor", field, rule, value);
}

// The settings, once checked (cv_scale is checked where it is inverted).
SupervisorSettings Validated(SupervisorSettings s, int num_cvs) {
  if (num_cvs < 1) {
    throw std::invalid_argument("LearningSupervisor: num_cvs must be at least 1, got " +
                                std::to_string(num_cvs));
  }
  Require(s.window >= 2, "window", "at least 2", s.window);
  // Written as !(x > bound) rejects NaN as well.
  Require(std::isfinite(s.weight_growth_limit) && s.weight_growth_limit > 1.0,
          "weight_growth_limit", "finite and > 1", s.weight_growth_limit);
  Require(std::isfinite(s.weight_rms_floor) && s.weight_rms_floor > 0.0, "weight_rms_floor",
          "finite and > 0", s.weight_rms_floor);
  Require(std::isfinite(s.weight_rms_limit) && s.weight_rms_limit > 0.0, "weight_rms_limit",
          "finite and > 0", s.weight_rms_limit);
  Require(std::isfinite(s.training_rise_factor) && s.training_rise_factor > 1.0,
          "training_rise_factor", "finite and > 1", s.training_rise_factor);
  Require(std::isfinite(s.training_rms_floor) && s.training_rms_floor >= 0.0, "training_rms_floor",
          "finite and >= 0", s.training_rms_floor);
  Require(std::isfinite(s.tracking_factor) && s.tracking_factor > 1.0, "tracking_factor",
          "finite and > 1", s.tracking_factor);
  Require(std::isfinite(s.tracking_reference) && s.tracking_reference >= 0.0, "tracking_reference",
          "finite and >= 0 (0: from the first window)", s.tracking_reference);
  Require(std::isfinite(s.tracking_rms_floor) && s.tracking_rms_floor >= 0.0, "tracking_rms_floor",
          "finite and >= 0", s.tracking_rms_floor);
  Require(s.tracking_best_windows >= 1, "tracking_best_windows", "at least 1",
          s.tracking_best_windows);
  Require(s.tracking_best_factor == 0.0 ||
              (std::isfinite(s.tracking_best_factor) && s.tracking_best_factor > 1.0),
          "tracking_best_factor", "0 (off) or finite and > 1", s.tracking_best_factor);
  return s;
}

}  // namespace

const char* ToString(SupervisorCriterion criterion) {
  switch (criterion) {
    case SupervisorCriterion::kNone:
      return "none";
    case SupervisorCriterion::kNonFiniteWeights:
      return "non_finite_weights";
    case SupervisorCriterion::kWeightsExploded:
      return "weights_exploded";
    case SupervisorCriterion::kTrainingErrorRising:
      return "training_error_rising";
    case SupervisorCriterion::kTrackingAboveBest:
      return "tracking_above_best";
    case SupervisorCriterion::kTrackingErrorHigh:
      return "tracking_error_high";
  }
  return "unknown";
}

LearningSupervisor::LearningSupervisor(const Mlp& network, int num_cvs, SupervisorSettings settings)
    : settings_(Validated(std::move(settings), num_cvs)),
      num_mvs_(network.num_outputs()),
      num_cvs_(num_cvs),
      training_(num_mvs_),
      tracking_(num_cvs_, InverseCvScale(settings_.cv_scale, num_cvs_, "LearningSupervisor")) {
  const double rms = WeightRms(network.weights());
  if (!std::isfinite(rms)) {
    throw std::invalid_argument("LearningSupervisor: the network's weights must be finite");
  }
  good_weights_ = network.weights();  // the only allocation of the snapshot
  Restart(network);
}

void LearningSupervisor::ClearWindow() {
  training_.Clear();
  tracking_.Clear();
}

void LearningSupervisor::TakeSnapshot(const Mlp& network, double weight_rms) {
  const std::vector<Eigen::MatrixXd>& weights = network.weights();
  Demand(weights.size() == good_weights_.size(), "the network has the snapshot's layers");
  for (std::size_t l = 0; l < weights.size(); ++l) {
    // Same sizes, so Eigen copies into the existing storage.
    Demand(weights[l].rows() == good_weights_[l].rows() &&
               weights[l].cols() == good_weights_[l].cols(),
           "the network has the snapshot's layer sizes");
    good_weights_[l] = weights[l];
  }
  good_weight_rms_ = weight_rms;
}

void LearningSupervisor::Restart(const Mlp& network) {
  ClearWindow();
  windows_ = 0;
  lowest_training_rms_ = kInf;
  reference_ = settings_.tracking_reference;
  has_reference_ = reference_ > 0.0;
  last_training_rms_ = 0.0;
  last_tracking_rms_ = 0.0;
  // The start weights have no measured window: the first window that passes replaces them.
  good_tracking_rms_ = kInf;
  good_window_ = 0;
  windows_above_best_ = 0;
  const double rms = WeightRms(network.weights());
  if (std::isfinite(rms) && rms <= settings_.weight_rms_limit) TakeSnapshot(network, rms);
}

void LearningSupervisor::Resume(const Mlp& network) {
  paused_ = false;
  Restart(network);
}

void LearningSupervisor::RestoreLastGood(Mlp* network) const {
  Demand(network != nullptr, "network != nullptr");
  std::vector<Eigen::MatrixXd>& weights = network->mutable_weights();
  Demand(weights.size() == good_weights_.size(), "the network has the snapshot's layers");
  for (std::size_t l = 0; l < weights.size(); ++l) {
    Demand(weights[l].rows() == good_weights_[l].rows() &&
               weights[l].cols() == good_weights_[l].cols(),
           "the network has the snapshot's layer sizes");
    weights[l] = good_weights_[l];
  }
}

SupervisorVerdict LearningSupervisor::Trigger(SupervisorCriterion criterion, double value,
                                              double limit) {
  paused_ = true;
  ++triggers_;
  last_reason_ = criterion;
  ClearWindow();
  SupervisorVerdict verdict;
  verdict.rollback = true;
  verdict.criterion = criterion;
  verdict.value = value;
  verdict.limit = limit;
  return verdict;
}

SupervisorVerdict LearningSupervisor::Observe(const SupervisorSample& sample, const Mlp& network) {
  if (!settings_.enabled || paused_) return {};
  Demand(sample.training_error.size() == num_mvs_, "training_error has one entry per MV");
  Demand(sample.tracking_error.size() == num_cvs_, "tracking_error has one entry per CV");

  // The weights, every sample: a blow-up must not act on the plant for a whole window.
  const double weight_rms = WeightRms(network.weights());
  if (std::isnan(weight_rms)) {
    return Trigger(SupervisorCriterion::kNonFiniteWeights, weight_rms, 0.0);
  }
  const double growth_limit =
      settings_.weight_growth_limit * std::max(good_weight_rms_, settings_.weight_rms_floor);
  const double weight_limit = std::min(growth_limit, settings_.weight_rms_limit);
  if (weight_rms > weight_limit) {
    return Trigger(SupervisorCriterion::kWeightsExploded, weight_rms, weight_limit);
  }

  // A window is `window` consecutive samples with learning on; a gap drops the partial one.
  if (!sample.learning) {
    ClearWindow();
    return {};
  }
  training_.Add(sample.training_error);
  tracking_.Add(sample.tracking_error);  // divided by cv_scale
  if (training_.samples() < settings_.window) return {};
  return EndWindow(weight_rms, network);
}

SupervisorVerdict LearningSupervisor::EndWindow(double weight_rms, const Mlp& network) {
  const double training_rms = training_.Rms();
  const double tracking_rms = tracking_.Rms();
  ClearWindow();
  ++windows_;
  last_training_rms_ = training_rms;
  last_tracking_rms_ = tracking_rms;

  // The comparisons are written so that a NaN error trips them.
  const double training_limit =
      settings_.training_rise_factor * std::max(lowest_training_rms_, settings_.training_rms_floor);
  if (!(training_rms <= training_limit)) {
    return Trigger(SupervisorCriterion::kTrainingErrorRising, training_rms, training_limit);
  }
  if (has_reference_) {
    const double tracking_limit =
        settings_.tracking_factor * std::max(reference_, settings_.tracking_rms_floor);
    if (!(tracking_rms <= tracking_limit)) {
      return Trigger(SupervisorCriterion::kTrackingErrorHigh, tracking_rms, tracking_limit);
    }
  } else if (!std::isfinite(tracking_rms)) {
    return Trigger(SupervisorCriterion::kTrackingErrorHigh, tracking_rms, kInf);
  } else {
    // The first window after the (re)start: the network is still about as it was.
    reference_ = tracking_rms;
    has_reference_ = true;
  }
  lowest_training_rms_ = std::min(lowest_training_rms_, training_rms);
  // The last good weights are those of the best tracking window so far (below).
  if (settings_.tracking_best_factor > 0.0 && std::isfinite(good_tracking_rms_)) {
    const double best_limit =
        settings_.tracking_best_factor * std::max(good_tracking_rms_, settings_.tracking_rms_floor);
    windows_above_best_ = tracking_rms <= best_limit ? 0 : windows_above_best_ + 1;
    if (windows_above_best_ >= settings_.tracking_best_windows) {
      return Trigger(SupervisorCriterion::kTrackingAboveBest, tracking_rms, best_limit);
    }
  }

  if (tracking_rms <= good_tracking_rms_) {
    TakeSnapshot(network, weight_rms);
    good_tracking_rms_ = tracking_rms;
    good_window_ = windows_;
  }
  return {};
}

}  // namespace neurodmc::learner
