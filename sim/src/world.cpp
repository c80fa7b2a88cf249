#include "world.h"

#include "pivotal/models/constants.h"
#include "simtk_eigen.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pivotal::sim {

using namespace SimTK;

namespace {
// The high-gain plant's joint: q(t), its rate and its second derivative are the servo's
// reference (a Pin's q is its angle, qdot = u), so the joint follows it exactly and the
// torque it takes is a motion multiplier (SimbodyMatterSubsystem::findMotionForces). The
// reference is a function of time alone, as Simbody requires of a prescribed position;
// JointServo::command changes it at a control tick continuously in q, u and udot (when
// the controller commands every tick: sim/README.md "Plants").
class ReferenceMotion : public Motion::Custom::Implementation {
 public:
  ReferenceMotion(const JointServo& servo, std::size_t joint) : servo_(servo), j_(joint) {}
  Implementation* clone() const override { return new ReferenceMotion(*this); }
  Motion::Level getLevel(const State&) const override { return Motion::Position; }
  void calcPrescribedPosition(const State& s, int, Real* q) const override { q[0] = at(s)[0]; }
  void calcPrescribedPositionDot(const State& s, int, Real* qdot) const override { qdot[0] = at(s)[1]; }
  void calcPrescribedPositionDotDot(const State& s, int, Real* qdotdot) const override { qdotdot[0] = at(s)[2]; }

 private:
  // Simbody asks for q, qdot and qdotdot in three stages of one realization: the quintic
  // is evaluated once per time and command.
  const Vec3& at(const State& s) const {
    if (s.getTime() != t_ || servo_.commands() != commands_) {
      t_ = s.getTime();
      commands_ = servo_.commands();
      servo_.reference(j_, t_, r_[0], r_[1], r_[2]);
    }
    return r_;
  }
  const JointServo& servo_;
  std::size_t j_;
  mutable double t_ = std::numeric_limits<double>::quiet_NaN();
  mutable long commands_ = -1;
  mutable Vec3 r_{0};
};
}  // namespace

Transform transform(const Eigen::Isometry3d& X) { return Transform(rotation(X.linear()), simtk(X.translation())); }

JointServo::Basis JointServo::basis(double t) const {
  Basis b;
  if (period_ <= 0.0) return b;  // held
  // Quintic Hermite from (q0, u0, a0) at t_from to (q_ref, u1, a1) one period later: the
  // reference, its speed and its acceleration continuous, so the servo torques are
  // continuous with a continuous derivative (a BDF integrator keeps its order across
  // control ticks). Past the period, on at (u1, a1) for another period (an integrator may
  // step past the next tick and interpolate back), then held.
  const double T = period_;
  if (t - t_from_ >= T) {
    b.kind = Basis::Past;
    b.dt = std::min(t - t_from_ - T, T);
    b.on = t - t_from_ < 2 * T;
    return b;
  }
  b.kind = Basis::Quintic;
  const double s1 = std::clamp((t - t_from_) / T, 0.0, 1.0), s2 = s1 * s1, s3 = s2 * s1, s4 = s3 * s1, s5 = s4 * s1;
  const double h[6] = {1 - 10 * s3 + 15 * s4 - 6 * s5,           s1 - 6 * s3 + 8 * s4 - 3 * s5,
                       0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, 0.5 * s3 - s4 + 0.5 * s5,
                       -4 * s3 + 7 * s4 - 3 * s5,                 10 * s3 - 15 * s4 + 6 * s5};
  const double d[6] = {-30 * s2 + 60 * s3 - 30 * s4,        1 - 18 * s2 + 32 * s3 - 15 * s4,
                       s1 - 4.5 * s2 + 6 * s3 - 2.5 * s4,   1.5 * s2 - 4 * s3 + 2.5 * s4,
                       -12 * s2 + 28 * s3 - 15 * s4,        30 * s2 - 60 * s3 + 30 * s4};
  const double dd[6] = {-60 * s1 + 180 * s2 - 120 * s3, -36 * s1 + 96 * s2 - 60 * s3,
                        1 - 9 * s1 + 18 * s2 - 10 * s3, 3 * s1 - 12 * s2 + 10 * s3,
                        -24 * s1 + 84 * s2 - 60 * s3,   60 * s1 - 180 * s2 + 120 * s3};
  for (int k = 0; k < 6; ++k) {
    b.h[k] = h[k];
    b.d[k] = d[k];
    b.dd[k] = dd[k];
  }
  return b;
}

