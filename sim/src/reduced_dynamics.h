// The high-gain plant's equations of motion on its own coordinates: with every joint
// prescribed (JointServo's reference), what is left to integrate is the robot's floating
// base and the box, 6 + 6 degrees of freedom. Built once from the Simbody World (its
// tree, frames and mass properties); each evaluation is plain Eigen (no realisation of
// the Simbody system): the robot's kinematics from its base and the joint references,
// the contact forces (point_contact.h, the functions ContactForce applies), and the
// Newton-Euler equations of the robot as one rigid 6x6 spatial inertia (its joints'
// motion enters as bias accelerations) and of the box. Internal header.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "robot_tree.h"
#include "tree_contacts.h"
#include "world.h"

namespace pivotal::sim {

class ReducedDynamics {
 public:
  /// The state y: per free body (the robot's base, then the box if any) its Simbody Free
  /// mobilizer's q (quaternion w x y z, position) and u (angular velocity, origin velocity;
  /// ground frame): 13 numbers.
  static constexpr int kFreeBodyStates = 13;
  explicit ReducedDynamics(const World& world);
  int size() const { return kFreeBodyStates * (box_.present ? 2 : 1); }
  /// Offsets of the quaternions in y.
  std::vector<int> quaternions() const;
  void read(const SimTK::State& s, std::vector<double>& y) const;
  /// Puts y at time t into s, the joints at their references (Simbody's prescribeQ/U).
  void write(double t, const std::vector<double>& y, SimTK::State& s) const;
  void derivative(double t, const double* y, double* ydot) const;

 private:
  struct Motion {  // a link's, ground frame: velocity; the bias accelerations (the base's zero)
    Eigen::Vector3d w, v, dw, a;
  };
  const World& w_;
  RobotTree tree_;
  TreeBox box_;
  mutable std::vector<RobotTree::Pose> pose_;
  mutable std::vector<Motion> m_;
};

}  // namespace pivotal::sim
