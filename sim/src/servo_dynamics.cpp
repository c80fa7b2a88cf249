#include "servo_dynamics.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "free_body.h"
#include "point_contact.h"
#include "simtk_eigen.h"

namespace pivotal::sim {

using namespace SimTK;

namespace {
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
Vec6 six(const Eigen::Vector3d& top, const Eigen::Vector3d& bottom) {
  Vec6 x;
  x << top, bottom;
  return x;
}
// Spatial vectors about the ground origin, ground frame: a motion (w, v_O) and a force
// (n_O, f). m x x (motion on motion) and m x* f (motion on force).
Vec6 cross_motion(const Vec6& m, const Vec6& x) {
  return six(m.head<3>().cross(x.head<3>()), m.head<3>().cross(x.tail<3>()) + m.tail<3>().cross(x.head<3>()));
}
Vec6 cross_force(const Vec6& m, const Vec6& f) {
  return six(m.head<3>().cross(f.head<3>()) + m.tail<3>().cross(f.tail<3>()), m.head<3>().cross(f.tail<3>()));
}
// A body's spatial inertia about the ground origin: mass m, CoM c, central inertia I_c.
Mat6 inertia_about_origin(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I_c) {
  const Eigen::Matrix3d C = skew(c);
  Mat6 I;
  I << I_c - m * C * C, m * C, -m * C, m * Eigen::Matrix3d::Identity();
  return I;
}
// The wrench of a force f at point p, about the origin.
Vec6 wrench(const Eigen::Vector3d& p, const Eigen::Vector3d& f) { return six(p.cross(f), f); }
}  // namespace

ServoDynamics::ServoDynamics(const World& w) : w_(w), tree_(w), box_(w, tree_, "ServoDynamics") {
  if (w.servo->prescribed()) throw std::invalid_argument("ServoDynamics: the joints are prescribed (the high-gain plant)");
  State s = w.system.getDefaultState();
  w.system.realize(s, Stage::Model);
  if (s.getNZ() != 0) throw std::invalid_argument("ServoDynamics: the system has auxiliary states");
  nq_ = s.getNQ();
  nu_ = s.getNU();
  for (const RobotTree::Link& l : tree_.links()) {
    const MobilizedBody& mb = w.matter.getMobilizedBody(l.body);
    q_of_.push_back(mb.getFirstQIndex(s));
    u_of_.push_back(mb.getFirstUIndex(s));
  }
  if (w.matter.getMobilizedBody(w.base).getNumQ(s) != 7) throw std::invalid_argument("ServoDynamics: the base is not quaternion-free");
  int counted_u = 6 + static_cast<int>(tree_.links().size()) - 1;
  if (w.box.isValid()) {
    const MobilizedBody& box = w.matter.getMobilizedBody(w.box);
    box_q_ = box.getFirstQIndex(s);
    box_u_ = box.getFirstUIndex(s);
    counted_u += 6;
  }
  if (counted_u != nu_) throw std::invalid_argument("ServoDynamics: bodies besides the robot and the box");
  const std::size_t n = tree_.links().size();
  // Each dof's parent dof: the base's six a chain, a joint's the dof it is carried by
  // (servo order is the tree's order: a joint after the joint it hangs on).
  dof_parent_.assign(6 + n - 1, -1);
  for (int k = 1; k < 6; ++k) dof_parent_[static_cast<std::size_t>(k)] = k - 1;
  for (std::size_t i = 1; i < n; ++i) {
    const RobotTree::Link& l = tree_.links()[i];
    const int parent = l.parent == 0 ? 5 : 6 + tree_.links()[static_cast<std::size_t>(l.parent)].joint;
    if (parent >= 6 + l.joint) throw std::invalid_argument("ServoDynamics: the servo order is not the tree's");
    dof_parent_[static_cast<std::size_t>(6 + l.joint)] = parent;
  }
  M_.setZero(static_cast<Eigen::Index>(6 + n - 1), static_cast<Eigen::Index>(6 + n - 1));
  rhs_.setZero(static_cast<Eigen::Index>(6 + n - 1));
  pose_.resize(n);
  V_.resize(n);
  A_.resize(n);
  S_.resize(n);
  F_.resize(n);
  G_.resize(n);
  Ic_.resize(n);
}

bool ServoDynamics::derivative(double t, const double* y, double* ydot) const {
  for (int i = 0; i < nq_ + nu_; ++i)
    if (!std::isfinite(y[i])) return false;
  const std::vector<RobotTree::Link>& links = tree_.links();
  const std::size_t n = links.size();
  const double* q = y;
  const double* u = y + nq_;
  double* qdot = ydot;
  double* udot = ydot + nq_;
  const Eigen::Vector3d g(0, 0, -kStandardGravity_mps2);
  // Kinematics outward: poses, spatial velocities, and the accelerations with every
  // generalized acceleration zero (the base's origin velocity turning with it, each
  // joint's axis carried by its body).
  Eigen::Vector3d w0, v0;
  free_body(q + q_of_[0], u + u_of_[0], pose_[0].R, pose_[0].p, w0, v0);
  const Eigen::Vector3d p0 = pose_[0].p;
  V_[0] = six(w0, v0 + p0.cross(w0));
  A_[0] = six(Eigen::Vector3d::Zero(), v0.cross(w0));
  for (std::size_t i = 1; i < n; ++i) {
    const RobotTree::Link& l = links[i];
    const std::size_t P = static_cast<std::size_t>(l.parent);
    RobotTree::pin(l, pose_[P].R, pose_[P].p, q[q_of_[i]], pose_[i]);
    S_[i] = six(pose_[i].axis, pose_[i].joint.cross(pose_[i].axis));
    const Vec6 Su = S_[i] * u[u_of_[i]];
    V_[i] = V_[P] + Su;
    A_[i] = A_[P] + cross_motion(V_[i], Su);
  }
  // Each body's inertia, the wrench its bias motion takes less its weight, and its weight.
  for (std::size_t i = 0; i < n; ++i) {
    const RobotTree::Link& l = links[i];
    const Eigen::Vector3d c = pose_[i].p + pose_[i].R * l.com_B;
    const Mat6 I = inertia_about_origin(l.mass_kg, c, pose_[i].R * l.I_com_B * pose_[i].R.transpose());
    Ic_[i] = I;
    G_[i] = wrench(c, l.mass_kg * g);
    F_[i] = I * A_[i] + cross_force(V_[i], I * V_[i]) - G_[i];
  }
  // The box, and the contacts (as ContactForce applies them).
  BoxMotion box;
  SpatialBalance box_eq;
  if (box_.present) box_.start(q + box_q_, u + box_u_, box, box_eq);
  tree_contacts(
      w_, tree_, pose_, box_, box, box_eq,
      [&](int li, const Eigen::Vector3d& s) {  // from the spatial velocity about the origin
        const Vec6& V = V_[static_cast<std::size_t>(li)];
        return Eigen::Vector3d(V.tail<3>() + V.head<3>().cross(pose_[static_cast<std::size_t>(li)].p + s));
      },
      [&](int li, const Eigen::Vector3d& p, const Eigen::Vector3d& f) { F_[static_cast<std::size_t>(li)] -= wrench(p, f); });
  // Inward: the subtrees' composite inertias, bias wrenches and weights.
  for (std::size_t i = n; i-- > 1;) {
    const std::size_t P = static_cast<std::size_t>(links[i].parent);
    Ic_[P] += Ic_[i];
    F_[P] += F_[i];
    G_[P] += G_[i];
  }
  // The mass matrix over (base w, base origin v, joints in servo order) and the
  // generalized forces less the bias: the servos' torques on the joints, none on the base.
  const int N = 6 + static_cast<int>(n) - 1;
  Eigen::MatrixXd& M = M_;  // entries of joints on different branches are never read
  Eigen::VectorXd& rhs = rhs_;
  Eigen::Matrix<double, 6, 6> S0;  // the base's u as spatial motions about the origin
  S0 << Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero(), skew(p0), Eigen::Matrix3d::Identity();
  M.topLeftCorner<6, 6>() = S0.transpose() * Ic_[0] * S0;
  rhs.head<6>() = -S0.transpose() * F_[0];
  const JointServo::Basis reference = w_.servo->basis(t);
  for (std::size_t i = 1; i < n; ++i) {
    const int j = links[i].joint, c = 6 + j;
    const Vec6 Fi = Ic_[i] * S_[i];
    M(c, c) = S_[i].dot(Fi);
    for (int k = links[i].parent; k > 0; k = links[static_cast<std::size_t>(k)].parent) {
      const int ck = 6 + links[static_cast<std::size_t>(k)].joint;
      M(ck, c) = M(c, ck) = S_[static_cast<std::size_t>(k)].dot(Fi);
    }
    const Vec6 base_col = S0.transpose() * Fi;
    M.block<6, 1>(0, c) = base_col;
    M.block<1, 6>(c, 0) = base_col.transpose();
    // The servo (JointServo::calcForce): PD on the reference, the weight's generalized
    // force cancelled, clamped at the effort limit.
    const double qj = q[q_of_[i]], uj = u[u_of_[i]];
    double q_r, u_r, a_r;
    w_.servo->reference(reference, static_cast<std::size_t>(j), q_r, u_r, a_r);
    const double tau = w_.servo->torque(static_cast<std::size_t>(j), q_r, qj, u_r, uj, S_[i].dot(G_[i]));
    rhs(c) = tau - S_[i].dot(F_[i]);
  }
  // M = L^T L on the tree's sparsity (Featherstone, Rigid Body Dynamics Algorithms, 6.5:
  // fill-in only towards a dof's ancestors), then L^T L nu_dot = rhs.
  Eigen::VectorXd& x = rhs;
  for (int k = N - 1; k >= 0; --k) {
    if (!(M(k, k) > 0.0)) return false;  // not positive definite (or NaN)
    M(k, k) = std::sqrt(M(k, k));
    for (int i = dof_parent_[static_cast<std::size_t>(k)]; i >= 0; i = dof_parent_[static_cast<std::size_t>(i)]) M(k, i) /= M(k, k);
    for (int i = dof_parent_[static_cast<std::size_t>(k)]; i >= 0; i = dof_parent_[static_cast<std::size_t>(i)])
      for (int j = i; j >= 0; j = dof_parent_[static_cast<std::size_t>(j)]) M(i, j) -= M(k, i) * M(k, j);
  }
  for (int i = N - 1; i >= 0; --i) {
    x(i) /= M(i, i);
    for (int j = dof_parent_[static_cast<std::size_t>(i)]; j >= 0; j = dof_parent_[static_cast<std::size_t>(j)]) x(j) -= M(i, j) * x(i);
  }
  for (int i = 0; i < N; ++i) {
    for (int j = dof_parent_[static_cast<std::size_t>(i)]; j >= 0; j = dof_parent_[static_cast<std::size_t>(j)]) x(i) -= M(i, j) * x(j);
    x(i) /= M(i, i);
  }
  const Eigen::VectorXd& nu_dot = x;
  // The rates in Simbody's layout.
  free_body_rate(q + q_of_[0], u + u_of_[0], nu_dot.segment<3>(0), nu_dot.segment<3>(3), qdot + q_of_[0], udot + u_of_[0]);
  for (std::size_t i = 1; i < n; ++i) {
    qdot[q_of_[i]] = u[u_of_[i]];
    udot[u_of_[i]] = nu_dot(6 + links[i].joint);
  }
  if (box_.present) {
    Eigen::Vector3d dw, a;
    box_eq.solve(dw, a);
    free_body_rate(q + box_q_, u + box_u_, dw, a, qdot + box_q_, udot + box_u_);
  }
  return true;
}

}  // namespace pivotal::sim
