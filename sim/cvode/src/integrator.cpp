// CVODE behind pivotal::cvode::Integrator. SUNDIALS is linked statically into this shared
// library and hidden (see CMakeLists.txt): nothing of it may appear in integrator.h.
#include "pivotal/cvode/integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace pivotal::cvode {
namespace {

// The state behind Integrator::Impl, at namespace scope so that the C callbacks below can
// name it (Impl itself is private to Integrator).
struct Workspace {
  std::size_t n = 0;
  Integrator::Rhs rhs;
  Options options;

  SUNContext context = nullptr;
  N_Vector y = nullptr;  // the initial state handed to CVodeInit, then every output
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* cvode = nullptr;

  bool initialized = false;  // CVodeInit done
  bool started = false;      // reset() called at least once
  double t = 0.0;
  std::string message;
  std::string error_message;    // the last error CVODE reported during the current call
  std::string warning_message;  // the first warning CVODE issued during the current call
  int warnings = 0;
  std::string exception_message;  // what() of an exception caught in the right-hand side

  long rhs_calls = 0;
  Stats previous;  // the CVODE counters of the runs before the last CVodeReInit
  Stats current;   // the CVODE counters of this run, read after each advance()

  Workspace() = default;
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  ~Workspace() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (jacobian != nullptr) SUNMatDestroy(jacobian);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  void clear_messages() {
    error_message.clear();
    warning_message.clear();
    warnings = 0;
    exception_message.clear();
  }

  void read_counters() {
    Stats s;  // rhs_evaluations stays 0: the trampoline counts those
    CVodeGetNumSteps(cvode, &s.steps);
    CVodeGetNumJacEvals(cvode, &s.jacobian_evaluations);
    CVodeGetNumNonlinSolvIters(cvode, &s.nonlinear_iterations);
    CVodeGetNumErrTestFails(cvode, &s.error_test_failures);
    CVodeGetNumNonlinSolvConvFails(cvode, &s.convergence_failures);
    CVodeGetNumLinSolvSetups(cvode, &s.linear_setups);
    current = s;
  }
};

// C callbacks: nothing may be thrown through CVODE's C frames.
int rhs_trampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* w = static_cast<Workspace*>(user_data);
  ++w->rhs_calls;
  try {
    return w->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (const std::exception& e) {
    try {
      w->exception_message = e.what();
    } catch (...) {
    }
  } catch (...) {
    try {
      w->exception_message = "unknown exception";
    } catch (...) {
    }
  }
  return -1;
}

void error_handler(int error_code, const char* /*module*/, const char* function, char* msg, void* user_data) {
  auto* w = static_cast<Workspace*>(user_data);
  try {
    const std::string text = std::string(function) + ": " + msg;
    if (error_code != CV_WARNING) {
      w->error_message = text;  // the last error is the one behind the flag returned
    } else if (w->warnings++ == 0) {
      w->warning_message = text;  // the first warning; later ones tend to repeat it
    }
  } catch (...) {
  }
}

std::string flag_name(int flag, char* (*namer)(long) = CVodeGetReturnFlagName) {
  char* name = namer(flag);  // malloc'ed by CVODE
  std::string result = name != nullptr ? name : "CV_" + std::to_string(flag);
  std::free(name);
  return result;
}

// For calls that fail only on a programming error (ours or CVODE's): throw, do not return.
void check(const Workspace& w, int flag, const char* call, char* (*namer)(long) = CVodeGetReturnFlagName) {
  if (flag >= 0) return;
  std::string what = std::string("pivotal::cvode: ") + call + " failed: " + flag_name(flag, namer);
  if (!w.error_message.empty()) what += ": " + w.error_message;
  throw std::runtime_error(what);
}

std::string str(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

void validate(std::size_t n, const Integrator::Rhs& rhs, const Options& o) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("pivotal::cvode::Options: " + what); };
  if (n == 0) throw std::invalid_argument("pivotal::cvode::Integrator: expected at least one state, got n = 0");
  if (!rhs) throw std::invalid_argument("pivotal::cvode::Integrator: the right-hand side is empty");
  if (!(o.relative_tolerance >= 0.0))
    fail("relative_tolerance must be >= 0, got " + str(o.relative_tolerance));
  if (!(o.absolute_tolerance >= 0.0))
    fail("absolute_tolerance must be >= 0, got " + str(o.absolute_tolerance));
  if (o.relative_tolerance == 0.0 && o.absolute_tolerance == 0.0 && o.absolute_tolerances.empty())
    fail("relative_tolerance and absolute_tolerance are both 0");
  if (!o.absolute_tolerances.empty()) {
    if (o.absolute_tolerances.size() != n)
      fail("absolute_tolerances needs one value per component (" + std::to_string(n) + "), got " +
           std::to_string(o.absolute_tolerances.size()));
    for (double a : o.absolute_tolerances)
      if (!(a >= 0.0)) fail("absolute_tolerances must be >= 0, got " + str(a));
  }
  if (o.max_steps <= 0) fail("max_steps must be > 0, got " + std::to_string(o.max_steps));
  if (!(o.max_step_s >= 0.0)) fail("max_step_s must be >= 0 (0: no limit), got " + str(o.max_step_s));
  if (o.max_order < 1 || o.max_order > 5) fail("max_order must be in 1..5 (BDF), got " + std::to_string(o.max_order));
  if (o.linear_setup_frequency < 0) fail("linear_setup_frequency must be >= 0 (0: CVODE's default), got " + std::to_string(o.linear_setup_frequency));
  if (o.jacobian_frequency < 0) fail("jacobian_frequency must be >= 0 (0: CVODE's default), got " + std::to_string(o.jacobian_frequency));
  if (!(o.delta_gamma_max_setup >= 0.0)) fail("delta_gamma_max_setup must be >= 0 (0: CVODE's default), got " + str(o.delta_gamma_max_setup));
}

