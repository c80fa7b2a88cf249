// Element copies between Simbody's small vectors and matrices and Eigen's, for the code
// that reads the Simbody World into Eigen (robot_tree, the equations of motion, the IK,
// the contacts). Internal header (Simbody types).
#pragma once

#include <Simbody.h>

#include <Eigen/Core>

namespace pivotal::sim {

inline Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
inline Eigen::Matrix3d eig(const SimTK::Mat33& m) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m[i][j];
  return out;
}
inline SimTK::Vec3 simtk(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace pivotal::sim