void JointServo::reference(const Basis& b, std::size_t j, double& q, double& u, double& a) const {
  if (b.kind == Basis::Held) {
    q = q_ref_[j];
    u = a = 0.0;
    return;
  }
  if (b.kind == Basis::Past) {
    q = q_ref_[j] + b.dt * u_ref_[j] + 0.5 * b.dt * b.dt * a_ref_[j];
    u = b.on ? u_ref_[j] + b.dt * a_ref_[j] : 0.0;
    a = b.on ? a_ref_[j] : 0.0;
    return;
  }
  const double T = period_;
  const double c[6] = {q_from_[j], T * u_from_[j], T * T * a_from_[j], T * T * a_ref_[j], T * u_ref_[j], q_ref_[j]};
  q = u = a = 0.0;
  for (int k = 0; k < 6; ++k) {
    q += b.h[k] * c[k];
    u += b.d[k] * c[k];
    a += b.dd[k] * c[k];
  }
  u /= T;
  a /= T * T;
}

void JointServo::command(double t, const std::vector<double>& q, double period) {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    reference(j, t, q_from_[j], u_from_[j], a_from_[j]);
    // It arrives at the velocity of the last command step and at the change of that
    // velocity over the step (one period of latency).
    const double u1 = (q[j] - q_ref_[j]) / period;
    a_ref_[j] = period_ > 0.0 ? (u1 - u_ref_[j]) / period : 0.0;
    u_ref_[j] = u1;
  }
  q_ref_ = q;
  t_from_ = t;
  period_ = period;
  ++commands_;
}

void JointServo::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobility_forces) const {
  if (prescribed_) return;  // the high-gain plant: the joints' Motions hold them
  // Gravity feedforward: the generalized forces of the robot's own weight, J^T F_gravity.
  Vector_<SpatialVec> weight(matter_.getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  for (MobilizedBodyIndex b : robot_bodies_) {
    const MobilizedBody& mb = matter_.getMobilizedBody(b);
    const double m = mb.getBodyMass(s);
    const Vec3 f(0, 0, -m * g_);
    weight[b] = SpatialVec(mb.getBodyRotation(s) * mb.getBodyMassCenterStation(s) % f, f);
  }
  Vector gravity;
  matter_.multiplyBySystemJacobianTranspose(s, weight, gravity);
  const double t = s.getTime();
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const MobilizedBody& mb = matter_.getMobilizedBody(joints_[j].body);
    const double q = mb.getOneQ(s, 0), u = mb.getOneU(s, 0);
    double q_r, u_r, a_r;
    reference(j, t, q_r, u_r, a_r);
    mb.applyOneMobilityForce(s, 0, torque(j, q_r, q, u_r, u, gravity[mb.getFirstUIndex(s)]), mobility_forces);
  }
}

World::World(const RobotModel& r, const Scenario& sc, const WorldOptions& o)
    : matter(system), forces(system), robot(r) {
  Force::Gravity(forces, matter, -ZAxis, kStandardGravity_mps2);
  contact = new ContactForce(matter, {o.sole_floor, o.box_floor, o.hand_box});
  if (o.with_robot) build_robot(o);
  if (o.with_box) build_box(sc);
  Force::Custom(forces, contact);
  system.realizeTopology();
}

