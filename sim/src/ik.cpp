#include "ik.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "simtk_eigen.h"

namespace pivotal::sim {

using namespace SimTK;

WholeBodyIk::WholeBodyIk(const World& world, const State& model_state, std::vector<double> nominal)
    : world_(world), tree_(world), state_(model_state), nominal_(std::move(nominal)) {
  // The IK moves the joints itself: on the high-gain plant, not after their references.
  world_.release_prescribed(state_);
  world_.system.realize(state_, Stage::Instance);
  state_.updU() = 0;
}

Transform WholeBodyIk::base() const { return world_.matter.getMobilizedBody(world_.base).getBodyTransform(state_); }

void WholeBodyIk::set(const Transform& X_GBase, const std::vector<double>& q) {
  world_.set_robot(state_, X_GBase, q);
  world_.system.realize(state_, Stage::Position);
}

namespace {
Eigen::Matrix3d eig_rot(const Rotation& R) { return pivotal::sim::eig(R.asMat33()); }
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
// Small-angle rotation taking R_cur to R_des, ground frame.
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& R_cur, const Eigen::Matrix3d& R_des) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) e += R_cur.col(k).cross(R_des.col(k));
  return 0.5 * e;
}
// The base's pose from its Free mobilizer's q (quaternion w x y z, origin).
void base_pose(const double* q, Eigen::Matrix3d& R, Eigen::Vector3d& p) {
  R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  p = Eigen::Vector3d(q[4], q[5], q[6]);
}
}  // namespace

Eigen::MatrixXd TreeJacobians::frame(int li, const Eigen::Vector3d& p_G) const {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, n);
  // The base: w turns the point about the base's origin, v carries it.
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(3, 0) = -skew(p_G - pose[0].p);
  J.block<3, 3>(3, 3).setIdentity();
  for (int k = li; k > 0; k = tree.links()[static_cast<std::size_t>(k)].parent) {
    const RobotTree::Pose& P = pose[static_cast<std::size_t>(k)];
    const int c = 6 + tree.links()[static_cast<std::size_t>(k)].joint;
    J.block<3, 1>(0, c) = P.axis;
    J.block<3, 1>(3, c) = P.axis.cross(p_G - P.joint);
  }
  return J;
}

Eigen::Vector3d TreeJacobians::com(Eigen::MatrixXd* J_xy) const {
  const auto& links = tree.links();
  // Each link's subtree: its mass and first moment (sum m c), children after parents.
  std::vector<double> m(links.size());
  std::vector<Eigen::Vector3d> S(links.size());
  for (std::size_t k = 0; k < links.size(); ++k) {
    m[k] = links[k].mass_kg;
    S[k] = links[k].mass_kg * (pose[k].p + pose[k].R * links[k].com_B);
  }
  for (std::size_t k = links.size(); k-- > 1;) {
    m[static_cast<std::size_t>(links[k].parent)] += m[k];
    S[static_cast<std::size_t>(links[k].parent)] += S[k];
  }
  const double M = m[0];
  const Eigen::Vector3d c = S[0] / M;
  if (J_xy != nullptr) {
    // The CoM moves with the base's rigid motion, and with a joint as the subtree beyond
    // it turns about its axis: axis x (S_sub - m_sub p_joint) / M.
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, n);
    J.block<3, 3>(0, 0) = -skew(c - pose[0].p);
    J.block<3, 3>(0, 3).setIdentity();
    for (std::size_t k = 1; k < links.size(); ++k)
      J.col(6 + links[k].joint) = pose[k].axis.cross(S[k] - m[k] * pose[k].joint) / M;
    *J_xy = J.topRows(2);
  }
  return c;
}

