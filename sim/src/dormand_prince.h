// An explicit, error-controlled Runge-Kutta integrator (Dormand-Prince 5(4), FSAL) for
// the high-gain plant's reduced equations (reduced_dynamics.h): no Simbody types.
// Internal header.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace pivotal::sim {

struct DormandPrinceOptions {
  double relative_tolerance = 1e-4;
  std::vector<double> absolute_tolerances;  // one per state component
  long max_steps = 20000;                   // per advance
  double first_step_s = 1e-3;
  // Components [begin, begin + 4) that hold a unit quaternion: normalised after each
  // accepted step (as Simbody's integrators project theirs).
  std::vector<int> quaternions;
};

struct DormandPrinceStats {
  long steps = 0, rejected = 0, rhs_evaluations = 0;
};

class DormandPrince {
 public:
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;
  DormandPrince(std::size_t n, Rhs rhs, DormandPrinceOptions options);
  /// Advances y (at time()) to t_end, landing on it exactly; the right-hand side is
  /// evaluated afresh at the start (it may have changed since the last advance: a control
  /// tick), the step size carries over. False when it fails (max_steps, a step size
  /// underflow; a non-finite trial step is rejected and the step shrunk): y then holds
  /// the last accepted state, at time().
  bool advance(double t_end, std::vector<double>& y);
  void reset(double t) { t_ = t; }
  double time() const { return t_; }
  const std::string& message() const { return message_; }
  const DormandPrinceStats& stats() const { return stats_; }

 private:
  std::size_t n_;
  Rhs rhs_;
  DormandPrinceOptions o_;
  double t_ = 0.0, h_ = 0.0;
  std::vector<double> k_[7], ytmp_, ynew_;
  DormandPrinceStats stats_;
  std::string message_;
};

}  // namespace pivotal::sim
