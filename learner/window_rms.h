#pragma once

#include <Eigen/Core>
#include <string>

namespace neurodmc::learner {

/// The RMS of a vector signal over a window of samples: the square root of the mean, over
/// the window's samples and the vector's entries, of (weight_i · v_i)² (of v_i² without a
/// weight). What the learning supervisor and the learning watch judge their windows by.
/// Real-time safe after construction: Add(), Rms() and Clear() allocate nothing.
class WindowRms {
 public:
  /// @p size entries per sample; @p weight one per entry, or empty for none (1 each).
  explicit WindowRms(int size, Eigen::VectorXd weight = {});

  /// One sample of @p size entries (a wrong size aborts: a programming error).
  void Add(const Eigen::Ref<const Eigen::VectorXd>& v);
  /// The RMS of the samples added since the last Clear(); 0 before the first.
  double Rms() const;
  void Clear();

  int samples() const { return samples_; }
  int size() const { return size_; }

 private:
  int size_;
  Eigen::VectorXd weight_;  // empty: unweighted
  double sum_ = 0.0;        // Σ over the window of ‖weight ∘ v‖²
  int samples_ = 0;
};

/// A check of one setting, for the constructors of the supervisor and the watch.
/// @throws std::invalid_argument "<owner>: <field> must be <rule>, got <value>" unless
/// @p condition.
void RequireSetting(bool condition, const char* owner, const std::string& field,
                    const std::string& rule, double value);

/// The weights that make (r − y) / cv_scale: 1 / cv_scale, or 1 for every CV when
/// @p cv_scale is empty.
/// @throws std::invalid_argument, the message starting with @p owner, when cv_scale is not
/// empty and has not @p num_cvs entries, or an entry is not finite and > 0.
Eigen::VectorXd InverseCvScale(const Eigen::VectorXd& cv_scale, int num_cvs,
                               const std::string& owner);

}  // namespace neurodmc::learner
