#include "ik.h"

#include <Eigen/Dense>
#include <algorithm>

namespace pivotal::sim {

using namespace SimTK;

WholeBodyIk::WholeBodyIk(const World& world, const State& model_state, std::vector<double> nominal)
    : world_(world), state_(model_state), nominal_(std::move(nominal)) {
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
// Small-angle rotation taking R_cur to R_des, ground frame.
Vec3 rotation_error(const Rotation& R_cur, const Rotation& R_des) {
  Vec3 e(0);
  for (int k = 0; k < 3; ++k) e += cross(R_cur.col(k).asVec3(), R_des.col(k).asVec3());
  return 0.5 * e;
}
}  // namespace

Eigen::MatrixXd robot_com_xy_jacobian(const World& world, const State& state, const std::vector<int>& cols, Vec3& com,
                                      bool with_jacobian) {
  // J_c = sum_k (m_k / M) J_k, J_k the station Jacobian of body k's mass centre, by two
  // products with the system Jacobian's transpose, one per row: row r is ~J applied to the
  // forces (m_k / M) e_r at the mass centres (as spatial forces at the body origins). The
  // station Jacobians of every body would take 3 products per body (96 here).
  const SimbodyMatterSubsystem& m = world.matter;
  const int nb = m.getNumBodies();
  com = Vec3(0);
  double M = 0;
  Vector_<Vec3> lever(nb, Vec3(0));  // body origin -> mass centre, ground
  Vector mass(nb, 0.0);
  for (MobilizedBodyIndex b(1); b < nb; ++b) {
    if (b == world.box) continue;
    const MobilizedBody& mb = m.getMobilizedBody(b);
    const MassProperties& mp = mb.getBodyMassProperties(state);
    const Vec3 p = mb.findStationLocationInGround(state, mp.getMassCenter());
    lever[b] = p - mb.getBodyOriginLocation(state);
    mass[b] = mp.getMass();
    com += mp.getMass() * p;
    M += mp.getMass();
  }
  com /= M;
  const int n = static_cast<int>(cols.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, n);
  if (!with_jacobian) return J;
  Vector_<SpatialVec> F(nb, SpatialVec(Vec3(0), Vec3(0)));
  Vector f;
  for (int r = 0; r < 2; ++r) {
    for (MobilizedBodyIndex b(1); b < nb; ++b) {
      Vec3 e(0);
      e[r] = mass[b] / M;
      F[b] = SpatialVec(lever[b] % e, e);
    }
    m.multiplyBySystemJacobianTranspose(state, F, f);
    for (int c = 0; c < n; ++c) J(r, c) = f[cols[static_cast<std::size_t>(c)]];
  }
  return J;
}

double WholeBodyIk::solve(const IkTargets& t, int iterations, const IkWeights& w) {
  const SimbodyMatterSubsystem& m = world_.matter;
  const RobotModel& robot = world_.robot;
  const int nu = state_.getNU();
  // The robot's mobilities: the base's 6 and the joints'; the box's (if any) are left alone.
  const MobilizedBody& base_mb = m.getMobilizedBody(world_.base);
  std::vector<int> cols;
  for (int k = 0; k < 6; ++k) cols.push_back(base_mb.getFirstUIndex(state_) + k);
  for (int link : world_.joint_link)
    cols.push_back(m.getMobilizedBody(world_.link_body[static_cast<std::size_t>(link)]).getFirstUIndex(state_));
  const int n = static_cast<int>(cols.size());
  double& lambda = lambda_;
  if (lambda < w.damping) lambda = w.damping;
  std::vector<Eigen::VectorXd> err;
  std::vector<Eigen::MatrixXd> jac;
  std::vector<double> weight;
  // The tasks' errors and Jacobians at the current state; returns the weighted cost
  // (the posture pull included). Without with_jacobians, the errors alone (the Jacobians
  // left zero): what the acceptance test of a last iteration's step needs — the frame
  // Jacobians are most of the IK's time.
  const auto linearise = [&](bool with_jacobians) -> double {
    world_.system.realize(state_, Stage::Position);
    err.clear();
    jac.clear();
    weight.clear();
    const auto frame_rows = [&](int link) {
      if (!with_jacobians) return Eigen::MatrixXd(Eigen::MatrixXd::Zero(6, n));
      Matrix JF;
      const Transform X_BL = world_.X_BL[static_cast<std::size_t>(link)];
      m.calcFrameJacobian(state_, world_.link_body[static_cast<std::size_t>(link)], X_BL.p(), JF);
      Eigen::MatrixXd J(6, n);
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < n; ++c) J(r, c) = JF(r, cols[static_cast<std::size_t>(c)]);
      return J;
    };
    const auto add = [&](const Eigen::VectorXd& e, const Eigen::MatrixXd& J, double wt) {
      err.push_back(e);
      jac.push_back(J);
      weight.push_back(wt);
    };
    for (const auto& [link, X_des] : {std::pair{robot.l_sole, t.X_G_lsole}, std::pair{robot.r_sole, t.X_G_rsole}}) {
      const Transform X = world_.link_in_ground(state_, link);
      const Vec3 er = rotation_error(X.R(), X_des.R()), ep = X_des.p() - X.p();
      Eigen::VectorXd e(6);
      e << er[0], er[1], er[2], ep[0], ep[1], ep[2];
      add(e, frame_rows(link), w.soles);
    }
    if (t.hands) {
      for (const auto& [link, p, nrm] : {std::tuple{robot.r_hand, t.p_rhand, t.n_rhand}, std::tuple{robot.l_hand, t.p_lhand, t.n_lhand}}) {
        const Transform X = world_.link_in_ground(state_, link);
        const Eigen::MatrixXd J = frame_rows(link);
        const Vec3 ep = p - X.p();
        add(Eigen::Vector3d(ep[0], ep[1], ep[2]), J.bottomRows(3), w.hand_position);
        const Vec3 en = cross(X.R().z().asVec3(), nrm.asVec3());  // palm z onto the pushing direction
        add(Eigen::Vector3d(en[0], en[1], en[2]), J.topRows(3), w.palm_normal);
      }
    }
    {  // the robot's CoM on the floor
      Vec3 com;
      const Eigen::MatrixXd J = robot_com_xy_jacobian(world_, state_, cols, com, with_jacobians);
      add(Eigen::Vector2d(t.com_xy[0] - com[0], t.com_xy[1] - com[1]), J, w.com);
    }
    {  // the waist upright (roll and pitch; its yaw free)
      const Transform X = base_mb.getBodyTransform(state_);
      const Vec3 e = cross(X.R().z().asVec3(), Vec3(0, 0, 1));
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, n);
      for (int k = 0; k < 3; ++k) J(k, k) = 1.0;  // the Free mobilizer's first three u are its angular velocity in ground
      add(Eigen::Vector3d(e[0], e[1], e[2]), J, w.waist_upright);
    }
    double cost = 0.0;
    for (std::size_t k = 0; k < err.size(); ++k) cost += weight[k] * err[k].squaredNorm();
    const std::vector<double> qj = world_.joint_angles(state_);
    for (std::size_t j = 0; j < qj.size(); ++j) cost += w.posture * (nominal_[j] - qj[j]) * (nominal_[j] - qj[j]);
    return cost;
  };
  double cost = linearise(true);
  for (int it = 0; it < iterations; ++it) {
    const bool another = it + 1 < iterations;  // the next iteration needs the Jacobians
    // Weighted damped least squares, with a pull of the joints towards their nominal angles.
    Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n) * lambda;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (std::size_t k = 0; k < err.size(); ++k) {
      H += weight[k] * jac[k].transpose() * jac[k];
      g += weight[k] * jac[k].transpose() * err[k];
    }
    const std::vector<double> q = world_.joint_angles(state_);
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
    const Vector q_before = state_.getQ();
    Vector u(nu, 0.0);
    for (int c = 0; c < n; ++c) u[cols[static_cast<std::size_t>(c)]] = du(c);
    Vector qdot;
    m.multiplyByN(state_, false, u, qdot);
    state_.updQ() += qdot;
    // Renormalise the base quaternion, keep the joints within their limits.
    world_.system.realize(state_, Stage::Time);
    world_.system.prescribeQ(state_);
    world_.system.realize(state_, Stage::Position);
    world_.system.projectQ(state_, 1e-10);
    for (std::size_t j = 0; j < world_.joint_link.size(); ++j) {
      const RobotLink& l = robot.links[static_cast<std::size_t>(world_.joint_link[j])];
      const MobilizedBody& mb = m.getMobilizedBody(world_.link_body[static_cast<std::size_t>(world_.joint_link[j])]);
      mb.setOneQ(state_, 0, std::clamp(mb.getOneQ(state_, 0), l.lower_rad, l.upper_rad));
    }
    // Levenberg-Marquardt acceptance: keep the step only if the cost fell.
    const double new_cost = linearise(another);
    if (new_cost < cost) {
      cost = new_cost;
      lambda = std::max(w.damping, lambda * 0.3);
    } else {
      state_.updQ() = q_before;
      cost = linearise(another);
      lambda = std::min(lambda * 10.0, 1e6);
    }
  }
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
