#include "contact_force.h"

#include <cmath>

#include "simtk_eigen.h"

namespace pivotal::sim {

using namespace SimTK;


namespace {
ContactReading reading(const PointContact& c) {
  ContactReading r;
  r.force_G = simtk(c.force_G);
  r.point_G = simtk(c.point_G);
  r.normal_N = c.normal_N;
  r.in_contact = c.in_contact;
  r.sliding = c.sliding;
  return r;
}
}  // namespace

ContactReading ContactForce::floor_contact(const State& s, const FloorPoint& p) const {
  const MobilizedBody& mb = matter_.getMobilizedBody(p.body);
  return reading(floor_point_contact(eig(mb.findStationLocationInGround(s, p.station_B)),
                                     eig(mb.findStationVelocityInGround(s, p.station_B)), p.radius, p.anchored,
                                     eig(p.anchor_G), materials_[static_cast<std::size_t>(p.material)]));
}

BoxMotion ContactForce::box_motion(const State& s) const {
  const MobilizedBody& box = matter_.getMobilizedBody(box_);
  const Transform& X_GO = box.getBodyTransform(s);
  BoxMotion b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b.R_GO(i, j) = X_GO.R()[i][j];
  b.p_GO = eig(X_GO.p());
  b.w_G = eig(box.getBodyAngularVelocity(s));
  b.v_G = eig(box.getBodyOriginVelocity(s));
  b.size_m = eig(box_size_);
  return b;
}

ContactReading ContactForce::box_contact(const State& s, const BoxPoint& p, const BoxMotion& box) const {
  if (!has_box_) return {};
  const MobilizedBody& hand = matter_.getMobilizedBody(p.body);
  return reading(box_point_contact(eig(hand.findStationLocationInGround(s, p.station_B)),
                                   eig(hand.findStationVelocityInGround(s, p.station_B)), p.radius, box,
                                   p.anchored, eig(p.anchor_O), materials_[static_cast<std::size_t>(p.material)]));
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
  if (!has_box_) return;
  const BoxMotion bm = box_motion(s);
  for (const auto& p : box_points_) {
    const ContactReading r = box_contact(s, p, bm);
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
  const BoxMotion bm = box_motion(s);
  for (auto& p : box_points_) {
    const ContactReading r = box_contact(s, p, bm);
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
  if (!has_box_) return std::vector<ContactReading>(box_points_.size());
  const BoxMotion bm = box_motion(s);
  for (const auto& p : box_points_) out.push_back(box_contact(s, p, bm));
  return out;
}

}  // namespace pivotal::sim
