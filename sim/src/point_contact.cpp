#include "point_contact.h"

namespace pivotal::sim {

using namespace pivotal::models;

PointContact floor_point_contact(const Eigen::Vector3d& c, const Eigen::Vector3d& v, double radius, bool anchored,
                                 const Eigen::Vector3d& anchor_G, const ContactMaterial& m) {
  PointContact r;
  const double depth = radius - c.z();
  if (depth <= 0.0) return r;
  const double fn = hunt_crossley_force(depth, -v.z(), m);
  r.point_G = Eigen::Vector3d(c.x(), c.y(), 0.0);  // the contact point on the floor, below the centre
  if (fn <= 0.0) return r;
  const Eigen::Vector3d anchor = anchored ? anchor_G : r.point_G;
  const BristleForce bf = bristle_force(Eigen::Vector3d(r.point_G.x() - anchor.x(), r.point_G.y() - anchor.y(), 0.0),
                                        Eigen::Vector3d(v.x(), v.y(), 0.0), fn, m);
  r.force_G = Eigen::Vector3d(bf.force.x(), bf.force.y(), fn);
  r.normal_N = fn;
  r.in_contact = true;
  r.sliding = bf.sliding;
  return r;
}

PointContact box_point_contact(const Eigen::Vector3d& c_G, const Eigen::Vector3d& v_hand, double radius, const BoxMotion& box,
                               bool anchored, const Eigen::Vector3d& anchor_O, const ContactMaterial& m) {
  PointContact r;
  const Eigen::Vector3d c_O = box.R_GO.transpose() * (c_G - box.p_GO);
  // Signed distance from the sphere centre to the box (x, y centred; z from 0 to height).
  const Eigen::Vector3d lo(-box.size_m.x() / 2, -box.size_m.y() / 2, 0.0), hi(box.size_m.x() / 2, box.size_m.y() / 2, box.size_m.z());
  Eigen::Vector3d closest, n_O;
  double dist;
  const bool inside = (c_O.array() > lo.array()).all() && (c_O.array() < hi.array()).all();
  if (inside) {  // nearest face
    double best = 1e300;
    int axis = 0, sign = 1;
    for (int k = 0; k < 3; ++k) {
      if (c_O[k] - lo[k] < best) best = c_O[k] - lo[k], axis = k, sign = -1;
      if (hi[k] - c_O[k] < best) best = hi[k] - c_O[k], axis = k, sign = 1;
    }
    dist = -best;
    n_O = Eigen::Vector3d::Zero();
    n_O[axis] = sign;
    closest = c_O;
    closest[axis] = sign > 0 ? hi[axis] : lo[axis];
  } else {
    closest = c_O.cwiseMax(lo).cwiseMin(hi);
    const Eigen::Vector3d d = c_O - closest;
    dist = d.norm();
    if (dist == 0.0) return r;
    n_O = d / dist;
  }
  const double depth = radius - dist;
  if (depth <= 0.0) return r;
  const Eigen::Vector3d n_G = box.R_GO * n_O;  // outward from the box, towards the hand
  const Eigen::Vector3d closest_G = box.R_GO * closest;
  const Eigen::Vector3d point_G = closest_G + box.p_GO;
  const Eigen::Vector3d v_box = box.v_G + box.w_G.cross(closest_G);
  const Eigen::Vector3d v_rel = v_hand - v_box;  // hand relative to the box surface
  const double depth_rate = -v_rel.dot(n_G);
  const double fn = hunt_crossley_force(depth, depth_rate, m);
  if (fn <= 0.0) return r;
  const Eigen::Vector3d v_t = v_rel - v_rel.dot(n_G) * n_G;
  Eigen::Vector3d dx = Eigen::Vector3d::Zero();
  if (anchored) {
    dx = point_G - (box.R_GO * anchor_O + box.p_GO);
    dx -= dx.dot(n_G) * n_G;
  }
  const BristleForce bf = bristle_force(dx, v_t, fn, m);
  r.force_G = fn * n_G + bf.force;  // on the hand
  r.point_G = point_G;
  r.normal_N = fn;
  r.in_contact = true;
  r.sliding = bf.sliding;
  return r;
}

}  // namespace pivotal::sim
