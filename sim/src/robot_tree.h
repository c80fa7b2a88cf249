// The robot's kinematic tree as plain Eigen data, read once from the Simbody World: per
// mobilized body its parent, its pin's frames and its mass properties. What the high-gain
// plant's reduced equations (reduced_dynamics.h) and the whole-body IK (ik.h) evaluate
// many times per control tick without realising the Simbody system. Internal header.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "world.h"

namespace pivotal::sim {

class RobotTree {
 public:
  struct Link {
    int parent = -1;  // index in links(); -1: the base (a free body, the first link)
    int joint = -1;   // servo order; -1: the base
    SimTK::MobilizedBodyIndex body;
    // The pin: its fixed frame F on the parent (R_PF, p_PF), and the body's frame in its
    // moving frame M (R_MB, p_MB); it turns M about F's z by the joint angle.
    Eigen::Matrix3d R_PF = Eigen::Matrix3d::Identity(), R_MB = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p_PF = Eigen::Vector3d::Zero(), p_MB = Eigen::Vector3d::Zero();
    double mass_kg = 0.0;
    Eigen::Vector3d com_B = Eigen::Vector3d::Zero();
    Eigen::Matrix3d I_com_B = Eigen::Matrix3d::Zero();  // about the CoM, body frame
  };
  /// A link's pose in ground and its pin's axis and point (ground); the base's axis unused.
  struct Pose {
    Eigen::Matrix3d R;
    Eigen::Vector3d p, axis, joint;
  };
  explicit RobotTree(const World& world);
  const std::vector<Link>& links() const { return links_; }
  /// links() index of a mobilized body; -1 if not the robot's.
  int link_of(SimTK::MobilizedBodyIndex b) const {
    return b.isValid() && b < static_cast<int>(link_of_body_.size()) ? link_of_body_[b] : -1;
  }
  double mass_kg() const { return mass_kg_; }
  /// The poses of every link for the base at (R0, p0) and joint angles q (servo order).
  void forward(const Eigen::Matrix3d& R0, const Eigen::Vector3d& p0, const double* q, std::vector<Pose>& out) const;
  /// One pin: the child's frame and the pin's axis from the parent's pose and the angle.
  static void pin(const Link& l, const Eigen::Matrix3d& R_P, const Eigen::Vector3d& p_P, double q, Pose& out);

 private:
  std::vector<Link> links_;
  std::vector<int> link_of_body_;
  double mass_kg_ = 0.0;
};

}  // namespace pivotal::sim
