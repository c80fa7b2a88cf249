#include "contact_force.h"

#include <cmath>

namespace pivotal::sim {

using namespace SimTK;

namespace {
Eigen::Vector3d eig(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 simtk(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

ContactReading ContactForce::floor_contact(const State& s, const FloorPoint& p) const {
  ContactReading r;
  const MobilizedBody& mb = matter_.getMobilizedBody(p.body);
  const Vec3 c = mb.findStationLocationInGround(s, p.station_B);
  const double depth = p.radius - c[2];
  if (depth <= 0.0) return r;
  const Vec3 v = mb.findStationVelocityInGround(s, p.station_B);
  const ContactMaterial& m = materials_[static_cast<std::size_t>(p.material)];
  const double fn = hunt_crossley_force(depth, -v[2], m);
  r.point_G = Vec3(c[0], c[1], 0.0);  // the contact point on the floor, below the centre
  if (fn <= 0.0) return r;
  const Vec3 anchor = p.anchored ? p.anchor_G : r.point_G;
  const BristleForce bf = bristle_force(eig(Vec3(r.point_G[0] - anchor[0], r.point_G[1] - anchor[1], 0.0)),
                                        eig(Vec3(v[0], v[1], 0.0)), fn, m);
  r.force_G = Vec3(bf.force.x(), bf.force.y(), fn);
  r.normal_N = fn;
  r.in_contact = true;
  r.sliding = bf.sliding;
  return r;
}

ContactReading ContactForce::box_contact(const State& s, const BoxPoint& p) const {
  ContactReading r;
  if (!has_box_) return r;
  const MobilizedBody& hand = matter_.getMobilizedBody(p.body);
  const MobilizedBody& box = matter_.getMobilizedBody(box_);
  const Transform& X_GO = box.getBodyTransform(s);
  const Vec3 c_G = hand.findStationLocationInGround(s, p.station_B);
  const Vec3 c_O = ~X_GO * c_G;
  // Signed distance from the sphere centre to the box (x, y centred; z from 0 to height).
  const Vec3 lo(-box_size_[0] / 2, -box_size_[1] / 2, 0.0), hi(box_size_[0] / 2, box_size_[1] / 2, box_size_[2]);
  Vec3 closest, n_O;
  double dist;
  const bool inside = c_O[0] > lo[0] && c_O[0] < hi[0] && c_O[1] > lo[1] && c_O[1] < hi[1] && c_O[2] > lo[2] &&
                      c_O[2] < hi[2];
  if (inside) {  // nearest face
    double best = 1e300;
    int axis = 0, sign = 1;
    for (int k = 0; k < 3; ++k) {
      if (c_O[k] - lo[k] < best) best = c_O[k] - lo[k], axis = k, sign = -1;
      if (hi[k] - c_O[k] < best) best = hi[k] - c_O[k], axis = k, sign = 1;
    }
    dist = -best;
    n_O = Vec3(0);
    n_O[axis] = sign;
    closest = c_O;
    closest[axis] = sign > 0 ? hi[axis] : lo[axis];
  } else {
    for (int k = 0; k < 3; ++k) closest[k] = std::clamp(c_O[k], lo[k], hi[k]);
    const Vec3 d = c_O - closest;
    dist = d.norm();
    if (dist == 0.0) return r;
    n_O = d / dist;
  }
  const double depth = p.radius - dist;
  if (depth <= 0.0) return r;
  const Vec3 n_G = X_GO.R() * n_O;  // outward from the box, towards the hand
  const Vec3 point_G = X_GO * closest;
  const Vec3 v_hand = hand.findStationVelocityInGround(s, p.station_B);
  const Vec3 v_box = box.findStationVelocityInGround(s, closest);
  const Vec3 v_rel = v_hand - v_box;  // hand relative to the box surface
  const double depth_rate = -dot(v_rel, n_G);
  const ContactMaterial& m = materials_[static_cast<std::size_t>(p.material)];
  const double fn = hunt_crossley_force(depth, depth_rate, m);
  if (fn <= 0.0) return r;
  const Vec3 v_t = v_rel - dot(v_rel, n_G) * n_G;
  Vec3 dx(0);
  if (p.anchored) {
    const Vec3 a_G = X_GO * p.anchor_O;
    dx = point_G - a_G;
    dx -= dot(dx, n_G) * n_G;
  }
  const BristleForce bf = bristle_force(eig(dx), eig(v_t), fn, m);
  r.force_G = fn * n_G + simtk(bf.force);  // on the hand
  r.point_G = point_G;
  r.normal_N = fn;
  r.in_contact = true;
  r.sliding = bf.sliding;
  return r;
}

void ContactForce::calcForce(const State& s, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&, Vector&) const {
  for (const auto& p : floor_) {
    const ContactReading r = floor_contact(s, p);
    if (!r.in_contact) continue;
    const MobilizedBody& mb = matter_.getMobilizedBody(p.body);
    // Applied at the floor point below the centre: the station of that point on the body.
    const Vec3 station = mb.findStationAtGroundPoint(s, r.point_G);
    mb.applyForceToBodyPoint(s, station, r.force_G, body_forces);
  }
  for (const auto& p : box_points_) {
    const ContactReading r = box_contact(s, p);
    if (!r.in_contact) continue;
    const MobilizedBody& hand = matter_.getMobilizedBody(p.body);
    const MobilizedBody& box = matter_.getMobilizedBody(box_);
    hand.applyForceToBodyPoint(s, hand.findStationAtGroundPoint(s, r.point_G), r.force_G, body_forces);
    box.applyForceToBodyPoint(s, box.findStationAtGroundPoint(s, r.point_G), -r.force_G, body_forces);
  }
}

void ContactForce::update_anchors(const State& s) {
  for (auto& p : floor_) {
    const ContactReading r = floor_contact(s, p);
    if (!r.in_contact) {
      p.anchored = false;
      continue;
    }
    const ContactMaterial& m = materials_[static_cast<std::size_t>(p.material)];
    if (!p.anchored) {
      p.anchor_G = r.point_G;
      p.anchored = true;
    } else {
      const Eigen::Vector3d a = slide_anchor(eig(Vec3(r.point_G[0], r.point_G[1], 0)),
                                             eig(Vec3(p.anchor_G[0], p.anchor_G[1], 0)), r.normal_N, m);
      p.anchor_G = simtk(a);
    }
  }
  if (!has_box_) return;
  const Transform& X_GO = matter_.getMobilizedBody(box_).getBodyTransform(s);
  for (auto& p : box_points_) {
    const ContactReading r = box_contact(s, p);
    if (!r.in_contact) {
      p.anchored = false;
      continue;
    }
    const ContactMaterial& m = materials_[static_cast<std::size_t>(p.material)];
    const Vec3 x_O = ~X_GO * r.point_G;
    if (!p.anchored) {
      p.anchor_O = x_O;
      p.anchored = true;
    } else {
      p.anchor_O = simtk(slide_anchor(eig(x_O), eig(p.anchor_O), r.normal_N, m));
    }
  }
}

std::vector<ContactReading> ContactForce::read_floor(const State& s) const {
  std::vector<ContactReading> out;
  out.reserve(floor_.size());
  for (const auto& p : floor_) out.push_back(floor_contact(s, p));
  return out;
}

std::vector<ContactReading> ContactForce::read_box(const State& s) const {
  std::vector<ContactReading> out;
  out.reserve(box_points_.size());
  for (const auto& p : box_points_) out.push_back(box_contact(s, p));
  return out;
}

}  // namespace pivotal::sim