Eigen::MatrixXd robot_com_xy_jacobian(const World& world, const State& state, const std::vector<int>& cols, Vec3& com,
                                      bool with_jacobian) {
  const RobotTree tree(world);
  TreeJacobians tj(tree);
  const Vector qb = world.matter.getMobilizedBody(world.base).getQAsVector(state);
  Eigen::Matrix3d R0;
  Eigen::Vector3d p0;
  base_pose(&qb[0], R0, p0);
  tj.at(R0, p0, world.joint_angles(state));
  Eigen::MatrixXd J_tree;
  const Eigen::Vector3d c = tj.com(with_jacobian ? &J_tree : nullptr);
  com = Vec3(c.x(), c.y(), c.z());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, static_cast<Eigen::Index>(cols.size()));
  if (!with_jacobian) return J;
  // Simbody's u index of each tree column: the base's six, then each joint's.
  const int u0 = world.matter.getMobilizedBody(world.base).getFirstUIndex(state);
  std::vector<int> u_of(static_cast<std::size_t>(tj.n));
  for (int k = 0; k < 6; ++k) u_of[static_cast<std::size_t>(k)] = u0 + k;
  for (std::size_t j = 0; j < world.servo->joints().size(); ++j)
    u_of[6 + j] = world.matter.getMobilizedBody(world.servo->joints()[j].body).getFirstUIndex(state);
  for (std::size_t c2 = 0; c2 < cols.size(); ++c2)
    for (int k = 0; k < tj.n; ++k)
      if (u_of[static_cast<std::size_t>(k)] == cols[c2]) J.col(static_cast<Eigen::Index>(c2)) = J_tree.col(k);
  return J;
}

namespace {
// One point of the IK's iteration: the base's Free-mobilizer q (quaternion w x y z,
// origin) and the joint angles.
struct IkPoint {
  std::array<double, 7> qb{};
  std::vector<double> q;
};
}  // namespace

struct WholeBodyIk::Linearisation {
  std::vector<Eigen::VectorXd> err;
  std::vector<Eigen::MatrixXd> jac;
  std::vector<double> weight;
  double cost = 0.0;
};

namespace {

// The tasks' errors and Jacobians at a point; the weighted cost (the posture pull
// included). Without with_jacobians, the errors alone (the Jacobians left zero).
template <class Lin>
void linearise_at(const World& world, const RobotTree& tree, const std::vector<double>& nominal, const IkPoint& x,
                  const IkTargets& t, const IkWeights& w, bool with_jacobians, Lin& out) {
  const RobotModel& robot = world.robot;
  TreeJacobians tj(tree);
  const int n = tj.n;
  Eigen::Matrix3d R0;
  Eigen::Vector3d p0;
  base_pose(x.qb.data(), R0, p0);
  tj.at(R0, p0, x.q);
  out.err.clear();
  out.jac.clear();
  out.weight.clear();
  // A link's frame on its tree link: the link's frame on its body (World::X_BL).
  const auto link_frame = [&](int link, Eigen::Matrix3d& R, Eigen::Vector3d& p) {
    const std::size_t l = static_cast<std::size_t>(link);
    const RobotTree::Pose& P = tj.pose[static_cast<std::size_t>(tree.link_of(world.link_body[l]))];
    const Transform& X = world.X_BL[l];
    R = P.R * eig_rot(X.R());
    p = P.p + P.R * eig(X.p());
  };
  const auto frame_rows = [&](int link, const Eigen::Vector3d& p) {
    if (!with_jacobians) return Eigen::MatrixXd(Eigen::MatrixXd::Zero(6, n));
    return tj.frame(tree.link_of(world.link_body[static_cast<std::size_t>(link)]), p);
  };
  const auto add = [&](const Eigen::VectorXd& e, const Eigen::MatrixXd& J, double wt) {
    out.err.push_back(e);
    out.jac.push_back(J);
    out.weight.push_back(wt);
  };
  for (const auto& [link, X_des] : {std::pair{robot.l_sole, t.X_G_lsole}, std::pair{robot.r_sole, t.X_G_rsole}}) {
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    link_frame(link, R, p);
    Eigen::VectorXd e(6);
    e << rotation_error(R, eig_rot(X_des.R())), eig(X_des.p()) - p;
    add(e, frame_rows(link, p), w.soles);
  }
  if (t.hands) {
    for (const auto& [link, p_des, nrm] : {std::tuple{robot.r_hand, t.p_rhand, t.n_rhand}, std::tuple{robot.l_hand, t.p_lhand, t.n_lhand}}) {
      Eigen::Matrix3d R;
      Eigen::Vector3d p;
      link_frame(link, R, p);
      const Eigen::MatrixXd J = frame_rows(link, p);
      add(eig(p_des) - p, J.bottomRows(3), w.hand_position);
      add(R.col(2).cross(eig(nrm.asVec3())), J.topRows(3), w.palm_normal);  // palm z onto the pushing direction
    }
  }
  {  // the robot's CoM on the floor
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, n);
    const Eigen::Vector3d com = tj.com(with_jacobians ? &J : nullptr);
    add(Eigen::Vector2d(t.com_xy[0] - com.x(), t.com_xy[1] - com.y()), J, w.com);
  }
  {  // the waist upright (roll and pitch; its yaw free)
    const Eigen::Vector3d e = R0.col(2).cross(Eigen::Vector3d::UnitZ());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, n);
    for (int k = 0; k < 3; ++k) J(k, k) = 1.0;  // the Free mobilizer's first three u are its angular velocity in ground
    add(e, J, w.waist_upright);
  }
  double cost = 0.0;
  for (std::size_t k = 0; k < out.err.size(); ++k) cost += out.weight[k] * out.err[k].squaredNorm();
  for (std::size_t j = 0; j < x.q.size(); ++j) cost += w.posture * (nominal[j] - x.q[j]) * (nominal[j] - x.q[j]);
  out.cost = cost;
}

