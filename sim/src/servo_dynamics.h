// The torque-servo plant's equations of motion in Eigen, on Simbody's own state vector
// y = (q, u) of the World: what CVODE integrates, evaluated without realising the
// Simbody system (each realisation was most of the run's time: issue 13). The robot's
// joint-space mass matrix by composite rigid bodies and its bias forces by recursive
// Newton-Euler, both in spatial vectors about the ground origin (Featherstone's
// formulation), the servos' torques as JointServo computes them (PD on the reference,
// gravity feed-forward, clamped at the effort limit), the contacts as ContactForce
// applies them (point_contact.h), and the box's Newton-Euler equations. Internal header.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "robot_tree.h"
#include "tree_contacts.h"
#include "world.h"

namespace pivotal::sim {

class ServoDynamics {
 public:
  /// The World's torque-servo robot (and box, if any); throws std::invalid_argument for
  /// what it does not model (prescribed joints, auxiliary states).
  explicit ServoDynamics(const World& world);
  int size() const { return nq_ + nu_; }
  /// ydot for y, Simbody's layout (World::system's state: q then u). False, ydot
  /// unspecified, where the equations cannot be evaluated: a non-finite y, a mass matrix
  /// not positive definite.
  bool derivative(double t, const double* y, double* ydot) const;

 private:
  const World& w_;
  RobotTree tree_;
  int nq_ = 0, nu_ = 0;
  std::vector<int> q_of_, u_of_;  // per tree link: its first q and u in y's q and u parts
  TreeBox box_;
  int box_q_ = -1, box_u_ = -1;  // its first q and u in y
  std::vector<int> dof_parent_;            // per dof (base w, base v, joints): the dof it hangs on, -1 none
  mutable std::vector<RobotTree::Pose> pose_;
  mutable std::vector<Eigen::Matrix<double, 6, 1>> V_, A_, S_, F_, G_;
  mutable std::vector<Eigen::Matrix<double, 6, 6>> Ic_;
  mutable Eigen::MatrixXd M_;  // the mass matrix, then its L^T L factor (sized once)
  mutable Eigen::VectorXd rhs_;
};

}  // namespace pivotal::sim
