#pragma once

#include <Eigen/Core>

namespace neurodmc::plant {

/// What one Advance call did. The real-time path reports, it never throws.
enum class AdvanceStatus {
  kOk,
  kBadInputSize,    ///< u or d has the wrong length.
  kNonFiniteInput,  ///< u or d holds a NaN or an infinity.
  kSolverFailure,   ///< the ODE integrator failed; the state is left as it was.
  kInvalidInput,    ///< finite but physically meaningless (e.g. a negative flow); state kept.
};

/// A sampled process in deviation variables: y, u and d are deviations from the
/// steady state. Between two samples the inputs are held (zero-order hold).
class Plant {
 public:
  virtual ~Plant() = default;

  virtual int num_outputs() const = 0;
  virtual int num_inputs() const = 0;
  virtual int num_disturbances() const = 0;
  /// The sampling interval, in the plant's own time unit.
  virtual double sample_time() const = 0;

  /// Holds u and d over one sample, integrates, and updates output() to y(k+1).
  /// Real-time safe: allocates nothing and does not throw.
  [[nodiscard]] virtual AdvanceStatus Advance(const Eigen::Ref<const Eigen::VectorXd>& u,
                                              const Eigen::Ref<const Eigen::VectorXd>& d) = 0;

  /// The measurement y(k) after the last Advance (zero at the steady state).
  virtual const Eigen::VectorXd& output() const = 0;

  /// Returns to the steady state, with every held input zero.
  virtual void Reset() = 0;
};

}  // namespace neurodmc::plant
