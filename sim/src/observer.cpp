#include "observer.h"

#include <algorithm>
#include <cmath>

#include "ik.h"

namespace pivotal::sim {

using namespace SimTK;

namespace {

Eigen::Vector3d eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }
Eigen::Quaterniond eigen(const Quaternion& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

}  // namespace

Observer::Observer(const World& world, bool with_box, const Eigen::Vector3d& box_size_m)
    : w_(world), with_box_(with_box), size_(box_size_m.x(), box_size_m.y(), box_size_m.z()) {
  o_.with_box = with_box;
  if (w_.servo != nullptr && w_.servo->prescribed()) {
    implied_.resize(w_.servo->joints().size());
    for (std::size_t j = 0; j < implied_.size(); ++j) {
      implied_[j].joint = w_.robot.links[static_cast<std::size_t>(w_.joint_link[j])].joint;
      implied_[j].effort_Nm = w_.servo->joints()[j].effort_Nm;
    }
  }
}

// The torques the joints' prescribed motion takes now (Simbody's motion multipliers, in u
// slots): each joint's largest so far, and the largest |tau| / effort over the joints.
double Observer::update_implied_torques(const State& s) {
  w_.system.realize(s, Stage::Acceleration);
  const std::vector<double> tau = w_.prescribed_joint_torques(s);
  double worst = 0.0;
  for (std::size_t j = 0; j < implied_.size(); ++j) {
    const double t = tau[j];
    models::ImpliedTorque& it = implied_[j];
    if (std::abs(t) > it.max_abs_Nm) it.max_abs_Nm = std::abs(t), it.t_s = s.getTime(), it.at_max_Nm = t;
    if (it.effort_Nm > 0.0) worst = std::max(worst, std::abs(t) / it.effort_Nm);
  }
  return worst;
}

const Observation& Observer::observe(const State& s) {
  w_.system.realize(s, Stage::Velocity);
  Observation& o = o_;
  o.t_s = s.getTime();
  const Vec3 com = w_.robot_com(s);
  o.p_WCom = eigen(com);
  // The soles' floor contacts [left, right] (contact groups kLeftSole, kRightSole).
  const auto floor = w_.contact->read_floor(s);
  const auto& points = w_.contact->floor_points();
  Vec3 cop_num(0);
  double cop_den = 0;
  bool touch[2] = {false, false};
  Vec3 f_sole[2] = {Vec3(0), Vec3(0)}, tau_sole[2] = {Vec3(0), Vec3(0)};
  for (std::size_t i = 0; i < floor.size(); ++i) {
    const int g = points[i].group;
    if (g != kLeftSole && g != kRightSole) continue;
    if (!floor[i].in_contact) continue;
    touch[g] = true;
    f_sole[g] += floor[i].force_G;
    tau_sole[g] += cross(floor[i].point_G - w_.link_in_ground(s, g == kLeftSole ? w_.robot.l_sole : w_.robot.r_sole).p(), floor[i].force_G);
    cop_num += floor[i].force_G[2] * floor[i].point_G;
    cop_den += floor[i].force_G[2];
  }
  Vec3 sole_p[2];
  for (const auto& [link, g] : {std::pair{w_.robot.l_sole, 0}, std::pair{w_.robot.r_sole, 1}}) {
    const Transform X = w_.link_in_ground(s, link);
    SoleTruth& sole = o.soles[static_cast<std::size_t>(g)];
    sole.p_W = {X.p()[0], X.p()[1]};
    sole.yaw_rad = std::atan2(X.R()[1][0], X.R()[0][0]);
    sole.in_contact = touch[g];
    sole.f_W_N = eigen(f_sole[g]);
    sole.tau_W_Nm = eigen(tau_sole[g]);
    sole_p[g] = Vec3(X.p()[0], X.p()[1], 0);
  }
  o.p_WCop = eigen(cop_den > 0 ? cop_num / cop_den : 0.5 * (sole_p[0] + sole_p[1]));
  const Transform Xb = w_.matter.getMobilizedBody(w_.base).getBodyTransform(s);
  o.X_WB = to_eigen(Xb);
  o.q_WB = eigen(Xb.R().convertRotationToQuaternion());
  o.base_tilt_deg = std::acos(std::clamp(Xb.R()[2][2], -1.0, 1.0)) * 180 / M_PI;
  {  // sum over the robot's bodies of I_c w + m (p_c - c) x v_c
    Vec3 L(0);
    for (MobilizedBodyIndex b(1); b < w_.matter.getNumBodies(); ++b) {
      if (with_box_ && b == w_.box) continue;
      const MobilizedBody& mb = w_.matter.getMobilizedBody(b);
      const MassProperties& mp = mb.getBodyMassProperties(s);
      const Rotation& R = mb.getBodyRotation(s);
      const Vec3 p_c = mb.findStationLocationInGround(s, mp.getMassCenter());
      const Vec3 v_c = mb.findStationVelocityInGround(s, mp.getMassCenter());
      const Inertia I_c = mp.calcCentralInertia().reexpress(~R);
      L += I_c * mb.getBodyAngularVelocity(s) + mp.getMass() * cross(p_c - com, v_c);
    }
    o.L_WCom = eigen(L);
  }
  if (with_box_) {
    const Transform Xo = w_.matter.getMobilizedBody(w_.box).getBodyTransform(s);
    o.p_WO = eigen(Xo.p());
    o.q_WO = eigen(Xo.R().convertRotationToQuaternion());
    // Hands: the force each exerts ON the object (minus the contact force on the hand) and
    // its point, the normal-force-weighted mean of the pads' contact points.
    const auto hands = w_.contact->read_box(s);
    const auto& hp = w_.contact->box_points();
    Vec3 f[2] = {Vec3(0), Vec3(0)}, p_num[2] = {Vec3(0), Vec3(0)};
    double n[2] = {0, 0};
    for (std::size_t i = 0; i < hands.size(); ++i) {
      const int h = hp[i].group == kRightHand ? 0 : 1;
      if (!hands[i].in_contact) continue;
      f[h] -= hands[i].force_G;
      p_num[h] += hands[i].normal_N * hands[i].point_G;
      n[h] += hands[i].normal_N;
    }
    Vec3 p_hand[2];
    for (int h = 0; h < 2; ++h)
      p_hand[h] = n[h] > 0 ? p_num[h] / n[h] : w_.link_in_ground(s, h == 0 ? w_.robot.r_hand : w_.robot.l_hand).p();
    // The couple a palm exerts besides its force at that point (a palm is not a point
    // contact): the moment of its pads' forces about the point.
    Vec3 tau[2] = {Vec3(0), Vec3(0)};
    for (std::size_t i = 0; i < hands.size(); ++i) {
      const int h = hp[i].group == kRightHand ? 0 : 1;
      if (hands[i].in_contact) tau[h] += cross(hands[i].point_G - p_hand[h], -hands[i].force_G);
    }
    for (std::size_t h = 0; h < 2; ++h) {
      o.f_H_W_N[h] = eigen(f[h]);
      o.p_WH[h] = eigen(p_hand[h]);
      o.tau_H_W_Nm[h] = eigen(tau[h]);
      o.p_WPalm[h] = eigen(w_.link_in_ground(s, h == 0 ? w_.robot.r_hand : w_.robot.l_hand).p());
    }
    Vec3 fo(0), vtx_num(0);
    double vtx_den = 0;
    for (std::size_t i = 0; i < floor.size(); ++i) {
      if (points[i].group != kBoxFloor || !floor[i].in_contact) continue;
      fo += floor[i].force_G;
      vtx_num += floor[i].force_G[2] * floor[i].point_G;
      vtx_den += floor[i].force_G[2];
    }
    // The box's point of contact with the floor (force-weighted); airborne, its lowest corner.
    Vec3 vtx;
    if (vtx_den > 0) {
      vtx = vtx_num / vtx_den;
    } else {
      vtx = Vec3(0, 0, Infinity);
      for (int c = 0; c < 8; ++c) {
        const Vec3 p = Xo * Vec3((c & 1 ? 0.5 : -0.5) * size_[0], (c & 2 ? 0.5 : -0.5) * size_[1], c & 4 ? size_[2] : 0.0);
        if (p[2] < vtx[2]) vtx = p;
      }
    }
    o.f_floor_W_N = eigen(fo);
    o.p_WContact = eigen(vtx);
  }
  o.q_rad = w_.joint_angles(s);
  o.v_radps = w_.joint_speeds(s);
  if (!implied_.empty()) o.torque_effort_ratio = update_implied_torques(s);
  return o;
}

}  // namespace pivotal::sim
