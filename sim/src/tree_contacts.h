// What the two equation sets (reduced_dynamics.h, servo_dynamics.h) share besides the
// robot's tree: the box as a free body with its Newton-Euler balance, and the contact
// forces as ContactForce applies them, on the tree's poses. Internal header.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "free_body.h"
#include "point_contact.h"
#include "robot_tree.h"
#include "simtk_eigen.h"
#include "world.h"

namespace pivotal::sim {

/// The World's box (if any), read once. Throws std::invalid_argument, naming `who`, when a
/// contact point is on neither the robot's tree nor the box (the equations model no other body).
struct TreeBox {
  bool present = false;
  double mass_kg = 0.0;
  Eigen::Vector3d com_O = Eigen::Vector3d::Zero(), size_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_com_O = Eigen::Matrix3d::Zero();  // about the CoM, object frame
  TreeBox(const World& w, const RobotTree& tree, const char* who);
  /// The box's motion from its Free mobilizer's q and u, and its balance about its origin
  /// with only gravity and its own spin yet (the contacts add theirs).
  void start(const double* q, const double* u, BoxMotion& m, SpatialBalance& eq) const {
    free_body(q, u, m.R_GO, m.p_GO, m.w_G, m.v_G);
    m.size_m = size_m;
    const Eigen::Vector3d r = m.R_GO * com_O;
    const Eigen::Matrix3d I = m.R_GO * I_com_O * m.R_GO.transpose();
    eq.body(mass_kg, r, I, m.w_G, m.w_G.cross(m.w_G.cross(r)), Eigen::Vector3d::Zero());
  }
};

/// Every contact force, as ContactForce computes and applies it: on a robot link li,
/// on_link(li, point_G, force_G); on the box, into box_eq about its origin. The robot's
/// link frames are `pose`; velocity(li, s) is the ground velocity of the point at
/// pose[li].p + s moving with link li.
template <class Velocity, class OnLink>
void tree_contacts(const World& w, const RobotTree& tree, const std::vector<RobotTree::Pose>& pose, const TreeBox& tb,
                   const BoxMotion& box, SpatialBalance& box_eq, Velocity velocity, OnLink on_link) {
  const std::vector<ContactMaterial>& materials = w.contact->materials();
  for (const FloorPoint& fp : w.contact->floor_points()) {
    const int li = tree.link_of(fp.body);
    const Eigen::Vector3d station = eig(fp.station_B), anchor = eig(fp.anchor_G);
    const ContactMaterial& mat = materials[static_cast<std::size_t>(fp.material)];
    if (li < 0) {  // the box's corner
      const Eigen::Vector3d s = box.R_GO * station;
      const PointContact pc = floor_point_contact(box.p_GO + s, box.v_G + box.w_G.cross(s), fp.radius, fp.anchored, anchor, mat);
      if (pc.in_contact) box_eq.force(pc.point_G - box.p_GO, pc.force_G);
      continue;
    }
    const RobotTree::Pose& P = pose[static_cast<std::size_t>(li)];
    const Eigen::Vector3d s = P.R * station;
    const PointContact pc = floor_point_contact(P.p + s, velocity(li, s), fp.radius, fp.anchored, anchor, mat);
    if (pc.in_contact) on_link(li, pc.point_G, pc.force_G);
  }
  if (!tb.present) return;
  for (const BoxPoint& bp : w.contact->box_points()) {
    const int li = tree.link_of(bp.body);
    const RobotTree::Pose& P = pose[static_cast<std::size_t>(li)];
    const Eigen::Vector3d s = P.R * eig(bp.station_B);
    const PointContact pc = box_point_contact(P.p + s, velocity(li, s), bp.radius, box, bp.anchored, eig(bp.anchor_O),
                                              materials[static_cast<std::size_t>(bp.material)]);
    if (!pc.in_contact) continue;
    on_link(li, pc.point_G, pc.force_G);
    box_eq.force(pc.point_G - box.p_GO, -pc.force_G);
  }
}

}  // namespace pivotal::sim