void World::build_robot(const WorldOptions& o) {
  const std::size_t n = robot.links.size();
  link_body.assign(n, MobilizedBodyIndex());
  X_BL.assign(n, Transform());
  std::vector<JointServo::Joint> servo_joints;
  // Each mobilized body's mass properties: its own link plus the fixed links folded onto it.
  std::vector<int> body_of_link(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const RobotLink& l = robot.links[i];
    if (l.type == RobotLink::Joint::Fixed) {
      const std::size_t p = static_cast<std::size_t>(l.parent);
      link_body[i] = link_body[p];
      X_BL[i] = X_BL[p] * transform(l.X_PJ);
      continue;
    }
    // Mass of this body: the link and every fixed descendant folded onto it.
    double mass = 0.0;
    Vec3 first(0);
    Inertia I_origin(0);
    std::vector<std::pair<std::size_t, Transform>> members = {{i, Transform()}};
    for (std::size_t k = 0; k < members.size(); ++k)
      for (std::size_t c = 0; c < n; ++c)
        if (robot.links[c].parent == static_cast<int>(members[k].first) && robot.links[c].type == RobotLink::Joint::Fixed)
          members.emplace_back(c, members[k].second * transform(robot.links[c].X_PJ));
    for (const auto& [li, X] : members) {
      const RobotLink& m = robot.links[li];
      if (m.mass_kg <= 0.0) continue;
      const Vec3 com = X * simtk(m.com_L);
      const Mat33 Ic = X.R() * Mat33(m.inertia_com_L(0, 0), m.inertia_com_L(0, 1), m.inertia_com_L(0, 2),
                                    m.inertia_com_L(1, 0), m.inertia_com_L(1, 1), m.inertia_com_L(1, 2),
                                    m.inertia_com_L(2, 0), m.inertia_com_L(2, 1), m.inertia_com_L(2, 2)) * ~X.R();
      I_origin += Inertia(Ic).shiftFromMassCenter(com, m.mass_kg);
      first += m.mass_kg * com;
      mass += m.mass_kg;
    }
    const Vec3 com = mass > 0.0 ? first / mass : Vec3(0);
    // A massless moving link would make the mass matrix singular: give it a token mass.
    constexpr double kTokenMass_kg = 1e-4;
    const MassProperties mp = mass > 0.0 ? MassProperties(mass, com, I_origin)
                                         : MassProperties(kTokenMass_kg, Vec3(0), Inertia(1e-8));
    const Body::Rigid body(mp);
    if (l.type == RobotLink::Joint::Root) {
      MobilizedBody::Free root(matter.Ground(), Transform(), body, Transform());
      link_body[i] = root.getMobilizedBodyIndex();
      base = link_body[i];
    } else {
      // A Pin turns about its frame's z: rotate z onto the joint axis on both sides.
      const Rotation R_JA(UnitVec3(simtk(l.axis_J)), ZAxis);
      const std::size_t p = static_cast<std::size_t>(l.parent);
      const MobilizedBody& parent = matter.getMobilizedBody(link_body[p]);
      const Transform X_PF = X_BL[p] * transform(l.X_PJ) * Transform(R_JA);
      MobilizedBody::Pin pin(const_cast<MobilizedBody&>(parent), X_PF, body, Transform(R_JA));
      link_body[i] = pin.getMobilizedBodyIndex();
      joint_link.push_back(static_cast<int>(i));
      servo_joints.push_back({link_body[i], o.profile.gains(l.joint), l.effort_Nm});
    }
    X_BL[i] = Transform();
  }
  std::vector<MobilizedBodyIndex> robot_bodies;
  for (const auto& b : link_body)
    if (std::find(robot_bodies.begin(), robot_bodies.end(), b) == robot_bodies.end()) robot_bodies.push_back(b);
  servo = new JointServo(matter, servo_joints, robot_bodies, kStandardGravity_mps2);
  Force::Custom(forces, servo);
  if (o.prescribed_joints) {
    servo->set_prescribed(true);
    for (std::size_t j = 0; j < servo_joints.size(); ++j)
      motions.push_back(Motion::Custom(matter.updMobilizedBody(servo_joints[j].body), new ReferenceMotion(*servo, j)));
  }
  // Sole pads at the corners of each sole rectangle, their spheres touching its plane.
  const double r = o.sole_sphere_radius_m, hl = robot.sole_size_m.x() / 2 - r, hw = robot.sole_size_m.y() / 2 - r;
  for (const auto& [link, group] : {std::pair{robot.l_sole, kLeftSole}, std::pair{robot.r_sole, kRightSole}})
    for (int ix = -1; ix <= 1; ix += 2)
      for (int iy = -1; iy <= 1; iy += 2) {
        FloorPoint p;
        p.body = link_body[static_cast<std::size_t>(link)];
        p.station_B = X_BL[static_cast<std::size_t>(link)] * Vec3(ix * hl, iy * hw, r);
        p.radius = r;
        p.material = 0;
        p.group = group;
        contact->add_floor_point(p);
      }
  // Palm pads: 4 spheres on a square in the palm's plane, centres r behind it.
  const double h = o.palm_pad_half_m, pr = o.palm_sphere_radius_m;
  for (const auto& [link, group] : {std::pair{robot.r_hand, kRightHand}, std::pair{robot.l_hand, kLeftHand}})
    for (int ix = -1; ix <= 1; ix += 2)
      for (int iy = -1; iy <= 1; iy += 2) {
        BoxPoint p;
        p.body = link_body[static_cast<std::size_t>(link)];
        p.station_B = X_BL[static_cast<std::size_t>(link)] * Vec3(ix * h, iy * h, -pr);
        p.radius = pr;
        p.material = 2;
        p.group = group;
        contact->add_box_point(p);
      }
}

void World::build_box(const Scenario& sc) {
  const Body::Rigid body(box_mass_properties(sc.object));
  MobilizedBody::Free b(matter.Ground(), Transform(), body, Transform());
  box = b.getMobilizedBodyIndex();
  if (!(sc.object.corner_radius_m > 0.0) || !(sc.object.corner_radius_m < 0.5 * sc.object.size_m.minCoeff()))
    throw std::invalid_argument("the simulated box's corners need a radius above 0 and below half its least side");
  add_box_corners(*contact, box, sc.object, 1, kBoxFloor);
  contact->set_box(box, simtk(sc.object.size_m));
}

Vec3 World::robot_com(const State& s) const {
  Vec3 com(0);
  double M = 0.0;
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    if (box.isValid() && b == box) continue;
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    const double m = mb.getBodyMass(s);
    com += m * mb.findStationLocationInGround(s, mb.getBodyMassCenterStation(s));
    M += m;
  }
  return com / M;
}

