// The point contacts' geometry and forces on plain positions and velocities (no Simbody
// types): the sphere-against-floor and sphere-against-box contacts that ContactForce
// applies in the Simbody system, and that the high-gain plant's reduced equations
// (reduced_dynamics.h) evaluate without realising it. Internal header.
#pragma once

#include <Eigen/Geometry>

#include "pivotal/models/contact_model.h"

namespace pivotal::sim {

struct PointContact {
  Eigen::Vector3d force_G = Eigen::Vector3d::Zero();  // on the body carrying the sphere
  Eigen::Vector3d point_G = Eigen::Vector3d::Zero();  // the contact point (on the floor, on the box's surface)
  double normal_N = 0.0;
  bool in_contact = false;
  bool sliding = false;
};

/// A sphere (centre c_G moving at v_G) against the floor z = 0; its bristle anchored at
/// anchor_G when `anchored`, else at the contact point.
PointContact floor_point_contact(const Eigen::Vector3d& c_G, const Eigen::Vector3d& v_G, double radius_m,
                                 bool anchored, const Eigen::Vector3d& anchor_G, const models::ContactMaterial& m);

/// The box's pose and motion: rotation and origin in ground, angular velocity and its
/// origin's velocity in ground; its extent (x, y centred on the origin, z from 0 to
/// the height).
struct BoxMotion {
  Eigen::Matrix3d R_GO = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_GO = Eigen::Vector3d::Zero(), w_G = Eigen::Vector3d::Zero(), v_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

/// A hand's sphere (centre c_G moving at v_G) against the box's surface; its bristle
/// anchored at anchor_O (object frame) when `anchored`.
PointContact box_point_contact(const Eigen::Vector3d& c_G, const Eigen::Vector3d& v_G, double radius_m, const BoxMotion& box,
                               bool anchored, const Eigen::Vector3d& anchor_O, const models::ContactMaterial& m);

}  // namespace pivotal::sim
