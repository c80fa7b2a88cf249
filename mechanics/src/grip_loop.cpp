#include "pivotal/mechanics/grip_loop.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace pivotal::mechanics {

double grip_loop_spectral_radius(const GripLoop& g, double k_N_per_m) {
  const int N = g.filter_samples;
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

double grip_loop_stiffness_limit(const GripLoop& g) {
  double lo = 100.0, hi = 1e6;
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(lo * hi);
    (grip_loop_spectral_radius(g, mid) < 1.0 ? lo : hi) = mid;
  }
  return lo;
}

double palm_contact_stiffness_N_per_m(double k, double f) {
  return 1.5 * std::cbrt(k * k) * std::cbrt(std::max(f, 0.0));
}

}  // namespace pivotal::mechanics