// The Gauss-Newton system of a linearisation: H = sum w J^T J + posture + lambda I, and
// g = sum w J^T e + posture (nominal - q), g being minus half the cost's gradient.
template <class Lin>
void gauss_newton(const Lin& lin, const std::vector<double>& nominal, const std::vector<double>& q, const IkWeights& w,
                  double lambda, int n, Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  H = Eigen::MatrixXd::Identity(n, n) * lambda;
  g = Eigen::VectorXd::Zero(n);
  for (std::size_t k = 0; k < lin.err.size(); ++k) {
    H.noalias() += lin.weight[k] * lin.jac[k].transpose() * lin.jac[k];
    g.noalias() += lin.weight[k] * lin.jac[k].transpose() * lin.err[k];
  }
  for (std::size_t j = 0; j < q.size(); ++j) {
    H(6 + static_cast<int>(j), 6 + static_cast<int>(j)) += w.posture;
    g(6 + static_cast<int>(j)) += w.posture * (nominal[j] - q[j]);
  }
}

// A step du over the mobilities: the base's quaternion by its rate for the angular step
// (1/2 (0, w) q, as Simbody's N), then renormalised; its origin and the joints by theirs,
// the joints kept within their limits (clamp off: a finite difference's probe).
void advance(const World& world, IkPoint& x, const Eigen::VectorXd& du, bool clamp = true) {
  const Eigen::Vector3d dw = du.head<3>(), qv(x.qb[1], x.qb[2], x.qb[3]);
  const double dq0 = -0.5 * dw.dot(qv);
  const Eigen::Vector3d dqv = 0.5 * (x.qb[0] * dw + dw.cross(qv));
  x.qb[0] += dq0;
  for (int k = 0; k < 3; ++k) x.qb[1 + static_cast<std::size_t>(k)] += dqv[k], x.qb[4 + static_cast<std::size_t>(k)] += du(3 + k);
  const double norm = std::sqrt(x.qb[0] * x.qb[0] + x.qb[1] * x.qb[1] + x.qb[2] * x.qb[2] + x.qb[3] * x.qb[3]);
  for (int k = 0; k < 4; ++k) x.qb[static_cast<std::size_t>(k)] /= norm;
  for (std::size_t j = 0; j < x.q.size(); ++j) {
    const RobotLink& l = world.robot.links[static_cast<std::size_t>(world.joint_link[j])];
    x.q[j] += du(6 + static_cast<int>(j));
    if (clamp) x.q[j] = std::clamp(x.q[j], l.lower_rad, l.upper_rad);
  }
}

// The step H du = g with the joints `frozen` names held still (their rows and columns out
// of the system).
Eigen::VectorXd step_holding(Eigen::MatrixXd H, Eigen::VectorXd g, const std::vector<bool>& frozen) {
  for (std::size_t j = 0; j < frozen.size(); ++j)
    if (frozen[j]) {
      const int c = 6 + static_cast<int>(j);
      H.row(c).setZero();
      H.col(c).setZero();
      H(c, c) = 1.0;
      g(c) = 0.0;
    }
  return H.ldlt().solve(g);
}

