// The object's motion from a logged pose: a smoothing differentiator (a local quadratic
// least-squares fit in time, Savitzky-Golay on the actual timestamps, so jitter and
// dropped rows are handled), giving a smoothed pose, the angular velocity and
// acceleration and the acceleration of the object frame's origin. Central differences
// of a noisy pose are useless: 0.5 deg of noise at 100 Hz gives a median angular
// acceleration of ~700 rad/s^2 against the ~0.5 rad/s^2 of a pivot.
//
// Rotations are fitted as rotation vectors relative to the window's centre sample,
// phi_j = log(R_i^T R_j) (body frame): at the centre, omega_B = phi'(0) and
// alpha_B = phi''(0) exactly (the right Jacobian of exp is I at 0 and its rate times
// phi' vanishes).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "pivotal/models/trace.h"

namespace pivotal::analysis {

struct MotionOptions {
  // Half width of the fitting window. 0.15 s: the smoothing bias of a quadratic fit in
  // the second derivative is 0.071 f'''' w^2, 0.05 rad/s^2 (10 %) at the peak of the
  // paper's 1 s quintic incline, and its noise with 0.5 deg pose noise at 100 Hz is
  // ~0.5 rad/s^2 per sample (white, so it averages out in a fit over thousands).
  double half_window_s = 0.15;
  // The rates (angular velocity and acceleration, the origin's acceleration) come from a
  // wider quartic fit: a quartic is exact in the second derivative of the quintic step
  // profiles (on a symmetric window the odd fifth-order term does not enter), and over
  // +-0.4 s its noise is ~4x below the quadratic's over +-0.15 s. Noise in these
  // regressors biases a fit (errors in variables), so they must be quiet.
  double rate_half_window_s = 0.4;
  // A fit needs at least this many samples on each side of its centre; fewer (the log's
  // ends, a gap) and the sample's motion is not valid.
  int min_samples_per_side = 2;
  std::string validate() const;
};

struct ObjectMotion {
  std::vector<Eigen::Matrix3d> R_WO;    // smoothed orientation
  std::vector<Eigen::Vector3d> p_WO;    // smoothed origin (bottom-face centre), world
  std::vector<Eigen::Vector3d> w_W;     // angular velocity, world (rad/s)
  std::vector<Eigen::Vector3d> alpha_W; // angular acceleration, world (rad/s^2)
  std::vector<Eigen::Vector3d> a_WO;    // acceleration of the origin, world (m/s^2)
  std::vector<bool> valid;              // a full window around the sample
  // Noise of the logged orientation (rad per axis): the scatter about the pose fits, a
  // median over the log.
  double orientation_noise_rad = 0.0;
};

/// The object's motion at every row of a trace with the object pose columns.
ObjectMotion object_motion(const models::Trace& trace, const MotionOptions& options = {});

/// The same, fitted on only the rows of one parity (row index % 2 == parity: 0 or 1) and
/// evaluated at every row's time. The even and odd estimates carry independent pose
/// noise: the identification uses one as the instrument of the other (errors in
/// variables). Each fit needs min_samples_per_side rows of its parity on each side.
ObjectMotion object_motion_half(const models::Trace& trace, int parity, const MotionOptions& options = {});

/// The acceleration of a point logged as x, y, z over the times t (the robot's CoM, for the
/// dynamic balancing point): the second derivative of a local quadratic least-squares fit
/// over +-half_window_s on the actual timestamps. valid[i] is false without
/// min_samples_per_side samples on each side (the log's ends, gaps). For samples dense over
/// the window the quadratic's estimate of f'' is biased by f'''' w^2 / 14 (the t^4 term's
/// projection): a sinusoid's acceleration is kept to 1 - (omega w)^2 / 14, 97 % for a 2 Hz
/// sway over +-0.05 s, where the object's +-0.4 s quartic would smooth it away.
struct PointAcceleration {
  std::vector<Eigen::Vector3d> a;
  std::vector<Eigen::Vector3d> v;  // the fit's first derivative (the rate of what was logged)
  std::vector<Eigen::Vector3d> p;  // the fit's value: what was logged, at the window's bandwidth
  std::vector<bool> valid;
};
/// point_acceleration's fit at one sample: the quadratic over the window rows [lo, hi)
/// about row i's time, t(j) and x(j) (a 3-vector) giving row j's values. Also used on a
/// stream's buffered rows (MarginsStream).
struct QuadraticFit {
  Eigen::Vector3d a, v, p;
  bool valid = false;
};
template <class Time, class Value>
QuadraticFit quadratic_fit_at(const Time& t, const Value& x, std::size_t lo, std::size_t hi, std::size_t i, double w) {
  // Normal equations of x(u) = c0 + c1 u + c2 u^2, u = (t - t_i) / w (scaled).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  // columns x, y, z
  const double ti = t(i);
  for (std::size_t j = lo; j < hi; ++j) {
    const double u = (t(j) - ti) / w;
    const Eigen::Vector3d phi(1.0, u, u * u);
    A += phi * phi.transpose();
    B += phi * x(j).transpose();
  }
  const Eigen::Matrix3d C = A.ldlt().solve(B);
  QuadraticFit f;
  f.a = 2.0 * C.row(2).transpose() / (w * w);
  f.v = C.row(1).transpose() / w;
  f.p = C.row(0).transpose();
  f.valid = f.a.allFinite() && f.v.allFinite() && f.p.allFinite();
  return f;
}

PointAcceleration point_acceleration(const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& y,
                                     const std::vector<double>& z, double half_window_s, int min_samples_per_side = 2);

}  // namespace pivotal::analysis
