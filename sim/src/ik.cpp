#include "ik.h"

#include <Eigen/Dense>
#include <algorithm>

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
Eigen::Matrix3d eig(const Rotation& R) { return pivotal::sim::eig(R.asMat33()); }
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

double WholeBodyIk::solve(const IkTargets& t, int iterations, const IkWeights& w) {
  const RobotModel& robot = world_.robot;
  const MobilizedBody& base_mb = world_.matter.getMobilizedBody(world_.base);
  // The state the IK iterates on: the base's quaternion and origin, the joint angles.
  const Vector qb0 = base_mb.getQAsVector(state_);
  double qb[7];
  for (int k = 0; k < 7; ++k) qb[k] = qb0[k];
  std::vector<double> q = world_.joint_angles(state_);
  TreeJacobians tj(tree_);
  const int n = tj.n;
  double& lambda = lambda_;
  if (lambda < w.damping) lambda = w.damping;
  // A link's frame on its tree link: the link's frame on its body (World::X_BL).
  const auto link_frame = [&](int link, Eigen::Matrix3d& R, Eigen::Vector3d& p) {
    const std::size_t l = static_cast<std::size_t>(link);
    const RobotTree::Pose& P = tj.pose[static_cast<std::size_t>(tree_.link_of(world_.link_body[l]))];
    const Transform& X = world_.X_BL[l];
    R = P.R * eig(X.R());
    p = P.p + P.R * eig(X.p());
  };
  std::vector<Eigen::VectorXd> err;
  std::vector<Eigen::MatrixXd> jac;
  std::vector<double> weight;
  // The tasks' errors and Jacobians at the current state; returns the weighted cost
  // (the posture pull included). Without with_jacobians, the errors alone (the Jacobians
  // left zero): what the acceptance test of a last iteration's step needs.
  const auto linearise = [&](bool with_jacobians) -> double {
    Eigen::Matrix3d R0;
    Eigen::Vector3d p0;
    base_pose(qb, R0, p0);
    tj.at(R0, p0, q);
    err.clear();
    jac.clear();
    weight.clear();
    const auto frame_rows = [&](int link, const Eigen::Vector3d& p) {
      if (!with_jacobians) return Eigen::MatrixXd(Eigen::MatrixXd::Zero(6, n));
      return tj.frame(tree_.link_of(world_.link_body[static_cast<std::size_t>(link)]), p);
    };
    const auto add = [&](const Eigen::VectorXd& e, const Eigen::MatrixXd& J, double wt) {
      err.push_back(e);
      jac.push_back(J);
      weight.push_back(wt);
    };
    for (const auto& [link, X_des] : {std::pair{robot.l_sole, t.X_G_lsole}, std::pair{robot.r_sole, t.X_G_rsole}}) {
      Eigen::Matrix3d R;
      Eigen::Vector3d p;
      link_frame(link, R, p);
      Eigen::VectorXd e(6);
      e << rotation_error(R, eig(X_des.R())), eig(X_des.p()) - p;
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
    for (std::size_t k = 0; k < err.size(); ++k) cost += weight[k] * err[k].squaredNorm();
    for (std::size_t j = 0; j < q.size(); ++j) cost += w.posture * (nominal_[j] - q[j]) * (nominal_[j] - q[j]);
    return cost;
  };
  double cost = linearise(true);
  for (int it = 0; it < iterations; ++it) {
    const bool another = it + 1 < iterations;  // the next iteration needs the Jacobians
    // Weighted damped least squares, with a pull of the joints towards their nominal angles.
    Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n) * lambda;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (std::size_t k = 0; k < err.size(); ++k) {
      H.noalias() += weight[k] * jac[k].transpose() * jac[k];
      g.noalias() += weight[k] * jac[k].transpose() * err[k];
    }
    for (std::size_t j = 0; j < q.size(); ++j) {
      H(6 + static_cast<int>(j), 6 + static_cast<int>(j)) += w.posture;
      g(6 + static_cast<int>(j)) += w.posture * (nominal_[j] - q[j]);
    }
    // Active set on the joint limits: a joint at a limit whose step points further out is
    // frozen for this solve, so that the other joints take up the motion.
    std::vector<bool> frozen(q.size(), false);
    Eigen::VectorXd du;
    for (int pass = 0; pass < 4; ++pass) {
      Eigen::MatrixXd Hp = H;
      Eigen::VectorXd gp = g;
      for (std::size_t j = 0; j < q.size(); ++j)
        if (frozen[j]) {
          const int c = 6 + static_cast<int>(j);
          Hp.row(c).setZero();
          Hp.col(c).setZero();
          Hp(c, c) = 1.0;
          gp(c) = 0.0;
        }
      du = Hp.ldlt().solve(gp);
      bool changed = false;
      for (std::size_t j = 0; j < q.size(); ++j) {
        const RobotLink& l = robot.links[static_cast<std::size_t>(world_.joint_link[j])];
        constexpr double kAtLimit_rad = 1e-6;
        const double d = du(6 + static_cast<int>(j));
        if (!frozen[j] && ((q[j] <= l.lower_rad + kAtLimit_rad && d < 0) || (q[j] >= l.upper_rad - kAtLimit_rad && d > 0))) {
          frozen[j] = true;
          changed = true;
        }
      }
      if (!changed) break;
    }
    // A Gauss-Newton step on a large error overshoots (the tasks are far from linear over
    // tens of centimetres): at most 0.1 rad or 0.1 m per mobility per iteration.
    constexpr double kMaxStep = 0.1;
    const double largest = du.cwiseAbs().maxCoeff();
    if (largest > kMaxStep) du *= kMaxStep / largest;
    double qb_before[7];
    std::copy(qb, qb + 7, qb_before);
    const std::vector<double> q_before = q;
    // The step: the base's quaternion by its rate for the angular step (1/2 (0, w) q, as
    // Simbody's N), then renormalised; its origin and the joints by theirs, the joints
    // kept within their limits.
    {
      const Eigen::Vector3d dw = du.head<3>(), qv(qb[1], qb[2], qb[3]);
      const double dq0 = -0.5 * dw.dot(qv);
      const Eigen::Vector3d dqv = 0.5 * (qb[0] * dw + dw.cross(qv));
      qb[0] += dq0;
      for (int k = 0; k < 3; ++k) qb[1 + k] += dqv[k], qb[4 + k] += du(3 + k);
      const double norm = std::sqrt(qb[0] * qb[0] + qb[1] * qb[1] + qb[2] * qb[2] + qb[3] * qb[3]);
      for (int k = 0; k < 4; ++k) qb[k] /= norm;
    }
    for (std::size_t j = 0; j < q.size(); ++j) {
      const RobotLink& l = robot.links[static_cast<std::size_t>(world_.joint_link[j])];
      q[j] = std::clamp(q[j] + du(6 + static_cast<int>(j)), l.lower_rad, l.upper_rad);
    }
    // Levenberg-Marquardt acceptance: keep the step only if the cost fell.
    const double new_cost = linearise(another);
    if (new_cost < cost) {
      cost = new_cost;
      lambda = std::max(w.damping, lambda * 0.3);
    } else {
      std::copy(qb_before, qb_before + 7, qb);
      q = q_before;
      cost = linearise(another);
      lambda = std::min(lambda * 10.0, 1e6);
    }
  }
  // The solution into the kinematic state (base(), joint_angles(), the CoM read it).
  Vector qv(7);
  for (int k = 0; k < 7; ++k) qv[k] = qb[k];
  base_mb.setQFromVector(state_, qv);
  for (std::size_t j = 0; j < q.size(); ++j)
    world_.matter.getMobilizedBody(world_.link_body[static_cast<std::size_t>(world_.joint_link[j])]).setOneQ(state_, 0, q[j]);
  world_.system.realize(state_, Stage::Position);
  return std::sqrt(cost);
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
  return ik_.solve(tg, iterations);
}

}  // namespace pivotal::sim
