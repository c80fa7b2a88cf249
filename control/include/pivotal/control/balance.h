// The paper's balance (after Harada et al. 2005): the robot moves its CoM so that the
// static balancing point p_s, computed from the measured hand forces (paper eqs. 4-5 as
// derived in pivotal/mechanics/balance.h), stays at the centre c of the support polygon.
//
// The law, per control period T, from the robot's estimate of its CoM x (its kinematic
// model) and the filtered wrist forces:
//   D  = p_s(x, f) - x                   the hand forces' shift of the balancing point
//   D~ = D_p + low-pass(D - D_p, feedforward_s)   (first order, exact for a held input)
//   I += -(T / integral_s) (p_s - c)     integral of the error
//   x_ref = c - D~ + I                   clamped to within max_offset_m of c
// D_p is the shift a model of the hand forces predicts (the task's: the plan's statics,
// control/pivot_task.h), 0 without one (the paper's law): what the model foresees the CoM
// takes at once, only the rest goes through the low-pass. The task passes its prediction
// low-passed over 1.5 s (D_s): for a step of forces its model foresees exactly, D~ = D_s +
// low-pass(D - D_s) = 1 + 2 e^(-t / 1.5 s) - 3 e^(-t / 1 s) of the step, a lead over the
// plain low-pass's 1 - e^(-t / 1 s) (0.42 of the way at 0.3 s against 0.26) that overshoots
// by 13 % at 2.4 s. It is fed forward: the loop below is the same with it, but for the
// model's own dependence on the CoM (through the hands' F_z / (M g + F_z), a few percent).
// The feed-forward is the lever rule: with the hand forces steady, x = c - D puts p_s at c
// in one step. The integral removes what the feed-forward cannot see: the whole-body IK
// trades the CoM task against the hands (the CoM sits some 25-50 mm from its target on the
// paper task) and the model's CoM is not the true one.
//
// Stability. Let the CoM follow x_ref with the IK/servo lag (tens of ms) and let the hand
// forces depend on the CoM through the grip: dD/dx = g (the CoM moves, the hands stay on
// their targets only to the IK's tracking error e per metre of CoM motion, and a hand error
// moves p_s by z_hand k_t / W per metre: 0.62 m x 8e4 N/m / 569 N = 87 with a stiff
// grip). Quasi-statically (lags << the loop's time constants) the error p_s - c then obeys
//   feed-forward alone: p_s - c -> -g (D~ - D), a loop gain of -g through the low-pass;
//   integral alone: a first-order pole at -(1 + g) / integral_s.
// Both are stable for -1 < g < 1 and slow against the lags; with the paper's eq. (1) grip
// the normal direction is soft and e is the IK's residual (a few percent), so |g| ~ 87 e
// is of order 1 at worst. feedforward_s = 1 s and integral_s = 2 s put the loop's bandwidth
// at 0.5-1 rad/s. That is a decade below the robot's own slow mode, not only the filter's
// delay: measured on the paper task, 0.2 s / 0.5 s (2-5 rad/s, fine against the 47.5 ms
// filter) set the standing robot rocking sideways at ~2 Hz (12 rad/s), the CoP touching
// the soles' edges (|zmp_y| 0.16 m), through the servos' and the grip's compliance that
// this quasi-static argument leaves out; 1 s / 2 s keep |zmp_y| under 0.03 m. max_offset_m
// keeps a wrong force reading (a sensor fault, a lost grip) from walking the CoM out of
// the support polygon.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

namespace pivotal::control {

struct BalanceOptions {
  double robot_mass_kg = 58.0;
  double period_s = 0.005;
  double feedforward_s = 1.0;  // low-pass time constant on the hand forces' shift D
  double integral_s = 2.0;     // integral time: the error's decay time with D steady
  double max_offset_m = 0.06;  // |x_ref - c| per axis at most
  /// Empty when valid; else what is wrong. All positive and finite.
  std::string validate() const;
};

/// A hand on the object as the robot knows it: where (its kinematics) and the force it
/// exerts ON the object (its wrist sensor, filtered), world.
struct HandReading {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
};

class BalanceLaw {
 public:
  /// Throws InputError for invalid options.
  explicit BalanceLaw(const BalanceOptions& options);
  /// One control period: the CoM reference (floor, world) for the next one.
  /// planned_shift_W: the shift D_p that a model of the hand forces predicts for this
  /// period (the plan's statics); the feed-forward passes it at once and low-passes only
  /// what the measured shift differs from it, D~ = D_p + low-pass(D - D_p). Zero: the
  /// paper's law.
  Eigen::Vector2d step(const Eigen::Vector3d& p_WCom, const std::array<HandReading, 2>& hands,
                       const Eigen::Vector2d& support_centre_W, const Eigen::Vector2d& planned_shift_W = Eigen::Vector2d::Zero());
  /// The static balancing point from the CoM and the hand readings (the law's measurement,
  /// no state changed); NaN when the feet would have to pull.
  Eigen::Vector2d balancing_point_of(const Eigen::Vector3d& p_WCom, const std::array<HandReading, 2>& hands) const;
  /// Forget the state (the CoM reference starts again from the lever rule).
  void reset();
  const Eigen::Vector2d& reference() const { return ref_; }
  /// The balancing point computed at the last step (NaN before the first, or when the feet
  /// would have to pull).
  const Eigen::Vector2d& balancing_point() const { return p_s_; }
  const BalanceOptions& options() const { return o_; }

 private:
  BalanceOptions o_;
  double ff_decay_ = 0.0;
  bool started_ = false;
  Eigen::Vector2d shift_ = Eigen::Vector2d::Zero();     // low-pass(D - D_p)
  Eigen::Vector2d integral_ = Eigen::Vector2d::Zero();  // I
  Eigen::Vector2d ref_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_s_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
};

}  // namespace pivotal::control
