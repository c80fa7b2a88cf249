// pivotal::cvode: SUNDIALS CVODE (BDF, Newton, dense direct linear solver) behind a plain
// interface. The library carries its own static copy of SUNDIALS and exports none of its
// symbols or types, so it can share a process with Simbody, whose libSimTKmath exports an
// old, incompatible copy of the same functions (trap A in DEPENDENCIES.md).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#if defined(__GNUC__)
#define PIVOTAL_CVODE_API __attribute__((visibility("default")))
#else
#define PIVOTAL_CVODE_API
#endif

namespace pivotal::cvode {

/// Checked by the Integrator constructor (std::invalid_argument saying which field is wrong).
struct Options {
  double relative_tolerance = 1e-4;  // >= 0
  double absolute_tolerance = 1e-6;  // >= 0, scalar, for every component...
  std::vector<double> absolute_tolerances;  // ...unless this holds one (>= 0) per component
  long max_steps = 100000;           // > 0, internal steps per advance() call
  double max_step_s = 0.0;           // >= 0; 0: no limit
  int max_order = 5;                 // BDF order, 1..5
  // How long CVODE reuses its Newton matrix I - gamma J and its Jacobian J (0: CVODE's
  // defaults, 20 steps, 51 steps, and a refactorisation once gamma changes by 30 %).
  long linear_setup_frequency = 0;     // >= 0, steps between matrix setups (CVodeSetLSetupFrequency)
  long jacobian_frequency = 0;         // >= 0, steps between Jacobian evaluations (CVodeSetJacEvalFrequency)
  double delta_gamma_max_setup = 0.0;  // >= 0, relative change of gamma that forces a setup (CVodeSetDeltaGammaMaxLSetup)
};

/// Counters cumulative since construction (summed over reset()s).
struct Stats {
  long steps = 0;
  long rhs_evaluations = 0;  // every call of the right-hand side, difference-quotient Jacobians included
  long jacobian_evaluations = 0;
  long nonlinear_iterations = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;  // of the nonlinear (Newton) solver
  long linear_setups = 0;         // factorisations of the Newton matrix
};

class PIVOTAL_CVODE_API Integrator {
 public:
  /// Right-hand side ydot = f(t, y), both arrays of size(); return 0 on success, > 0 for a
  /// recoverable error (CVODE retries with a smaller step), < 0 to stop. An exception it
  /// throws stops the integration like a negative return; its what() ends up in message().
  using Rhs = std::function<int(double t, const double* y, double* ydot)>;

  /// Throws std::invalid_argument for n == 0, an empty rhs or invalid options.
  Integrator(std::size_t n, Rhs rhs, const Options& options = {});
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// (Re)starts at t0 from y0 (size() values; CVodeReInit after the first call): call it after
  /// any discontinuity of the right-hand side.
  void reset(double t0, const double* y0);

  /// Integrates to t_out (CV_NORMAL: internal steps may pass t_out, the output is
  /// interpolated; with stop_at_t_out, none passes it: use that when the right-hand side
  /// changes at t_out, e.g. a controller acting there). Writes the state at the time reached into y (size() values): y(t_out) on
  /// success, the last successful internal step on failure. Returns false on failure, with
  /// message() saying why (CVODE's flag name and text); reset() before integrating again.
  /// On success message() is empty, or holds a CVODE warning issued during the call.
  bool advance(double t_out, double* y, bool stop_at_t_out = false);

  /// The time reached by the last advance(), or t0 after reset().
  double time() const;
  const std::string& message() const;
  Stats stats() const;
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pivotal::cvode
