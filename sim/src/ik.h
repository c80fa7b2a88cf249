// Whole-body inverse kinematics: weighted damped least squares over the free base and
// every joint, its kinematics and Jacobians on the robot's tree in Eigen (robot_tree.h),
// its result in a kinematic copy of the State.
#pragma once

#include <Simbody.h>

#include "pivotal/control/kinematics.h"
#include "robot_tree.h"
#include "world.h"

namespace pivotal::sim {

using namespace pivotal::models;  // the descriptions (internal header)

struct IkTargets {
  SimTK::Transform X_G_lsole, X_G_rsole;        // the soles stay put
  SimTK::Vec3 p_rhand{0}, p_lhand{0};            // palm contact points, ground
  SimTK::UnitVec3 n_rhand{1, 0, 0}, n_lhand{1, 0, 0};  // directions the palms push
  SimTK::Vec2 com_xy{0};                         // balance: where the CoM goes
  bool hands = true;                             // track the hands (else hold the posture)
};

struct IkWeights {  // relative weights of the tasks
  // The soles and the hands (a grasp) are near-hard constraints; the CoM is balanced
  // against them, the waist's uprightness and the posture give way first.
  double soles = 1000.0, hand_position = 1000.0, palm_normal = 1.0, com = 300.0, waist_upright = 30.0;
  double damping = 1e-3;   // Levenberg-Marquardt damping on every velocity
  double posture = 1.0;    // pull of the joints towards their nominal angles (1e-2 let the robot squat 20 cm to reach)
};

/// The robot's poses on its tree and their Jacobians, over the IK's mobilities: the
/// base's angular velocity and origin velocity (ground; Simbody's Free u), then the
/// joints in servo order.
struct TreeJacobians {
  const RobotTree& tree;
  std::vector<RobotTree::Pose> pose;
  int n = 0;
  explicit TreeJacobians(const RobotTree& t) : tree(t), n(6 + static_cast<int>(t.links().size()) - 1) {}
  void at(const Eigen::Matrix3d& R0, const Eigen::Vector3d& p0, const std::vector<double>& q) { tree.forward(R0, p0, q.data(), pose); }
  /// Angular (rows 0-2) and linear (3-5) velocity of the point p_G moving with link li.
  Eigen::MatrixXd frame(int li, const Eigen::Vector3d& p_G) const;
  /// The robot's CoM, and the Jacobian of its x and y (2 x n; not computed without J).
  Eigen::Vector3d com(Eigen::MatrixXd* J_xy) const;
};

/// The robot's centre of mass (the box left out) into `com`, and the Jacobian of its x and
/// y with respect to the mobilities `cols` (Simbody u indices; 2 x cols.size(), zero
/// without with_jacobian), by TreeJacobians from the state's q (no realisation needed).
Eigen::MatrixXd robot_com_xy_jacobian(const World& world, const SimTK::State& state, const std::vector<int>& cols,
                                      SimTK::Vec3& com, bool with_jacobian = true);

class WholeBodyIk {
 public:
  WholeBodyIk(const World& world, const SimTK::State& model_state, std::vector<double> nominal);
  /// Iterates from the last solution towards the targets; returns the square root of the
  /// weighted cost (posture pull included).
  double solve(const IkTargets& targets, int iterations, const IkWeights& weights = {});
  std::vector<double> joint_angles() const { return world_.joint_angles(state_); }
  SimTK::Transform base() const;
  const SimTK::State& state() const { return state_; }
  const World& world() const { return world_; }
  void set(const SimTK::Transform& X_GBase, const std::vector<double>& q);

 private:
  const World& world_;
  RobotTree tree_;
  SimTK::State state_;
  std::vector<double> nominal_;
  double lambda_ = -1.0;  // Levenberg-Marquardt damping, kept from one solve to the next
};

/// Exact conversions at the boundary (Simbody's Ground is our world W): element copies,
/// no re-orthonormalisation, so that a pose makes the round trip bit for bit.
SimTK::Transform to_simtk(const Eigen::Isometry3d& X);
Eigen::Isometry3d to_eigen(const SimTK::Transform& X);

/// The controllers' kinematics interface on the Simbody IK.
class SimbodyKinematics : public control::WholeBodyKinematics {
 public:
  explicit SimbodyKinematics(WholeBodyIk& ik) : ik_(ik) {}
  double solve(const control::IkTargets& targets, int iterations) override;
  std::vector<double> joint_angles() const override { return ik_.joint_angles(); }
  Eigen::Isometry3d base() const override { return to_eigen(ik_.base()); }
  Eigen::Vector3d com_W() const override;
  double mass_kg() const override;

 private:
  WholeBodyIk& ik_;
};

}  // namespace pivotal::sim