// CVODE's Newton systems (I - gamma J) x = b solved by Eigen's partial-pivoting LU
// instead of SUNDIALS' own dense LU (SUNDlsMat_denseGETRF/GETRS: unblocked loops that
// took a quarter of the paper run's time once the matrix was reused; Eigen's LU is
// blocked and vectorised). The same factorisation in exact arithmetic; a zero pivot is
// reported as SUNDIALS' dense solver does (recoverable: CVODE retries with a smaller step).
struct EigenLu {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  sunindextype last_flag = 0;
};

SUNLinearSolver_Type eigen_lu_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID eigen_lu_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int eigen_lu_initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }

int eigen_lu_setup(SUNLinearSolver S, SUNMatrix A) {
  auto& c = *static_cast<EigenLu*>(S->content);
  const auto n = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(A));
  // SUNDIALS stores a dense matrix column-major, as Eigen's default.
  const Eigen::Map<const Eigen::MatrixXd> M(SUNDenseMatrix_Data(A), n, n);
  c.lu.compute(M);
  const auto d = c.lu.matrixLU().diagonal();
  for (Eigen::Index k = 0; k < n; ++k)
    if (d[k] == 0.0) {
      c.last_flag = static_cast<sunindextype>(k + 1);
      return SUNLS_LUFACT_FAIL;
    }
  c.last_flag = 0;
  return SUNLS_SUCCESS;
}

int eigen_lu_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  auto& c = *static_cast<EigenLu*>(S->content);
  const auto n = c.lu.matrixLU().rows();
  const Eigen::Map<const Eigen::VectorXd> rhs(N_VGetArrayPointer(b), n);
  Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(x), n);
  out = c.lu.solve(rhs);
  return SUNLS_SUCCESS;
}

sunindextype eigen_lu_last_flag(SUNLinearSolver S) { return static_cast<EigenLu*>(S->content)->last_flag; }

