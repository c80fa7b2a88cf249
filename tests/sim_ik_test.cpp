// The IK's Jacobians (sim/src/ik.h TreeJacobians, on the robot's tree in Eigen) against
// what they did not compute, in a bent, tilted pose: the CoM's against the mass-weighted
// station Jacobians of every body (Simbody's calcStationJacobian) and central differences
// of the CoM that Simbody computes; the palms' and soles' frames against Simbody's
// calcFrameJacobian.
#include <gtest/gtest.h>

#include <cmath>

#include "ik.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/scenario.h"

namespace pivotal::sim {
namespace {

using namespace SimTK;

// The two formulas differ only by rounding (sums in another order) on entries of order 1.
constexpr double kFormulaTolerance = 1e-12;
// Central differences with a 1e-6 step: truncation ~ h^2 |d3 c| ~ 1e-12, rounding
// ~ eps |c| / h ~ 1e-10.
constexpr double kFiniteDifferenceStep = 1e-6;
constexpr double kFiniteDifferenceTolerance = 1e-8;

TEST(IkComJacobian, AgreesWithStationJacobiansAndFiniteDifferences) {
  const RobotModel& robot = builtin_robot();
  const Scenario sc = paper_scenario();
  WorldOptions wo;
  World w(robot, sc, wo);
  State s = w.system.getDefaultState();
  // A pose off every symmetry: each joint at a different angle within its limits, the
  // base turned and tilted.
  std::vector<double> q(w.joint_link.size());
  for (std::size_t j = 0; j < q.size(); ++j) {
    const RobotLink& l = robot.links[static_cast<std::size_t>(w.joint_link[j])];
    q[j] = l.lower_rad + (l.upper_rad - l.lower_rad) * (0.3 + 0.4 * std::fmod(0.618 * static_cast<double>(j + 1), 1.0));
  }
  w.set_robot(s, Transform(Rotation(BodyRotationSequence, 0.1, XAxis, -0.2, YAxis, 0.4, ZAxis), Vec3(0.1, -0.05, 0.6)), q);
  w.system.realize(s, Stage::Position);
  const SimbodyMatterSubsystem& m = w.matter;
  std::vector<int> cols;
  for (int u = 0; u < s.getNU(); ++u) cols.push_back(u);
  // The box's mobilities are columns too: the robot's CoM does not depend on them.
  Vec3 com;
  const Eigen::MatrixXd J = robot_com_xy_jacobian(w, s, cols, com);
  ASSERT_EQ(J.cols(), s.getNU());
  const Vec3 c_ref = w.robot_com(s);
  EXPECT_LT((com - c_ref).norm(), kFormulaTolerance);

  // (1) The mass-weighted station Jacobians.
  Array_<MobilizedBodyIndex> bodies;
  Array_<Vec3> stations;
  std::vector<double> masses;
  double M = 0;
  for (MobilizedBodyIndex b(1); b < m.getNumBodies(); ++b) {
    if (b == w.box) continue;
    const MassProperties& mp = m.getMobilizedBody(b).getBodyMassProperties(s);
    bodies.push_back(b);
    stations.push_back(mp.getMassCenter());
    masses.push_back(mp.getMass());
    M += mp.getMass();
  }
  Matrix JS;
  m.calcStationJacobian(s, bodies, stations, JS);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < s.getNU(); ++c) {
      double v = 0;
      for (std::size_t k = 0; k < bodies.size(); ++k) v += masses[k] / M * JS(static_cast<int>(3 * k) + r, c);
      EXPECT_NEAR(J(r, c), v, kFormulaTolerance) << "row " << r << ", mobility " << c;
    }

  // (2) Central differences of the CoM along each mobility (q advanced by N u).
  for (int c = 0; c < s.getNU(); ++c) {
    Vec3 plus, minus;
    for (const double sign : {1.0, -1.0}) {
      Vector u(s.getNU(), 0.0), qdot;
      u[c] = sign * kFiniteDifferenceStep;
      m.multiplyByN(s, false, u, qdot);  // on the realised state; a copy is not realised
      State d = s;
      d.updQ() += qdot;
      w.system.realize(d, Stage::Position);
      (sign > 0 ? plus : minus) = w.robot_com(d);
    }
    for (int r = 0; r < 2; ++r)
      EXPECT_NEAR(J(r, c), (plus[r] - minus[r]) / (2 * kFiniteDifferenceStep), kFiniteDifferenceTolerance)
          << "row " << r << ", mobility " << c;
  }
}

TEST(IkFrameJacobian, AgreesWithSimbodysFrameJacobians) {
  const RobotModel& robot = builtin_robot();
  const Scenario sc = paper_scenario();
  World w(robot, sc, WorldOptions{});
  State s = w.system.getDefaultState();
  std::vector<double> q(w.joint_link.size());
  for (std::size_t j = 0; j < q.size(); ++j) {
    const RobotLink& l = robot.links[static_cast<std::size_t>(w.joint_link[j])];
    q[j] = l.lower_rad + (l.upper_rad - l.lower_rad) * (0.3 + 0.4 * std::fmod(0.618 * static_cast<double>(j + 1), 1.0));
  }
  const Transform X_base(Rotation(BodyRotationSequence, 0.1, XAxis, -0.2, YAxis, 0.4, ZAxis), Vec3(0.1, -0.05, 0.6));
  w.set_robot(s, X_base, q);
  w.system.realize(s, Stage::Position);
  const RobotTree tree(w);
  TreeJacobians tj(tree);
  Eigen::Matrix3d R0;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) R0(i, k) = X_base.R()[i][k];
  tj.at(R0, Eigen::Vector3d(0.1, -0.05, 0.6), q);
  const int u0 = w.matter.getMobilizedBody(w.base).getFirstUIndex(s);
  for (int link : {robot.r_hand, robot.l_hand, robot.l_sole, robot.r_sole}) {
    const MobilizedBodyIndex b = w.link_body[static_cast<std::size_t>(link)];
    const Vec3 station = w.X_BL[static_cast<std::size_t>(link)].p();
    Matrix JF;
    w.matter.calcFrameJacobian(s, b, station, JF);
    const Vec3 p = w.matter.getMobilizedBody(b).getBodyTransform(s) * station;
    const Eigen::MatrixXd J = tj.frame(tree.link_of(b), Eigen::Vector3d(p[0], p[1], p[2]));
    for (int r = 0; r < 6; ++r) {
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(J(r, k), JF(r, u0 + k), kFormulaTolerance) << "link " << link << " row " << r;
      for (std::size_t j = 0; j < w.servo->joints().size(); ++j) {
        const int u = w.matter.getMobilizedBody(w.servo->joints()[j].body).getFirstUIndex(s);
        EXPECT_NEAR(J(r, 6 + static_cast<int>(j)), JF(r, u), kFormulaTolerance) << "link " << link << " row " << r << " joint " << j;
      }
    }
  }
}

}  // namespace
}  // namespace pivotal::sim
