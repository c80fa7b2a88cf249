// The paper's grip impedance, eq. (1): m x_H'' + c x_H' = f_d - f_x, x_H the hand's
// displacement along the grasped face's inward normal (added to the hand's position
// command), f_x the measured normal grip force (pressing positive), f_d the desired one.
// Below f_d the hand is pushed in, above it backs off; there is no spring, so in contact
// with a face of stiffness k the loop settles at f_x = f_d, x_H = f_d / k past first touch.
//
// Discretised exactly for a force held over each control period (zero-order hold): with
// a = c / m and u = (f_d - f_x) / m,
//   v+ = v e^{-aT} + (u / a)(1 - e^{-aT}),
//   x+ = x + (u / a) T + (v - u / a)(1 - e^{-aT}) / a,
// which is stable for any period (the free hand's velocity decays by e^{-aT} per period)
// and, as c -> 0, the constant-acceleration step (a series below aT = 1e-6).
//
// The closed loop is another matter. On a face of stiffness k, eq. (1) is a mass-damper
// pushed by k x: a second-order loop with natural frequency sqrt(k / m) and damping ratio
// c / (2 sqrt(k m)); the paper's mean of the last 20 readings delays the force by
// (N - 1) T / 2 = 47.5 ms and one period of actuation adds T. Linearised, with m = 10 kg,
// c = 300 N s/m, T = 5 ms, the loop settles only for k below 8.4 kN/m with N = 20 (123 kN/m
// with N = 1): the spectral radius of its one-period map, computed in control_test
// (PivotTask.TheImpedanceLoopSettles...). The simulated palm on the box face, through the
// arm's servos, measures 5-6 kN/m at 25 N (the closing's force against its depth): inside
// the limit, settling in about 0.5 s, but with a margin of under 2; a stiffer hand or
// wrist would need a shorter filter or more damping.
#pragma once

#include <string>

namespace pivotal::control {

struct ImpedanceGripOptions {
  double mass_kg = 10.0;            // m (paper's scenario: 10 kg)
  double damping_Ns_per_m = 300.0;  // c (300 N s/m: time constant m / c = 33 ms)
  double force_N = 25.0;            // f_d
  double period_s = 0.005;          // the control period T
  /// Empty when valid; else what is wrong ("expected ..."). m > 0, c >= 0, f_d >= 0, T > 0.
  std::string validate() const;
};

class ImpedanceGrip {
 public:
  /// Throws InputError for invalid options.
  explicit ImpedanceGrip(const ImpedanceGripOptions& options);
  /// One control period with the (filtered) measured grip force; returns x_H after it.
  double step(double measured_force_N);
  double offset_m() const { return x_; }
  double velocity_mps() const { return v_; }
  void reset() { x_ = v_ = 0.0; }
  const ImpedanceGripOptions& options() const { return o_; }

 private:
  ImpedanceGripOptions o_;
  double decay_, gain_v_, gain_x_, gain_xv_;  // the exact step's coefficients
  double x_ = 0.0, v_ = 0.0;
};

/// The grip loop of eq. (1) closed on a spring face of stiffness k through the N-sample
/// mean filter and one period of actuation delay, linearised: the state (x_H, v_H, the
/// filter's last N readings, the depth in flight) maps linearly from one period to the
/// next. Its spectral radius says whether the loop settles (< 1) or not.
double grip_loop_spectral_radius(const ImpedanceGripOptions& options, int filter_samples, double k_N_per_m);
/// The stiffest face on which that loop settles (bisection on the spectral radius over
/// 100 N/m to 1 MN/m, to 1e-12 relative).
double grip_loop_stiffness_limit(const ImpedanceGripOptions& options, int filter_samples);

}  // namespace pivotal::control
