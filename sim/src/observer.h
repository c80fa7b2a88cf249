// Reads the ground truth of a sample (observation.h) from the multibody state: the only
// place where the simulator's G (Ground) quantities become the trace's and the sensors' W
// (world) ones. Also keeps, for the high-gain plant, each joint's largest implied torque.
#pragma once

#include <Simbody.h>

#include <vector>

#include "observation.h"
#include "pivotal/models/robot_model.h"
#include "world.h"

namespace pivotal::sim {

class Observer {
 public:
  /// box_size_m: the object's (its lowest corner is the contact point when airborne).
  Observer(const World& world, bool with_box, const Eigen::Vector3d& box_size_m);
  /// The state's ground truth (realizes it to Velocity; to Acceleration on the high-gain
  /// plant, for the implied torques).
  const Observation& observe(const SimTK::State& s);
  /// The high-gain plant's implied torques so far: per joint, servo order (empty otherwise).
  const std::vector<models::ImpliedTorque>& implied_torques() const { return implied_; }

 private:
  double update_implied_torques(const SimTK::State& s);
  const World& w_;
  bool with_box_;
  SimTK::Vec3 size_;
  Observation o_;
  std::vector<models::ImpliedTorque> implied_;
};

}  // namespace pivotal::sim
