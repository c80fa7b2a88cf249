#include "reduced_dynamics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <stdexcept>

#include "pivotal/models/constants.h"
#include "point_contact.h"

namespace pivotal::sim {

using namespace SimTK;

namespace {
Eigen::Vector3d eig(const Vec3& v) { return {v[0], v[1], v[2]}; }
Eigen::Matrix3d central_inertia(const MassProperties& mp) {
  const Mat33 I = mp.calcCentralInertia().toMat33();
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = I[i][j];
  return out;
}

// A free body's pose and velocity from its 13 states (Simbody's Free mobilizer with
// identity frames: quaternion w x y z, origin, angular velocity, origin velocity; ground).
void free_body(const double* y, Eigen::Matrix3d& R, Eigen::Vector3d& p, Eigen::Vector3d& w, Eigen::Vector3d& v) {
  R = Eigen::Quaterniond(y[0], y[1], y[2], y[3]).normalized().toRotationMatrix();
  p = Eigen::Vector3d(y[4], y[5], y[6]);
  w = Eigen::Vector3d(y[7], y[8], y[9]);
  v = Eigen::Vector3d(y[10], y[11], y[12]);
}

// qdot of that body: the quaternion's rate for a ground-frame angular velocity,
// (1/2) (0, w) * q, and the origin's velocity; udot = (dw, a).
void free_body_rate(const double* y, const Eigen::Vector3d& dw, const Eigen::Vector3d& a, double* yd) {
  const double q0 = y[0];
  const Eigen::Vector3d qv(y[1], y[2], y[3]), w(y[7], y[8], y[9]);
  yd[0] = -0.5 * w.dot(qv);
  const Eigen::Vector3d dqv = 0.5 * (q0 * w + w.cross(qv));
  for (int k = 0; k < 3; ++k) {
    yd[1 + k] = dqv[k];
    yd[4 + k] = y[10 + k];
    yd[7 + k] = dw[k];
    yd[10 + k] = a[k];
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
}  // namespace

ReducedDynamics::ReducedDynamics(const World& w) : w_(w), tree_(w) {
  if (!w.servo->prescribed()) throw std::invalid_argument("the reduced equations are the high-gain plant's: prescribed joints");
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
  free_body(y, base.R, base.p, m_[0].w, m_[0].v);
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
    free_body(yb, box.R_GO, box.p_GO, box.w_G, box.v_G);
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
  free_body_rate(y, dw, a, ydot);
  if (has_box_) {
    box_eq.solve(dw, a);
    free_body_rate(yb, dw, a, ydot + kFreeBodyStates);
  }
}

}  // namespace pivotal::sim