// The point the IK stands at in a kinematic state: the base's Free q and the joint angles.
IkPoint point_in(const World& world, const State& state) {
  IkPoint x;
  const Vector qb0 = world.matter.getMobilizedBody(world.base).getQAsVector(state);
  for (int k = 0; k < 7; ++k) x.qb[static_cast<std::size_t>(k)] = qb0[k];
  x.q = world.joint_angles(state);
  return x;
}

// The Gauss-Newton step H du = g with the joint limits as an active set: a joint at a limit
// whose step points further out is frozen (its row and column out of the system), so that
// the other joints take up the motion; `frozen` says which.
Eigen::VectorXd limited_step(const World& world, const std::vector<double>& q, const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                             std::vector<bool>& frozen) {
  frozen.assign(q.size(), false);
  Eigen::VectorXd du;
  for (int pass = 0; pass < 4; ++pass) {
    du = step_holding(H, g, frozen);
    bool changed = false;
    for (std::size_t j = 0; j < q.size(); ++j) {
      const RobotLink& l = world.robot.links[static_cast<std::size_t>(world.joint_link[j])];
      constexpr double kAtLimit_rad = 1e-6;
      const double d = du(6 + static_cast<int>(j));
      if (!frozen[j] && ((q[j] <= l.lower_rad + kAtLimit_rad && d < 0) || (q[j] >= l.upper_rad - kAtLimit_rad && d > 0))) {
        frozen[j] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return du;
}

}  // namespace

double WholeBodyIk::solve(const IkTargets& t, int iterations, const IkWeights& w) {
  const MobilizedBody& base_mb = world_.matter.getMobilizedBody(world_.base);
  // The state the IK iterates on: the base's quaternion and origin, the joint angles.
  IkPoint x = point_in(world_, state_);
  const int n = 6 + static_cast<int>(x.q.size());
  double& lambda = lambda_;
  if (lambda < w.damping) lambda = w.damping;
  Linearisation lin;
  linearise_at(world_, tree_, nominal_, x, t, w, true, lin);
  double cost = lin.cost;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  for (int it = 0; it < iterations; ++it) {
    const bool another = it + 1 < iterations;  // the next iteration needs the Jacobians
    // Weighted damped least squares, with a pull of the joints towards their nominal angles.
    gauss_newton(lin, nominal_, x.q, w, lambda, n, H, g);
    // Active set on the joint limits: a joint at a limit whose step points further out is
    // frozen for this solve, so that the other joints take up the motion.
    std::vector<bool> frozen;
    Eigen::VectorXd du = limited_step(world_, x.q, H, g, frozen);
    // A Gauss-Newton step on a large error overshoots (the tasks are far from linear over
    // tens of centimetres): at most 0.1 rad or 0.1 m per mobility per iteration.
    du *= w.step_fraction;
    constexpr double kMaxStep = 0.1;
    const double largest = du.cwiseAbs().maxCoeff();
    if (largest > kMaxStep) du *= kMaxStep / largest;
    const IkPoint before = x;
    advance(world_, x, du);
    // Levenberg-Marquardt acceptance: keep the step only if the cost fell.
    Linearisation next;
    linearise_at(world_, tree_, nominal_, x, t, w, another, next);
    if (next.cost < cost) {
      cost = next.cost;
      lin = std::move(next);
      lambda = std::max(w.damping, lambda * 0.3);
    } else {
      x = before;  // lin is still the point's
      lambda = std::min(lambda * 10.0, 1e6);
    }
  }
  // The solution into the kinematic state (base(), joint_angles(), the CoM read it).
  Vector qv(7);
  for (int k = 0; k < 7; ++k) qv[k] = x.qb[static_cast<std::size_t>(k)];
  base_mb.setQFromVector(state_, qv);
  for (std::size_t j = 0; j < x.q.size(); ++j)
    world_.matter.getMobilizedBody(world_.link_body[static_cast<std::size_t>(world_.joint_link[j])]).setOneQ(state_, 0, x.q[j]);
  world_.system.realize(state_, Stage::Position);
  return std::sqrt(cost);
}

IkIterationMap WholeBodyIk::iteration_map(const IkTargets& t, const IkWeights& w) const {
  const IkPoint x = point_in(world_, state_);
  const int n = 6 + static_cast<int>(x.q.size());
  const double lambda = std::max(lambda_, w.damping);
  Linearisation lin;
  linearise_at(world_, tree_, nominal_, x, t, w, true, lin);
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  gauss_newton(lin, nominal_, x.q, w, lambda, n, H, g);
  // The active set where the IK stands (a joint held at its limit is not a mobility of the
  // step), kept for the probes.
  std::vector<bool> frozen;
  limited_step(world_, x.q, H, g, frozen);
  const auto step_at = [&](const IkPoint& at) {
    Linearisation l;
    linearise_at(world_, tree_, nominal_, at, t, w, true, l);
    Eigen::MatrixXd Hs;
    Eigen::VectorXd gs;
    gauss_newton(l, nominal_, at.q, w, lambda, n, Hs, gs);
    return step_holding(std::move(Hs), std::move(gs), frozen);
  };
  // The step map x -> x + f du(x) differentiated by central differences along each free
  // mobility (the joints unclamped: the map's derivative, not the limits'): its Jacobian is
  // I + f d(du)/dx, the Gauss-Newton matrix's own change included.
  constexpr double kProbe = 1e-6;  // rad or m: the step's curvature over it is ~1e-12 relative
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (i < 6 || !frozen[static_cast<std::size_t>(i - 6)]) free.push_back(i);
  const auto m_free = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(m_free, m_free);
  for (Eigen::Index c = 0; c < m_free; ++c) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e(free[static_cast<std::size_t>(c)]) = kProbe;
    IkPoint xp = x, xm = x;
    advance(world_, xp, e, false);
    advance(world_, xm, -e, false);
    const Eigen::VectorXd d = (step_at(xp) - step_at(xm)) / (2.0 * kProbe);
    for (Eigen::Index r = 0; r < m_free; ++r) A(r, c) += w.step_fraction * d(free[static_cast<std::size_t>(r)]);
  }
  IkIterationMap m;
  const Eigen::VectorXcd ev = A.eigenvalues();
  m.spectral_radius = 0.0;
  m.most_negative = 1.0;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    m.spectral_radius = std::max(m.spectral_radius, std::abs(ev(k)));
    if (std::abs(ev(k).imag()) < 1e-9) m.most_negative = std::min(m.most_negative, ev(k).real());
  }
  m.cost = lin.cost;
  m.com_residual_m = lin.err[lin.err.size() - 2].norm();
  return m;
}