double World::robot_mass_kg(const State& s) const {
  double M = 0.0;
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b)
    if (!(box.isValid() && b == box)) M += matter.getMobilizedBody(b).getBodyMass(s);
  return M;
}

std::vector<double> World::velocity_error_time_scales(const State& s, double t_max_s) const {
  // Under its servo, a joint's velocity error du relaxes at kd / I (I its inertia, kd the
  // servo's damping: the fast root of I s^2 + kd s + kp when overdamped, kd^2 >> 4 I kp),
  // so it moves the joint by du I / kd before it is gone; the slow root, kp / kd, then
  // takes the position error back. An error test that charges du as if it lasted t_max_s
  // over-weights it by t_max_s kd / I: about 1e2-1e3 on HRP-2's neck and fingers
  // (I ~ 1e-3 kg m^2, kd 3 N m s/rad), which set CVODE's step (issue 13, measured
  // 2026-12-19: the finger and neck speeds were the largest weighted error at 3/4 of the
  // ticks). I is M_jj, the joint's inertia with the others held (1 / (M^-1)_jj, with them
  // free, is smaller, so M_jj errs towards the longer time and the tighter tolerance).
  // Only for a joint with no contact point on it or beyond it: a contact's damping and
  // friction forces follow its velocity, so a velocity error there is a force error too
  // (loosening the arms the same way moved the balancing point 13 mm in the palms'
  // stick-slip as they let go, against 5e-5 m between accuracies 1e-4 and 1e-5).
  std::vector<double> T(static_cast<std::size_t>(s.getNU()), t_max_s);
  if (servo == nullptr) return T;
  std::vector<MobilizedBodyIndex> carriers;
  for (const FloorPoint& p : contact->floor_points()) carriers.push_back(p.body);
  for (const BoxPoint& p : contact->box_points()) carriers.push_back(p.body);
  const auto carries_contact = [&](MobilizedBodyIndex b) {
    for (MobilizedBodyIndex c : carriers)
      for (MobilizedBodyIndex a = c; a.isValid() && a != GroundIndex; a = matter.getMobilizedBody(a).getParentMobilizedBody().getMobilizedBodyIndex())
        if (a == b) return true;
    return false;
  };
  Matrix M;
  matter.calcM(s, M);
  for (const JointServo::Joint& j : servo->joints()) {
    const double kd = j.gains.kd_Nms_per_rad;
    if (!(kd > 0.0) || carries_contact(j.body)) continue;
    const int u = matter.getMobilizedBody(j.body).getFirstUIndex(s);
    T[static_cast<std::size_t>(u)] = std::min(t_max_s, M(u, u) / kd);
  }
  return T;
}

std::vector<double> World::prescribed_joint_torques(const State& s) const {
  // Simbody's motion multipliers carry a constraint's sign (M udot = f - tau): what the
  // joint applies is -tau (tests/sim_high_gain_test.cpp: with the base held still the
  // joints take -J^T m g, the torques that cancel gravity's).
  Vector tau;
  matter.findMotionForces(s, tau);
  std::vector<double> out(servo->joints().size());
  for (std::size_t j = 0; j < out.size(); ++j) out[j] = -tau[matter.getMobilizedBody(servo->joints()[j].body).getFirstUIndex(s)];
  return out;
}

void World::release_prescribed(State& s) const {
  for (const Motion& m : motions) m.disable(s);
}

Transform World::link_in_ground(const State& s, int link) const {
  return matter.getMobilizedBody(link_body[static_cast<std::size_t>(link)]).getBodyTransform(s) *
         X_BL[static_cast<std::size_t>(link)];
}

void World::set_robot(State& s, const Transform& X_GBase, const std::vector<double>& q) const {
  matter.getMobilizedBody(base).setQToFitTransform(s, X_GBase);
  for (std::size_t j = 0; j < joint_link.size(); ++j)
    matter.getMobilizedBody(link_body[static_cast<std::size_t>(joint_link[j])]).setOneQ(s, 0, q[j]);
}

void World::set_box(State& s, const Transform& X_GO) const { matter.getMobilizedBody(box).setQToFitTransform(s, X_GO); }

std::vector<double> World::joint_angles(const State& s) const {
  std::vector<double> q(joint_link.size());
  for (std::size_t j = 0; j < joint_link.size(); ++j)
    q[j] = matter.getMobilizedBody(link_body[static_cast<std::size_t>(joint_link[j])]).getOneQ(s, 0);
  return q;
}

std::vector<double> World::joint_speeds(const State& s) const {
  std::vector<double> u(joint_link.size());
  for (std::size_t j = 0; j < joint_link.size(); ++j)
    u[j] = matter.getMobilizedBody(link_body[static_cast<std::size_t>(joint_link[j])]).getOneU(s, 0);
  return u;
}

}  // namespace pivotal::sim
