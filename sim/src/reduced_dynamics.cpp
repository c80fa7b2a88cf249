#include "reduced_dynamics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <stdexcept>

#include "free_body.h"

namespace pivotal::sim {

using namespace SimTK;

ReducedDynamics::ReducedDynamics(const World& w) : w_(w), tree_(w), box_(w, tree_, "the reduced equations") {
  if (!w.servo->prescribed()) throw std::invalid_argument("the reduced equations are the high-gain plant's: prescribed joints");
  const State& s0 = w.system.getDefaultState();
  for (MobilizedBodyIndex b : {w.base, w.box})
    if (b.isValid() && (w.matter.getMobilizedBody(b).getNumQ(s0) != 7 || w.matter.getMobilizedBody(b).getNumU(s0) != 6))
      throw std::invalid_argument("the reduced equations need quaternion free bodies (7 q, 6 u)");
  pose_.resize(tree_.links().size());
  m_.resize(tree_.links().size());
}

std::vector<int> ReducedDynamics::quaternions() const {
  if (box_.present) return {0, kFreeBodyStates};
  return {0};
}

void ReducedDynamics::read(const State& s, std::vector<double>& y) const {
  y.resize(static_cast<std::size_t>(size()));
  int k = 0;
  for (MobilizedBodyIndex b : {w_.base, w_.box}) {
    if (!b.isValid()) continue;
    const MobilizedBody& mb = w_.matter.getMobilizedBody(b);
    const Vector q = mb.getQAsVector(s), u = mb.getUAsVector(s);
    for (int i = 0; i < 7; ++i) y[static_cast<std::size_t>(k++)] = q[i];
    for (int i = 0; i < 6; ++i) y[static_cast<std::size_t>(k++)] = u[i];
  }
}

void ReducedDynamics::write(double t, const std::vector<double>& y, State& s) const {
  s.setTime(t);
  int k = 0;
  for (MobilizedBodyIndex b : {w_.base, w_.box}) {
    if (!b.isValid()) continue;
    const MobilizedBody& mb = w_.matter.getMobilizedBody(b);
    Vector q(7), u(6);
    for (int i = 0; i < 7; ++i) q[i] = y[static_cast<std::size_t>(k++)];
    for (int i = 0; i < 6; ++i) u[i] = y[static_cast<std::size_t>(k++)];
    mb.setQFromVector(s, q);
    mb.setUFromVector(s, u);
  }
  w_.system.realize(s, Stage::Time);
  w_.system.prescribeQ(s);
  w_.system.realize(s, Stage::Position);
  w_.system.prescribeU(s);
}

void ReducedDynamics::derivative(double t, const double* y, double* ydot) const {
  // The robot's kinematics: the base from y, each joint at its reference; the bias
  // accelerations with the base's acceleration zero.
  const std::vector<RobotTree::Link>& links = tree_.links();
  RobotTree::Pose& base = pose_[0];
  free_body(y, y + 7, base.R, base.p, m_[0].w, m_[0].v);
  m_[0].dw.setZero();
  m_[0].a.setZero();
  const JointServo::Basis reference = w_.servo->basis(t);
  for (std::size_t i = 1; i < links.size(); ++i) {
    const RobotTree::Link& l = links[i];
    const std::size_t pi = static_cast<std::size_t>(l.parent);
    const RobotTree::Pose& PP = pose_[pi];
    const Motion& P = m_[pi];
    RobotTree::Pose& BP = pose_[i];
    Motion& B = m_[i];
    double q, u, qdd;
    w_.servo->reference(reference, static_cast<std::size_t>(l.joint), q, u, qdd);
    RobotTree::pin(l, PP.R, PP.p, q, BP);
    const Eigen::Vector3d r_PF = BP.joint - PP.p, r = BP.p - BP.joint, wu = BP.axis * u;
    B.w = P.w + wu;
    B.v = P.v + P.w.cross(r_PF) + B.w.cross(r);
    B.dw = P.dw + BP.axis * qdd + P.w.cross(wu);
    B.a = P.a + P.dw.cross(r_PF) + P.w.cross(P.w.cross(r_PF)) + B.dw.cross(r) + B.w.cross(B.w.cross(r));
  }
  // The box's motion, and its balance about its origin (its acceleration is all unknown).
  BoxMotion box;
  SpatialBalance box_eq;
  const double* yb = y + kFreeBodyStates;
  if (box_.present) box_.start(yb, yb + 7, box, box_eq);
  // The robot's balance about its base's origin.
  SpatialBalance robot;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const RobotTree::Link& l = links[i];
    const Motion& B = m_[i];
    const RobotTree::Pose& BP = pose_[i];
    const Eigen::Vector3d s = BP.R * l.com_B, r = BP.p + s - base.p;
    const Eigen::Matrix3d I = BP.R * l.I_com_B * BP.R.transpose();
    robot.body(l.mass_kg, r, I, B.w, B.a + B.dw.cross(s) + B.w.cross(B.w.cross(s)), B.dw);
  }
  tree_contacts(
      w_, tree_, pose_, box_, box, box_eq,
      [&](int li, const Eigen::Vector3d& s) {
        const Motion& B = m_[static_cast<std::size_t>(li)];
        return Eigen::Vector3d(B.v + B.w.cross(s));
      },
      [&](int, const Eigen::Vector3d& p, const Eigen::Vector3d& f) { robot.force(p - base.p, f); });
  Eigen::Vector3d dw, a;
  robot.solve(dw, a);
  free_body_rate(y, y + 7, dw, a, ydot, ydot + 7);
  if (box_.present) {
    box_eq.solve(dw, a);
    free_body_rate(yb, yb + 7, dw, a, ydot + kFreeBodyStates, ydot + kFreeBodyStates + 7);
  }
}

}  // namespace pivotal::sim
