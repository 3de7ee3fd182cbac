#include "systems/simulation/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "common/string_format.h"
#include "systems/simulation/serial_vector_kernels.h"
#include "systems/simulation/simulation_error.h"

namespace slung {

// RAII owner of the SUNDIALS objects, destroyed in reverse order of creation.
struct CvodeIntegrator::Impl {
  SUNContext sunctx = nullptr;
  N_Vector y = nullptr;
  N_Vector y_out = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;
  void* mem = nullptr;
  double t_internal = 0.0;   // CVODE's own time (may be ahead of the context after a step)
  double stop_time = NAN;    // stop time currently set in CVODE
  double last_target = NAN;  // target of the previous step, to count steps towards it
  long steps_towards_target = 0;
  // A root CVODE returned beyond the current target (y holds the state there).
  bool root_pending = false;
  double t_root = NAN;
  std::vector<int> roots_found;
  // Counters of earlier segments (CVodeReInit resets CVODE's own).
  long base_steps = 0;
  long base_error_test_failures = 0;
  std::string last_error;

  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    if (nonlinear_solver != nullptr) SUNNonlinSolFree(nonlinear_solver);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (y_out != nullptr) N_VDestroy(y_out);
    if (y != nullptr) N_VDestroy(y);
    if (sunctx != nullptr) SUNContext_Free(&sunctx);
  }
};

namespace {

void Check(int flag, const char* call) {
  if (flag < 0) {
    char* name = CVodeGetReturnFlagName(flag);
    std::string text = std::string("CVODE setup failed in ") + call + ": " + name;
    std::free(name);
    throw std::runtime_error(text);
  }
}

void ErrorHandler(int, const char* module, const char* function, char* msg, void* data) {
  auto* last = static_cast<std::string*>(data);
  *last = std::string(module) + "::" + function + ": " + msg;
}

}  // namespace

int CvodeIntegrator::Rhs(double t, void* y, void* ydot, void* user_data) {
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  const bool ok = self->EvalDerivatives(t, N_VGetArrayPointer(static_cast<N_Vector>(y)),
                                        N_VGetArrayPointer(static_cast<N_Vector>(ydot)));
  return ok ? 0 : -1;  // negative: unrecoverable, CVODE returns CV_RHSFUNC_FAIL
}

int CvodeIntegrator::Roots(double t, void* y, double* g, void* user_data) {
  auto* self = static_cast<CvodeIntegrator*>(user_data);
  const bool ok = self->EvalGuards(t, N_VGetArrayPointer(static_cast<N_Vector>(y)), g);
  return ok ? 0 : -1;  // CVODE returns CV_RTFUNC_FAIL
}

void CvodeIntegrator::DoSetWitnessGuards() {
  Impl& s = *impl_;
  if (s.mem == nullptr) return;
  const int n = num_guards();
  CVRootFn roots = [](sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
    return Roots(t, y, g, data);
  };
  Check(CVodeRootInit(s.mem, n, n > 0 ? roots : nullptr), "CVodeRootInit");
  s.roots_found.assign(n, 0);
  s.root_pending = false;
  if (n == 0) return;
  std::vector<int> directions(n);
  for (int i = 0; i < n; ++i) {
    switch (guard_directions()[i]) {
      case WitnessDirection::kPositiveThenNonPositive:
        directions[i] = -1;
        break;
      case WitnessDirection::kNegativeThenNonNegative:
        directions[i] = 1;
        break;
      case WitnessDirection::kCrossesZero:
        directions[i] = 0;
        break;
    }
  }
  Check(CVodeSetRootDirection(s.mem, directions.data()), "CVodeSetRootDirection");
  Check(CVodeSetNoInactiveRootWarn(s.mem), "CVodeSetNoInactiveRootWarn");
}