Transform to_simtk(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  const Mat33 M(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return Transform(Rotation(M, true), Vec3(X.translation().x(), X.translation().y(), X.translation().z()));
}

Eigen::Isometry3d to_eigen(const Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = X.R()[i][j];
    out.translation()(i) = X.p()[i];
  }
  return out;
}

Eigen::Vector3d SimbodyKinematics::com_W() const {
  const Vec3 c = ik_.world().robot_com(ik_.state());
  return {c[0], c[1], c[2]};
}

double SimbodyKinematics::mass_kg() const { return ik_.world().robot_mass_kg(ik_.state()); }

double SimbodyKinematics::solve(const control::IkTargets& t, int iterations) {
  const auto v3 = [](const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); };
  IkTargets tg;
  tg.X_G_lsole = to_simtk(t.X_WLS);
  tg.X_G_rsole = to_simtk(t.X_WRS);
  tg.p_rhand = v3(t.p_WRH);
  tg.p_lhand = v3(t.p_WLH);
  tg.n_rhand = UnitVec3(v3(t.n_RH_W), true);  // unit already (the controller's)
  tg.n_lhand = UnitVec3(v3(t.n_LH_W), true);
  tg.com_xy = Vec2(t.p_WCom_xy.x(), t.p_WCom_xy.y());
  tg.hands = t.hands;
  const double residual = ik_.solve(tg, iterations, weights_);
  if (diagnostics_.map_every_solves > 0 && diagnostics_.out != nullptr && ++solves_ % diagnostics_.map_every_solves == 0) {
    const IkIterationMap m = ik_.iteration_map(tg, weights_);
    diagnostics_.out->push_back({diagnostics_.t_s != nullptr ? *diagnostics_.t_s : 0.0, m.spectral_radius, m.most_negative, m.com_residual_m});
  }
  return residual;
}

}  // namespace pivotal::sim