int eigen_lu_free(SUNLinearSolver S) {
  if (S == nullptr) return SUNLS_SUCCESS;
  delete static_cast<EigenLu*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver eigen_lu_solver(SUNContext context, std::size_t n) {
  SUNLinearSolver S = SUNLinSolNewEmpty(context);
  if (S == nullptr) return nullptr;
  S->ops->gettype = eigen_lu_type;
  S->ops->getid = eigen_lu_id;
  S->ops->initialize = eigen_lu_initialize;
  S->ops->setup = eigen_lu_setup;
  S->ops->solve = eigen_lu_solve;
  S->ops->lastflag = eigen_lu_last_flag;
  S->ops->free = eigen_lu_free;
  auto* c = new EigenLu;
  c->lu = Eigen::PartialPivLU<Eigen::MatrixXd>(static_cast<Eigen::Index>(n));
  S->content = c;
  return S;
}

}  // namespace

struct Integrator::Impl : Workspace {};

Integrator::Integrator(std::size_t n, Rhs rhs, const Options& options) : impl_(std::make_unique<Impl>()) {
  validate(n, rhs, options);
  Impl& d = *impl_;
  d.n = n;
  d.rhs = std::move(rhs);
  d.options = options;

  check(d, SUNContext_Create(nullptr, &d.context), "SUNContext_Create");
  const auto length = static_cast<sunindextype>(n);
  d.y = N_VNew_Serial(length, d.context);
  if (d.y == nullptr) throw std::runtime_error("pivotal::cvode: N_VNew_Serial failed");
  N_VConst(0.0, d.y);
  d.jacobian = SUNDenseMatrix(length, length, d.context);
  if (d.jacobian == nullptr) throw std::runtime_error("pivotal::cvode: SUNDenseMatrix failed");
  d.linear_solver = eigen_lu_solver(d.context, n);
  if (d.linear_solver == nullptr) throw std::runtime_error("pivotal::cvode: SUNLinSolNewEmpty failed");
  d.cvode = CVodeCreate(CV_BDF, d.context);
  if (d.cvode == nullptr) throw std::runtime_error("pivotal::cvode: CVodeCreate failed");

  check(d, CVodeSetErrHandlerFn(d.cvode, error_handler, static_cast<Workspace*>(&d)), "CVodeSetErrHandlerFn");
  check(d, CVodeSetUserData(d.cvode, static_cast<Workspace*>(&d)), "CVodeSetUserData");
  check(d, CVodeSetMaxNumSteps(d.cvode, options.max_steps), "CVodeSetMaxNumSteps");
  check(d, CVodeSetMaxOrd(d.cvode, options.max_order), "CVodeSetMaxOrd");
  if (options.max_step_s > 0.0) check(d, CVodeSetMaxStep(d.cvode, options.max_step_s), "CVodeSetMaxStep");
}

Integrator::~Integrator() = default;

