// Point contacts against the floor (z = 0) and against the box's faces, as one Simbody
// Force. Internal header (Simbody types).
#pragma once

#include <Simbody.h>

#include <vector>

#include "pivotal/models/contact_model.h"
#include "point_contact.h"

namespace pivotal::sim {

using namespace pivotal::models;  // the descriptions (internal header)

struct FloorPoint {
  SimTK::MobilizedBodyIndex body;
  SimTK::Vec3 station_B;  // sphere centre on the body
  double radius = 0.0;
  int material = 0;
  int group = 0;          // which sensor sees it (a sole, the box)
  // Bristle anchor on the floor (world), updated at control ticks.
  SimTK::Vec3 anchor_G{0};
  bool anchored = false;
};

struct BoxPoint {  // a point of a hand against the box's surface
  SimTK::MobilizedBodyIndex body;
  SimTK::Vec3 station_B;
  double radius = 0.0;
  int material = 0;
  int group = 0;
  SimTK::Vec3 anchor_O{0};  // anchor on the box (object frame)
  bool anchored = false;
};

struct ContactReading {
  SimTK::Vec3 force_G{0};  // on the body carrying the point (the box for hand points: minus this)
  SimTK::Vec3 point_G{0};
  double normal_N = 0.0;
  bool in_contact = false;
  bool sliding = false;
};

class ContactForce : public SimTK::Force::Custom::Implementation {
 public:
  ContactForce(const SimTK::SimbodyMatterSubsystem& matter, std::vector<ContactMaterial> materials)
      : matter_(matter), materials_(std::move(materials)) {}

  void add_floor_point(const FloorPoint& p) { floor_.push_back(p); }
  void add_box_point(const BoxPoint& p) { box_points_.push_back(p); }
  /// The box: its body and its extent in the object frame (x, y half sizes; height).
  void set_box(SimTK::MobilizedBodyIndex box, const SimTK::Vec3& size) {
    box_ = box;
    box_size_ = size;
    has_box_ = true;
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

  /// Moves sliding anchors and resets released ones (called at the control period).
  void update_anchors(const SimTK::State& s);

  std::vector<ContactReading> read_floor(const SimTK::State& s) const;
  std::vector<ContactReading> read_box(const SimTK::State& s) const;
  const std::vector<FloorPoint>& floor_points() const { return floor_; }
  const std::vector<BoxPoint>& box_points() const { return box_points_; }
  const std::vector<ContactMaterial>& materials() const { return materials_; }
  bool has_box() const { return has_box_; }
  SimTK::MobilizedBodyIndex box() const { return box_; }
  const SimTK::Vec3& box_size() const { return box_size_; }

 private:
  ContactReading floor_contact(const SimTK::State& s, const FloorPoint& p) const;
  ContactReading box_contact(const SimTK::State& s, const BoxPoint& p, const BoxMotion& box) const;
  BoxMotion box_motion(const SimTK::State& s) const;

  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<ContactMaterial> materials_;
  std::vector<FloorPoint> floor_;
  std::vector<BoxPoint> box_points_;
  SimTK::MobilizedBodyIndex box_;
  SimTK::Vec3 box_size_{0};
  bool has_box_ = false;
};

}  // namespace pivotal::sim
