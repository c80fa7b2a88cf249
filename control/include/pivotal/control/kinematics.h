// Whole-body kinematics as the controllers see it: targets in, joint angles and the
// base pose out. The simulation implements it (Jacobians from Simbody); a test can with
// a closed form.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace pivotal::control {

struct IkTargets {
  Eigen::Isometry3d X_WLS = Eigen::Isometry3d::Identity();  // left sole (it stays put)
  Eigen::Isometry3d X_WRS = Eigen::Isometry3d::Identity();  // right sole
  Eigen::Vector3d p_WRH = Eigen::Vector3d::Zero();           // right palm contact point
  Eigen::Vector3d p_WLH = Eigen::Vector3d::Zero();           // left palm contact point
  Eigen::Vector3d n_RH_W = Eigen::Vector3d::UnitX();         // direction the right palm pushes (unit)
  Eigen::Vector3d n_LH_W = Eigen::Vector3d::UnitX();         // direction the left palm pushes (unit)
  Eigen::Vector2d p_WCom_xy = Eigen::Vector2d::Zero();       // where the robot's CoM goes on the floor
  bool hands = true;                                         // track the hands (else hold the posture)
};

class WholeBodyKinematics {
 public:
  virtual ~WholeBodyKinematics() = default;
  /// Iterates from the last solution towards the targets; returns the weighted residual.
  virtual double solve(const IkTargets& targets, int iterations) = 0;
  virtual std::vector<double> joint_angles() const = 0;  // servo order
  virtual Eigen::Isometry3d base() const = 0;            // X_WB of the last solution
  virtual Eigen::Vector3d com_W() const = 0;             // the robot's CoM in the last solution (its model)
  virtual double mass_kg() const = 0;                    // the robot's mass (its model)
};

}  // namespace pivotal::control