void Integrator::reset(double t0, const double* y0) {
  Impl& d = *impl_;
  std::copy(y0, y0 + d.n, N_VGetArrayPointer(d.y));
  d.clear_messages();
  if (!d.initialized) {
    check(d, CVodeInit(d.cvode, rhs_trampoline, t0, d.y), "CVodeInit");
    if (d.options.absolute_tolerances.empty()) {
      check(d, CVodeSStolerances(d.cvode, d.options.relative_tolerance, d.options.absolute_tolerance),
            "CVodeSStolerances");
    } else {
      N_Vector atol = N_VNew_Serial(static_cast<sunindextype>(d.n), d.context);
      std::copy(d.options.absolute_tolerances.begin(), d.options.absolute_tolerances.end(), N_VGetArrayPointer(atol));
      const int flag = CVodeSVtolerances(d.cvode, d.options.relative_tolerance, atol);  // CVODE keeps its own copy
      N_VDestroy(atol);
      check(d, flag, "CVodeSVtolerances");
    }
    // Newton iteration (CVODE's default nonlinear solver) with a dense direct solve; no
    // Jacobian function: CVODE uses difference quotients.
    check(d, CVodeSetLinearSolver(d.cvode, d.linear_solver, d.jacobian), "CVodeSetLinearSolver",
          CVodeGetLinReturnFlagName);
    if (d.options.linear_setup_frequency > 0)
      check(d, CVodeSetLSetupFrequency(d.cvode, d.options.linear_setup_frequency), "CVodeSetLSetupFrequency");
    if (d.options.jacobian_frequency > 0)
      check(d, CVodeSetJacEvalFrequency(d.cvode, d.options.jacobian_frequency), "CVodeSetJacEvalFrequency",
            CVodeGetLinReturnFlagName);
    if (d.options.delta_gamma_max_setup > 0.0)
      check(d, CVodeSetDeltaGammaMaxLSetup(d.cvode, d.options.delta_gamma_max_setup), "CVodeSetDeltaGammaMaxLSetup");
    d.initialized = true;
  } else {
    // CVodeReInit zeroes CVODE's counters (and the next step its linear solver's):
    // keep the totals so far.
    const Stats& c = d.current;
    d.previous.steps += c.steps;
    d.previous.jacobian_evaluations += c.jacobian_evaluations;
    d.previous.nonlinear_iterations += c.nonlinear_iterations;
    d.previous.error_test_failures += c.error_test_failures;
    d.previous.convergence_failures += c.convergence_failures;
    d.previous.linear_setups += c.linear_setups;
    d.current = Stats{};
    check(d, CVodeReInit(d.cvode, t0, d.y), "CVodeReInit");
  }
  d.started = true;
  d.t = t0;
  d.message.clear();
}

bool Integrator::advance(double t_out, double* y, bool stop_at_t_out) {
  Impl& d = *impl_;
  if (!d.started) {
    d.message = "pivotal::cvode: advance() called before reset()";
    return false;
  }
  const double* y_now = N_VGetArrayPointer(d.y);
  if (t_out == d.t) {  // CVODE rejects a zero-length first interval (CV_TOO_CLOSE)
    std::copy(y_now, y_now + d.n, y);
    d.message.clear();
    return true;
  }
  d.clear_messages();
  if (stop_at_t_out) check(d, CVodeSetStopTime(d.cvode, t_out), "CVodeSetStopTime");
  sunrealtype t_reached = d.t;
  const int flag = CVode(d.cvode, t_out, d.y, &t_reached, CV_NORMAL);
  d.read_counters();
  d.t = t_reached;
  std::copy(y_now, y_now + d.n, y);
  if (flag < 0) {
    const std::string& text = !d.error_message.empty() ? d.error_message : d.warning_message;
    d.message = flag_name(flag) + ": " + (text.empty() ? "(no message from CVODE)" : text);
    if (!d.exception_message.empty()) d.message += " (the right-hand side threw: " + d.exception_message + ")";
    return false;
  }
  d.message.clear();
  if (d.warnings > 0) {
    d.message = "CV_WARNING: " + d.warning_message;
    if (d.warnings > 1) d.message += " (" + std::to_string(d.warnings) + " warnings in all)";
  }
  return true;
}

double Integrator::time() const { return impl_->t; }

const std::string& Integrator::message() const { return impl_->message; }

Stats Integrator::stats() const {
  const Impl& d = *impl_;
  Stats s;
  s.steps = d.previous.steps + d.current.steps;
  s.rhs_evaluations = d.rhs_calls;
  s.jacobian_evaluations = d.previous.jacobian_evaluations + d.current.jacobian_evaluations;
  s.nonlinear_iterations = d.previous.nonlinear_iterations + d.current.nonlinear_iterations;
  s.error_test_failures = d.previous.error_test_failures + d.current.error_test_failures;
  s.convergence_failures = d.previous.convergence_failures + d.current.convergence_failures;
  s.linear_setups = d.previous.linear_setups + d.current.linear_setups;
  return s;
}

std::size_t Integrator::size() const { return impl_->n; }

}  // namespace pivotal::cvode
