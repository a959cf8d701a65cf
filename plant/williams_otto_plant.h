#pragma once

#include <memory>

#include "plant/plant.h"
#include "plant/williams_otto.h"

namespace neurodmc::plant {

/// Error tolerances of the integration (ARKODE's Cash-Karp 6(4)5 explicit Runge-Kutta).
struct IntegratorTolerances {
  double relative = 1e-8;
  double absolute = 1e-12;
};

/// The Williams-Otto reactor as a sampled plant, integrated by SUNDIALS ARKODE (ERKStep).
/// Deviation variables around the operating point's steady state:
///   u = (ΔF_a kg/s, ΔT_r °R), d = (ΔF_b kg/s), y = (Δx_c, Δx_g).
/// The sample time is in minutes (the paper samples every 1 min).
class WilliamsOttoPlant final : public Plant {
 public:
  /// @throws std::invalid_argument on a sample time ≤ 0, tolerances that are not finite
  /// and > 0, or a meaningless operating point (see SolveWilliamsOttoSteadyState);
  /// std::runtime_error when the steady state does not converge or ARKODE cannot be set up.
  WilliamsOttoPlant(WilliamsOttoParameters parameters, WilliamsOttoOperatingPoint operating_point,
                    double sample_time_minutes = 1.0, IntegratorTolerances tolerances = {});
  ~WilliamsOttoPlant() override;
  WilliamsOttoPlant(const WilliamsOttoPlant&) = delete;
  WilliamsOttoPlant& operator=(const WilliamsOttoPlant&) = delete;

  int num_outputs() const override { return 2; }
  int num_inputs() const override { return 2; }
  int num_disturbances() const override { return 1; }
  double sample_time() const override { return sample_time_minutes_; }
  /// Holds F_a, T_r and F_b over one sample and integrates with ARKODE (re-initialised at
  /// each sample, since the held inputs jump there). Returns kBadInputSize, kNonFiniteInput,
  /// kInvalidInput (F_a < 0, F_b < 0, F_a + F_b ≤ 0 or T_r ≤ 0 in absolute terms) or
  /// kSolverFailure, and then leaves state() and output() as they were.
  /// Real-time safe: allocates nothing and does not throw.
  [[nodiscard]] AdvanceStatus Advance(const Eigen::Ref<const Eigen::VectorXd>& u,
                                      const Eigen::Ref<const Eigen::VectorXd>& d) override;
  const Eigen::VectorXd& output() const override { return output_; }
  void Reset() override;

  /// The full state (absolute mass fractions) after the last Advance.
  const WilliamsOttoState& state() const { return state_; }
  const WilliamsOttoState& steady_state() const { return steady_state_; }
  /// The integrator's internal steps in the last successful Advance (0 after Reset).
  long last_step_count() const { return last_step_count_; }

 private:
  struct Integrator;  // SUNDIALS handles, kept out of the header
  WilliamsOttoParameters parameters_;
  WilliamsOttoOperatingPoint operating_point_;
  double sample_time_minutes_;
  IntegratorTolerances tolerances_;
  WilliamsOttoState steady_state_;
  WilliamsOttoState state_;
  Eigen::VectorXd output_;
  long last_step_count_ = 0;
  std::unique_ptr<Integrator> integrator_;
};

}  // namespace neurodmc::plant
