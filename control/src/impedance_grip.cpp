#include "pivotal/control/impedance_grip.h"

#include <cmath>

#include "pivotal/mechanics/grip_loop.h"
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
  return mechanics::grip_loop_spectral_radius({g.mass_kg, g.damping_Ns_per_m, g.period_s, N}, k_N_per_m);
}

double grip_loop_stiffness_limit(const ImpedanceGripOptions& g, int N) {
  return mechanics::grip_loop_stiffness_limit({g.mass_kg, g.damping_Ns_per_m, g.period_s, N});
}

}  // namespace pivotal::control
