#include "pivotal/control/impedance_grip.h"

#include <Eigen/Dense>
#include <cmath>

#include "pivotal/models/error.h"

namespace pivotal::control {

std::string ImpedanceGripOptions::validate() const {
  if (!(mass_kg > 0.0 && std::isfinite(mass_kg))) return "expected a positive impedance mass (kg)";
  if (!(damping_Ns_per_m >= 0.0 && std::isfinite(damping_Ns_per_m))) return "expected a damping of 0 or more (N s/m)";
  if (!(force_N >= 0.0 && std::isfinite(force_N))) return "expected a desired grip force of 0 or more (N)";
  if (!(period_s > 0.0 && std::isfinite(period_s))) return "expected a positive control period (s)";
  return {};
}

ImpedanceGrip::ImpedanceGrip(const ImpedanceGripOptions& options) : o_(options) {
  if (const std::string why = o_.validate(); !why.empty()) throw InputError("impedance grip options", 0, 0, why);
  const double T = o_.period_s, a = o_.damping_Ns_per_m / o_.mass_kg, aT = a * T;
  // v+ = decay v + gain_v u;  x+ = x + gain_xv v + gain_x u  (u = (f_d - f) / m).
  decay_ = std::exp(-aT);
  if (aT > 1e-6) {
    const double one_minus = -std::expm1(-aT);  // 1 - e^{-aT}, accurate for small aT
    gain_v_ = one_minus / a;
    gain_xv_ = one_minus / a;
    gain_x_ = (T - one_minus / a) / a;
  } else {
    // Series in aT: the constant-acceleration step and its first correction.
    gain_v_ = T * (1.0 - aT / 2.0);
    gain_xv_ = T * (1.0 - aT / 2.0);
    gain_x_ = T * T * (0.5 - aT / 6.0);
  }
}

double ImpedanceGrip::step(double measured_force_N) {
  const double u = (o_.force_N - measured_force_N) / o_.mass_kg;
  const double v = v_;
  v_ = decay_ * v + gain_v_ * u;
  x_ += gain_xv_ * v + gain_x_ * u;
  return x_;
}

double grip_loop_spectral_radius(const ImpedanceGripOptions& g, int N, double k_N_per_m) {
  const double T = g.period_s, a = g.damping_Ns_per_m / g.mass_kg, e = std::exp(-a * T);
  const int n = 2 + N + 1;  // x, v, N readings, the depth in flight
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd s0 = Eigen::VectorXd::Zero(n);
    s0(j) = 1.0;
    const double x = s0(0), v = s0(1), in_flight = s0(n - 1);
    Eigen::VectorXd readings(N);
    readings(0) = k_N_per_m * in_flight;  // the face pushes back on the depth commanded a period ago
    for (int i = 1; i < N; ++i) readings(i) = s0(2 + i - 1);
    const double u = -readings.mean() / g.mass_kg;  // (f_d - f) / m about the fixed point
    // v(T) = v e^{-aT} + (u / a)(1 - e^{-aT});  x(T) = x + (u / a) T + (v - u / a)(1 - e^{-aT}) / a,
    // and for aT -> 0 (no damping) their limits, v + u T and x + v T + u T^2 / 2.
    double v1, x1;
    if (a * T > 1e-6) {
      v1 = v * e + (u / a) * (1 - e);
      x1 = x + (u / a) * T + (v - u / a) * (1 - e) / a;
    } else {
      v1 = v + u * T;
      x1 = x + v * T + 0.5 * u * T * T;
    }
    Eigen::VectorXd s1(n);
    s1(0) = x1;
    s1(1) = v1;
    s1.segment(2, N) = readings;
    s1(n - 1) = x1;
    A.col(j) = s1;
  }
  return A.eigenvalues().cwiseAbs().maxCoeff();
}

double grip_loop_stiffness_limit(const ImpedanceGripOptions& g, int N) {
  double lo = 100.0, hi = 1e6;
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(lo * hi);
    (grip_loop_spectral_radius(g, N, mid) < 1.0 ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace pivotal::control
