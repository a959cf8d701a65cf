#include "plant/williams_otto_plant.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace neurodmc::plant {
namespace {

constexpr double kSecondsPerMinute = 60.0;
// Generous: a 1-min sample takes a few dozen steps at the default tolerances.
constexpr long kMaxStepsPerSample = 100000;

}  // namespace

// The SUNDIALS objects, and the inputs held over the current sample that the callbacks
// read. It lives on the heap, so the user-data pointer CVODE keeps stays valid.
struct WilliamsOttoPlant::Cvode {
  SUNContext context = nullptr;
  void* memory = nullptr;
  N_Vector y = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;

  WilliamsOttoParameters parameters;
  double feed_a = 0.0;
  double feed_b = 0.0;
  double temperature = 0.0;

  Cvode() = default;
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;
  ~Cvode() {
    if (memory != nullptr) CVodeFree(&memory);
    if (nonlinear_solver != nullptr) SUNNonlinSolFree(nonlinear_solver);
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

  // CVRhsFn: Eqs. 19-24. A non-finite derivative is a recoverable error, so that CVODE
  // retries with a smaller step and eventually fails rather than carrying NaN along.
  static int Rhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
    const auto* self = static_cast<const Cvode*>(user_data);
    const double* in = N_VGetArrayPointer(y);
    WilliamsOttoState x;
    for (int i = 0; i < kWilliamsOttoStates; ++i) x[i] = in[i];
    const WilliamsOttoState dx =
        WilliamsOttoRhs(self->parameters, self->feed_a, self->feed_b, self->temperature, x);
    double* out = N_VGetArrayPointer(ydot);
    for (int i = 0; i < kWilliamsOttoStates; ++i) out[i] = dx[i];
    return dx.allFinite() ? 0 : 1;
  }

  // Failures are reported through AdvanceStatus; CVODE must not print on the hot path.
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
                                     double sample_time_minutes, CvodeTolerances tolerances)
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

  cvode_ = std::make_unique<Cvode>();
  Cvode& c = *cvode_;
  c.parameters = parameters_;
  c.feed_a = operating_point_.feed_a;
  c.feed_b = operating_point_.feed_b;
  c.temperature = operating_point_.temperature;
  Check(SUNContext_Create(nullptr, &c.context), "SUNContext_Create");
  c.y = CheckCreated(N_VNew_Serial(kWilliamsOttoStates, c.context), "N_VNew_Serial");
  c.Load(state_);
  // Adams-Moulton with fixed-point iteration, CVODE's choice for a non-stiff problem: the
  // reactor's eigenvalues lie between -0.034 and -0.006 1/s, so over a 60-s sample no mode
  // is stiff. BDF with Newton (dense, analytic Jacobian) took 35 steps a sample after an
  // input step, to a 3 x larger error against the RK4 reference; plant/INTEGRATION.md.
  c.memory = CheckCreated(CVodeCreate(CV_ADAMS, c.context), "CVodeCreate");
  Check(CVodeSetErrHandlerFn(c.memory, &Cvode::SilentErrorHandler, nullptr),
        "CVodeSetErrHandlerFn");
  Check(CVodeInit(c.memory, &Cvode::Rhs, 0.0, c.y), "CVodeInit");
  Check(CVodeSStolerances(c.memory, tolerances_.relative, tolerances_.absolute),
        "CVodeSStolerances");
  Check(CVodeSetUserData(c.memory, &c), "CVodeSetUserData");
  c.nonlinear_solver =
      CheckCreated(SUNNonlinSol_FixedPoint(c.y, 0, c.context), "SUNNonlinSol_FixedPoint");
  Check(CVodeSetNonlinearSolver(c.memory, c.nonlinear_solver), "CVodeSetNonlinearSolver");
  Check(CVodeSetMaxNumSteps(c.memory, kMaxStepsPerSample), "CVodeSetMaxNumSteps");

  // CVODE may allocate lazily in its first CVode call. One sample at the steady state here
  // moves any such allocation into the constructor, so Advance allocates nothing.
  const double t_end = sample_time_minutes_ * kSecondsPerMinute;
  Check(CVodeSetStopTime(c.memory, t_end), "CVodeSetStopTime");
  realtype t_reached = 0.0;
  Check(CVode(c.memory, t_end, c.y, &t_reached, CV_NORMAL), "CVode (warm-up sample)");
  c.Load(state_);
  Check(CVodeReInit(c.memory, 0.0, c.y), "CVodeReInit");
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

  Cvode& c = *cvode_;
  c.feed_a = feed_a;
  c.feed_b = feed_b;
  c.temperature = temperature;
  // The held inputs jump at the sample instant, so the multistep history is restarted there.
  // Each sample runs from t = 0, which keeps runs bit-reproducible.
  c.Load(state_);
  const double t_end = sample_time_minutes_ * kSecondsPerMinute;
  if (CVodeReInit(c.memory, 0.0, c.y) < 0 || CVodeSetStopTime(c.memory, t_end) < 0) {
    return AdvanceStatus::kSolverFailure;
  }
  realtype t_reached = 0.0;
  if (CVode(c.memory, t_end, c.y, &t_reached, CV_NORMAL) < 0) {
    return AdvanceStatus::kSolverFailure;
  }
  const WilliamsOttoState next = c.Stored();
  if (!next.allFinite()) return AdvanceStatus::kSolverFailure;
  long steps = 0;
  CVodeGetNumSteps(c.memory, &steps);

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
  Cvode& c = *cvode_;
  c.feed_a = operating_point_.feed_a;
  c.feed_b = operating_point_.feed_b;
  c.temperature = operating_point_.temperature;
  c.Load(state_);
  // Cannot fail with a valid memory block and vector; Advance re-initialises anyway.
  static_cast<void>(CVodeReInit(c.memory, 0.0, c.y));
}

}  // namespace neurodmc::plant
