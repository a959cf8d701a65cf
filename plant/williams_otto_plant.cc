#include "plant/williams_otto_plant.h"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::plant {
namespace {

constexpr double kSecondsPerMinute = 60.0;
// A 1-min sample takes about a dozen steps at the default tolerances. Inputs far outside the
// reactor's range make it stiff, and an explicit method then crawls: T_r + 500 °R took 25,000
// steps (40 ms), + 1500 °R failed after 100,000 (150 ms; found by tests/fuzz). Past 5,000
// steps (about 8 ms) the sample is refused as a solver failure, so that a wild control
// cannot stall the plant's loop.
constexpr long kMaxStepsPerSample = 5000;

}  // namespace

// The SUNDIALS objects, and the inputs held over the current sample that the callbacks
// read. It lives on the heap, so the user-data pointer ARKODE keeps stays valid.
struct WilliamsOttoPlant::Integrator {
  SUNContext context = nullptr;
  void* memory = nullptr;
  N_Vector y = nullptr;

  WilliamsOttoParameters parameters;
  double feed_a = 0.0;
  double feed_b = 0.0;
  double temperature = 0.0;

  Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;
  ~Integrator() {
    if (memory != nullptr) ERKStepFree(&memory);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  void Load(const WilliamsOttoState& x) {
    double* data = N_VGetArrayPointer(y);
    for (int i = 0; i < kWilliamsOttoStates; ++i) data[i] = x[i];
  }
  WilliamsOttoState Stored() const {
    const double* data = N_VGetArrayPointer(y);
    WilliamsOttoState x;
    for (int i = 0; i < kWilliamsOttoStates; ++i) x[i] = data[i];
    return x;
  }

  // ARKRhsFn: Eqs. 19-24. A non-finite derivative is an error, so that the integration
  // fails rather than carrying NaN along.
  static int Rhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
    const auto* self = static_cast<const Integrator*>(user_data);
    const double* in = N_VGetArrayPointer(y);
    WilliamsOttoState x;
    for (int i = 0; i < kWilliamsOttoStates; ++i) x[i] = in[i];
    const WilliamsOttoState dx =
        WilliamsOttoRhs(self->parameters, self->feed_a, self->feed_b, self->temperature, x);
    double* out = N_VGetArrayPointer(ydot);
    for (int i = 0; i < kWilliamsOttoStates; ++i) out[i] = dx[i];
    return dx.allFinite() ? 0 : 1;
  }

  // Failures are reported through AdvanceStatus; ARKODE must not print on the hot path.
  static void SilentErrorHandler(int /*error_code*/, const char* /*module*/,
                                 const char* /*function*/, char* /*message*/, void* /*eh_data*/) {}
};

namespace {

void Check(int flag, const char* what) {
  if (flag < 0) {
    throw std::runtime_error(std::string("WilliamsOttoPlant: ") + what + " failed with flag " +
                             std::to_string(flag));
  }
}
template <typename T>
T* CheckCreated(T* pointer, const char* what) {
  if (pointer == nullptr)
    throw std::runtime_error(std::string("WilliamsOttoPlant: ") + what + " returned null");
  return pointer;
}

}  // namespace

