// The grip loop of the paper's eq. (1), m x'' + c x' = f_d - f, closed on the object's face
// through the wrist sensor's N-sample mean and one control period of actuation delay, as a
// linear discrete-time system: the controllers are designed against it (control/
// impedance_grip.h argues the paper's gains) and the preflight (analysis/preflight.h)
// refuses gains it says cannot settle on the palm the scenario's contact gives.
#pragma once

namespace pivotal::mechanics {

struct GripLoop {
  double mass_kg = 10.0;            // m
  double damping_Ns_per_m = 300.0;  // c (0 allowed: the undamped limit)
  double period_s = 0.005;          // T
  int filter_samples = 20;          // N
};

/// The loop on a face of stiffness k: the state (x_H, v_H, the filter's last N readings,
/// the depth in flight) maps linearly from one period to the next; its spectral radius
/// says whether the loop settles (< 1) or not.
double grip_loop_spectral_radius(const GripLoop& loop, double k_N_per_m);
/// The stiffest face on which the loop settles (bisection on the spectral radius over
/// 100 N/m to 1 MN/m, to 1e-12 relative).
double grip_loop_stiffness_limit(const GripLoop& loop);
/// The palm's stiffness on its face at a grip force f: the Hunt-Crossley contact's
/// f = k d^1.5 linearised there, df/dd = 1.5 k^(2/3) f^(1/3) (models/contact.md). The arm's
/// servos are in series with it and only soften it (the paper task's closing measured 5-6
/// kN/m secant against this 4.2 kN/m tangent at 25 N: the same order).
double palm_contact_stiffness_N_per_m(double hunt_crossley_stiffness_N_per_m1_5, double force_N);

}  // namespace pivotal::mechanics