double CvodeIntegrator::FinishAtRoot() {
  Impl& s = *impl_;
  s.root_pending = false;
  Check(CVodeGetRootInfo(s.mem, s.roots_found.data()), "CVodeGetRootInfo");
  std::vector<char>& crossed = mutable_crossed();
  for (int i = 0; i < num_guards(); ++i) crossed[i] = s.roots_found[i] != 0;
  SetCrossing(true);
  context().SetTimeAndContinuousState(s.t_root, N_VGetArrayPointer(s.y));
  return s.t_root;
}

CvodeIntegrator::CvodeIntegrator(const System& system, Context* context, CvodeOptions options)
    : Integrator(system, context), options_(options), impl_(std::make_unique<Impl>()) {
  if (!(options.relative_tolerance > 0) || !(options.absolute_tolerance > 0)) {
    throw std::invalid_argument("CvodeIntegrator: tolerances must be > 0");
  }
  if (options.max_steps <= 0) throw std::invalid_argument("CvodeIntegrator: max_steps must be > 0");
  const int n = system.num_continuous_states();
  if (n == 0) return;  // nothing to integrate; Step() only advances time
  Impl& s = *impl_;
  if (SUNContext_Create(nullptr, &s.sunctx) != 0) throw std::runtime_error("SUNContext_Create");
  s.y = N_VNew_Serial(n, s.sunctx);
  // CVODE's vectors are clones of y: with the fused operations a linear combination is one
  // pass over the vector instead of a scale and a sum per term (the same arithmetic).
  Check(N_VEnableFusedOps_Serial(s.y, SUNTRUE), "N_VEnableFusedOps_Serial");
  // The same kernels built optimised (bit-for-bit the same results); CVODE's and the fixed-point
  // solver's work vectors are clones of y and inherit them.
  UseOptimizedSerialKernels(s.y);
  // The interpolation target too: CVodeGetDky's linear combination dispatches on it.
  s.y_out = N_VClone(s.y);
  const auto x = context->get_continuous_state();
  std::copy(x.data(), x.data() + n, N_VGetArrayPointer(s.y));
  const bool adams = options.method == CvodeOptions::Method::kAdams;
  s.mem = CVodeCreate(adams ? CV_ADAMS : CV_BDF, s.sunctx);
  if (s.mem == nullptr) throw std::runtime_error("CVodeCreate failed");
  Check(CVodeSetErrHandlerFn(s.mem, ErrorHandler, &s.last_error), "CVodeSetErrHandlerFn");
  auto rhs = [](sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    return Rhs(t, y, ydot, data);
  };
  Check(CVodeInit(s.mem, rhs, context->get_time(), s.y), "CVodeInit");
  Check(CVodeSetUserData(s.mem, this), "CVodeSetUserData");
  Check(CVodeSStolerances(s.mem, options.relative_tolerance, options.absolute_tolerance),
        "CVodeSStolerances");
  Check(CVodeSetMaxNumSteps(s.mem, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step_size > 0) Check(CVodeSetMaxStep(s.mem, options.max_step_size), "MaxStep");
  if (adams) {
    s.nonlinear_solver = SUNNonlinSol_FixedPoint(s.y, 0, s.sunctx);
    Check(CVodeSetNonlinearSolver(s.mem, s.nonlinear_solver), "CVodeSetNonlinearSolver");
  } else {
    s.matrix = SUNDenseMatrix(n, n, s.sunctx);
    s.linear_solver = SUNLinSol_Dense(s.y, s.matrix, s.sunctx);
    Check(CVodeSetLinearSolver(s.mem, s.linear_solver, s.matrix), "CVodeSetLinearSolver");
  }
  s.t_internal = context->get_time();
}

CvodeIntegrator::~CvodeIntegrator() = default;

std::string CvodeIntegrator::description() const {
  return StrFormat("CVODE %s, rtol %g, atol %g",
                   options_.method == CvodeOptions::Method::kAdams ? "Adams" : "BDF",
                   options_.relative_tolerance, options_.absolute_tolerance);
}

void CvodeIntegrator::DoReset() {
  Impl& s = *impl_;
  if (s.mem == nullptr) return;
  long steps = 0, etf = 0;
  CVodeGetNumSteps(s.mem, &steps);
  CVodeGetNumErrTestFails(s.mem, &etf);
  s.base_steps += steps;
  s.base_error_test_failures += etf;
  const auto x = context().get_continuous_state();
  std::copy(x.data(), x.data() + x.size(), N_VGetArrayPointer(s.y));
  Check(CVodeReInit(s.mem, context().get_time(), s.y), "CVodeReInit");
  s.t_internal = context().get_time();
  s.stop_time = NAN;
  s.root_pending = false;
}

double CvodeIntegrator::DoStep(double t_target, double t_stop) {
  Impl& s = *impl_;
  Context& c = context();
  if (t_target != s.last_target) {
    s.last_target = t_target;
    s.steps_towards_target = 0;
  }
  if (s.root_pending && s.t_root <= t_target) return FinishAtRoot();
  if (s.t_internal < t_target && !s.root_pending) {
    if (s.stop_time != t_stop) {
      Check(CVodeSetStopTime(s.mem, t_stop), "CVodeSetStopTime");
      s.stop_time = t_stop;
    }
    double t_ret = s.t_internal;
    // In one-step mode tout only bounds the first step size; use the horizon, not the next
    // output time, so output sampling does not change the steps CVODE takes.
    const int flag = CVode(s.mem, t_stop, s.y, &t_ret, CV_ONE_STEP);
    if (flag < 0) {
      RethrowPendingFailure(t_ret);
      char* name = CVodeGetReturnFlagName(flag);
      std::string cause = std::string("CVODE error ") + name;
      std::free(name);
      if (!s.last_error.empty()) cause += " (" + s.last_error + ")";
      throw SimulationError(t_ret, cause);
    }
    // CVODE may recover from a failed evaluation by shrinking the step; a system that threw
    // (or produced NaN) has reported a real failure, so stop here either way.
    RethrowPendingFailure(t_ret);
    if (flag == CV_TSTOP_RETURN) s.stop_time = NAN;  // CVODE disables a reached stop time
    s.t_internal = t_ret;
    if (flag == CV_ROOT_RETURN) {
      // CVODE's own step may end beyond the root; the interpolant stays valid up to there.
      Check(CVodeGetCurrentTime(s.mem, &s.t_internal), "CVodeGetCurrentTime");
      s.root_pending = true;
      s.t_root = t_ret;
    }
    if (++s.steps_towards_target > options_.max_steps) {
      throw SimulationError(t_ret, "CVODE error CV_TOO_MUCH_WORK: more than " +
                                       std::to_string(options_.max_steps) +
                                       " steps without reaching t = " + std::to_string(t_target) +
                                       " (too much work)");
    }
    long steps = 0, etf = 0;
    CVodeGetNumSteps(s.mem, &steps);
    CVodeGetNumErrTestFails(s.mem, &etf);
    mutable_statistics().steps = s.base_steps + steps;
    mutable_statistics().error_test_failures = s.base_error_test_failures + etf;
    if (s.root_pending && t_ret <= t_target) return FinishAtRoot();
    if (s.root_pending) {
      Check(CVodeGetDky(s.mem, t_target, 0, s.y_out), "CVodeGetDky");
      c.SetTimeAndContinuousState(t_target, N_VGetArrayPointer(s.y_out));
      return t_target;
    }
    if (t_ret < t_target) {
      c.SetTimeAndContinuousState(t_ret, N_VGetArrayPointer(s.y));
      return t_ret;
    }
    if (t_ret == t_target) {
      c.SetTimeAndContinuousState(t_target, N_VGetArrayPointer(s.y));
      return t_target;
    }
  }
  // CVODE's last step went past the target: interpolate back (no new RHS evaluations).
  Check(CVodeGetDky(s.mem, t_target, 0, s.y_out), "CVodeGetDky");
  c.SetTimeAndContinuousState(t_target, N_VGetArrayPointer(s.y_out));
  return t_target;
}

}  // namespace slung
