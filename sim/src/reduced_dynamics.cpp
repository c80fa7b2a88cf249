#include "reduced_dynamics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <stdexcept>

#include "pivotal/models/constants.h"
#include "free_body.h"
#include "point_contact.h"
#include "simtk_eigen.h"

namespace pivotal::sim {

using namespace SimTK;

namespace {
Eigen::Matrix3d central_inertia(const MassProperties& mp) { return eig(mp.calcCentralInertia().toMat33()); }

}  // namespace

ReducedDynamics::ReducedDynamics(const World& w) : w_(w), tree_(w) {
  if (!w.servo->prescribed()) throw std::invalid_argument("the reduced equations are the high-gain plant's: prescribed joints");
  const State& s0 = w.system.getDefaultState();
  for (MobilizedBodyIndex b : {w.base, w.box})
    if (b.isValid() && (w.matter.getMobilizedBody(b).getNumQ(s0) != 7 || w.matter.getMobilizedBody(b).getNumU(s0) != 6))
      throw std::invalid_argument("the reduced equations need quaternion free bodies (7 q, 6 u)");
  for (const FloorPoint& p : w.contact->floor_points())
    if (tree_.link_of(p.body) < 0 && !(w.box.isValid() && p.body == w.box))
      throw std::invalid_argument("the reduced equations: a floor contact on neither the robot nor the box");
  for (const BoxPoint& p : w.contact->box_points())
    if (tree_.link_of(p.body) < 0) throw std::invalid_argument("the reduced equations: a hand contact not on the robot");
  if (w.box.isValid()) {
    has_box_ = true;
    const MassProperties& mp = w.matter.getMobilizedBody(w.box).getDefaultMassProperties();
    box_mass_kg_ = mp.getMass();
    box_com_O_ = eig(mp.getMassCenter());
    box_I_com_O_ = central_inertia(mp);
    box_size_m_ = eig(w.contact->box_size());
  }
  pose_.resize(tree_.links().size());
  m_.resize(tree_.links().size());
}

std::vector<int> ReducedDynamics::quaternions() const {
  if (has_box_) return {0, kFreeBodyStates};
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
  if (has_box_) {
    free_body(yb, yb + 7, box.R_GO, box.p_GO, box.w_G, box.v_G);
    box.size_m = box_size_m_;
    const Eigen::Vector3d r = box.R_GO * box_com_O_;
    const Eigen::Matrix3d I = box.R_GO * box_I_com_O_ * box.R_GO.transpose();
    box_eq.body(box_mass_kg_, r, I, box.w_G, box.w_G.cross(box.w_G.cross(r)), Eigen::Vector3d::Zero());
  }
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
  // Contacts, as ContactForce applies them.
  const std::vector<ContactMaterial>& materials = w_.contact->materials();
  for (const FloorPoint& fp : w_.contact->floor_points()) {
    const int li = tree_.link_of(fp.body);
    const Eigen::Vector3d station = eig(fp.station_B);
    const ContactMaterial& mat = materials[static_cast<std::size_t>(fp.material)];
    const Eigen::Vector3d anchor = eig(fp.anchor_G);
    if (li < 0) {  // the box's corner
      const Eigen::Vector3d s = box.R_GO * station;
      const PointContact pc = floor_point_contact(box.p_GO + s, box.v_G + box.w_G.cross(s), fp.radius, fp.anchored, anchor, mat);
      if (pc.in_contact) box_eq.force(pc.point_G - box.p_GO, pc.force_G);
    } else {
      const Motion& B = m_[static_cast<std::size_t>(li)];
      const RobotTree::Pose& BP = pose_[static_cast<std::size_t>(li)];
      const Eigen::Vector3d s = BP.R * station;
      const PointContact pc = floor_point_contact(BP.p + s, B.v + B.w.cross(s), fp.radius, fp.anchored, anchor, mat);
      if (pc.in_contact) robot.force(pc.point_G - base.p, pc.force_G);
    }
  }
  if (has_box_)
    for (const BoxPoint& bp : w_.contact->box_points()) {
      const std::size_t li = static_cast<std::size_t>(tree_.link_of(bp.body));
      const Motion& B = m_[li];
      const RobotTree::Pose& BP = pose_[li];
      const Eigen::Vector3d s = BP.R * eig(bp.station_B);
      const PointContact pc = box_point_contact(BP.p + s, B.v + B.w.cross(s), bp.radius, box, bp.anchored, eig(bp.anchor_O),
                                                materials[static_cast<std::size_t>(bp.material)]);
      if (!pc.in_contact) continue;
      robot.force(pc.point_G - base.p, pc.force_G);
      box_eq.force(pc.point_G - box.p_GO, -pc.force_G);
    }
  Eigen::Vector3d dw, a;
  robot.solve(dw, a);
  free_body_rate(y, y + 7, dw, a, ydot, ydot + 7);
  if (has_box_) {
    box_eq.solve(dw, a);
    free_body_rate(yb, yb + 7, dw, a, ydot + kFreeBodyStates, ydot + kFreeBodyStates + 7);
  }
}

}  // namespace pivotal::sim