WilliamsOttoPlant::WilliamsOttoPlant(WilliamsOttoParameters parameters,
                                     WilliamsOttoOperatingPoint operating_point,
                                     double sample_time_minutes, IntegratorTolerances tolerances)
    : parameters_(parameters),
      operating_point_(operating_point),
      sample_time_minutes_(sample_time_minutes),
      tolerances_(tolerances),
      output_(Eigen::VectorXd::Zero(2)) {
  if (!std::isfinite(sample_time_minutes) || !(sample_time_minutes > 0.0)) {
    throw std::invalid_argument("WilliamsOttoPlant: sample time must be > 0 min, got " +
                                std::to_string(sample_time_minutes));
  }
  if (!std::isfinite(tolerances.relative) || !std::isfinite(tolerances.absolute) ||
      !(tolerances.relative > 0.0) || !(tolerances.absolute > 0.0)) {
    throw std::invalid_argument(
        "WilliamsOttoPlant: tolerances must be finite and > 0: relative = " +
        std::to_string(tolerances.relative) +
        ", absolute = " + std::to_string(tolerances.absolute));
  }
  // Throws std::invalid_argument on a meaningless operating point.
  steady_state_ = SolveWilliamsOttoSteadyState(
      parameters_, operating_point_.feed_a, operating_point_.feed_b, operating_point_.temperature);
  state_ = steady_state_;

  integrator_ = std::make_unique<Integrator>();
  Integrator& c = *integrator_;
  c.parameters = parameters_;
  c.feed_a = operating_point_.feed_a;
  c.feed_b = operating_point_.feed_b;
  c.temperature = operating_point_.temperature;
  Check(SUNContext_Create(nullptr, &c.context), "SUNContext_Create");
  c.y = CheckCreated(N_VNew_Serial(kWilliamsOttoStates, c.context), "N_VNew_Serial");
  c.Load(state_);
  // An explicit Runge-Kutta method, Cash-Karp 6(4)5: the reactor is not stiff (its
  // eigenvalues lie between -0.034 and -0.006 1/s), and the held inputs jump at every
  // sample, so a multistep method (CVODE's Adams or BDF) restarts at order 1 each sample and
  // spends ~20 steps climbing back. A one-step method has no history to lose: 11 steps a
  // sample, 50 x closer to the RK4 reference than CVODE was; plant/INTEGRATION.md.
  c.memory = CheckCreated(ERKStepCreate(&Integrator::Rhs, 0.0, c.y, c.context), "ERKStepCreate");
  Check(ERKStepSetErrHandlerFn(c.memory, &Integrator::SilentErrorHandler, nullptr),
        "ERKStepSetErrHandlerFn");
  Check(ERKStepSetTableNum(c.memory, ARKODE_CASH_KARP_6_4_5), "ERKStepSetTableNum");
  Check(ERKStepSStolerances(c.memory, tolerances_.relative, tolerances_.absolute),
        "ERKStepSStolerances");
  Check(ERKStepSetUserData(c.memory, &c), "ERKStepSetUserData");
  Check(ERKStepSetMaxNumSteps(c.memory, kMaxStepsPerSample), "ERKStepSetMaxNumSteps");

  // ARKODE may allocate lazily in its first evolve. One sample at the steady state here
  // moves any such allocation into the constructor, so Advance allocates nothing.
  const double t_end = sample_time_minutes_ * kSecondsPerMinute;
  Check(ERKStepSetStopTime(c.memory, t_end), "ERKStepSetStopTime");
  realtype t_reached = 0.0;
  Check(ERKStepEvolve(c.memory, t_end, c.y, &t_reached, ARK_NORMAL), "ERKStepEvolve (warm-up)");
  c.Load(state_);
  Check(ERKStepReInit(c.memory, &Integrator::Rhs, 0.0, c.y), "ERKStepReInit");
}

WilliamsOttoPlant::~WilliamsOttoPlant() = default;

AdvanceStatus WilliamsOttoPlant::Advance(const Eigen::Ref<const Eigen::VectorXd>& u,
                                         const Eigen::Ref<const Eigen::VectorXd>& d) {
  if (u.size() != num_inputs() || d.size() != num_disturbances()) {
    return AdvanceStatus::kBadInputSize;
  }
  if (!u.allFinite() || !d.allFinite()) return AdvanceStatus::kNonFiniteInput;
  const double feed_a = operating_point_.feed_a + u[0];
  const double temperature = operating_point_.temperature + u[1];
  const double feed_b = operating_point_.feed_b + d[0];
  // Pure-component feeds cannot be negative, the reactor must flow, and T_r is absolute.
  if (!std::isfinite(feed_a) || !std::isfinite(feed_b) || !std::isfinite(temperature) ||
      feed_a < 0.0 || feed_b < 0.0 || !(feed_a + feed_b > 0.0) || !(temperature > 0.0)) {
    return AdvanceStatus::kInvalidInput;
  }

  Integrator& c = *integrator_;
  c.feed_a = feed_a;
  c.feed_b = feed_b;
  c.temperature = temperature;
  // The held inputs jump at the sample instant, so the step-size history is restarted there.
  // Each sample runs from t = 0, which keeps runs bit-reproducible.
  c.Load(state_);
  const double t_end = sample_time_minutes_ * kSecondsPerMinute;
  if (ERKStepReInit(c.memory, &Integrator::Rhs, 0.0, c.y) < 0 ||
      ERKStepSetStopTime(c.memory, t_end) < 0) {
    return AdvanceStatus::kSolverFailure;
  }
  realtype t_reached = 0.0;
  if (ERKStepEvolve(c.memory, t_end, c.y, &t_reached, ARK_NORMAL) < 0) {
    return AdvanceStatus::kSolverFailure;
  }
  const WilliamsOttoState next = c.Stored();
  if (!next.allFinite()) return AdvanceStatus::kSolverFailure;
  long steps = 0;
  ERKStepGetNumSteps(c.memory, &steps);

  state_ = next;
  last_step_count_ = steps;
  output_[0] = state_[kXc] - steady_state_[kXc];  // Δx_c
  output_[1] = state_[kXg] - steady_state_[kXg];  // Δx_g
  return AdvanceStatus::kOk;
}

void WilliamsOttoPlant::Reset() {
  state_ = steady_state_;
  output_.setZero();
  last_step_count_ = 0;
  Integrator& c = *integrator_;
  c.feed_a = operating_point_.feed_a;
  c.feed_b = operating_point_.feed_b;
  c.temperature = operating_point_.temperature;
  c.Load(state_);
  // Cannot fail with a valid memory block and vector; Advance re-initialises anyway.
  static_cast<void>(ERKStepReInit(c.memory, &Integrator::Rhs, 0.0, c.y));
}

}  // namespace neurodmc::plant
