// A free body's state and Newton-Euler equations, as the reduced and the servo
// equations share them (no Simbody types). Internal header.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "pivotal/models/constants.h"

namespace pivotal::sim {

// A free body's pose and velocity from its states (Simbody's Free mobilizer with
// identity frames: q the quaternion w x y z and the origin; u the angular velocity and
// the origin's velocity, ground).
inline void free_body(const double* q, const double* u, Eigen::Matrix3d& R, Eigen::Vector3d& p, Eigen::Vector3d& w,
                      Eigen::Vector3d& v) {
  R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  p = Eigen::Vector3d(q[4], q[5], q[6]);
  w = Eigen::Vector3d(u[0], u[1], u[2]);
  v = Eigen::Vector3d(u[3], u[4], u[5]);
}

// qdot of that body: the quaternion's rate for a ground-frame angular velocity,
// (1/2) (0, w) * q, and the origin's velocity; udot = (dw, a).
inline void free_body_rate(const double* q, const double* u, const Eigen::Vector3d& dw, const Eigen::Vector3d& a,
                           double* qdot, double* udot) {
  const Eigen::Vector3d qv(q[1], q[2], q[3]), w(u[0], u[1], u[2]);
  qdot[0] = -0.5 * w.dot(qv);
  const Eigen::Vector3d dqv = 0.5 * (q[0] * w + w.cross(qv));
  for (int k = 0; k < 3; ++k) {
    qdot[1 + k] = dqv[k];
    qdot[4 + k] = u[3 + k];
    udot[k] = dw[k];
    udot[3 + k] = a[k];
  }
}

// The Newton-Euler equations of a rigid assembly about its reference point o, for the
// unknown acceleration (dw, a_o) of the rigid motion all its bodies share (on the robot
// the joints' prescribed motion is the bias): the spatial inertia's rows accumulated
// body by body and the wrench that is left once the bias accelerations are paid for.
struct SpatialBalance {
  double M = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();    // sum m r, r from o to a body's CoM
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();    // sum I_c + m (|r|^2 1 - r r^T): inertia about o
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), N = Eigen::Vector3d::Zero();  // applied minus bias, moment about o
  // A body of mass m, CoM r from o, central inertia I (ground), angular velocity w, its
  // CoM's and its angular bias accelerations b_c, b_w.
  void body(double m, const Eigen::Vector3d& r, const Eigen::Matrix3d& I, const Eigen::Vector3d& w,
            const Eigen::Vector3d& b_c, const Eigen::Vector3d& b_w) {
    M += m;
    h += m * r;
    K += I + m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    const Eigen::Vector3d f = m * (Eigen::Vector3d(0, 0, -kStandardGravity_mps2) - b_c);  // weight less the bias's
    F += f;
    N += r.cross(f) - I * b_w - w.cross(I * w);
  }
  void force(const Eigen::Vector3d& r, const Eigen::Vector3d& f) {  // at r from o
    F += f;
    N += r.cross(f);
  }
  // [M 1, -[h]x; [h]x, K] (a_o, dw) = (F, N): the symmetric positive definite spatial
  // inertia about o.
  void solve(Eigen::Vector3d& dw, Eigen::Vector3d& a) const {
    Eigen::Matrix<double, 6, 6> A;
    Eigen::Matrix3d hx;
    hx << 0, -h.z(), h.y(), h.z(), 0, -h.x(), -h.y(), h.x(), 0;
    A << M * Eigen::Matrix3d::Identity(), -hx, hx, K;
    Eigen::Matrix<double, 6, 1> b;
    b << F, N;
    const Eigen::Matrix<double, 6, 1> x = A.llt().solve(b);
    a = x.head<3>();
    dw = x.tail<3>();
  }
};

}  // namespace pivotal::sim
