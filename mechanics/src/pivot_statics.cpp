#include "pivotal/mechanics/pivot_statics.h"

#include <Eigen/Geometry>

namespace pivotal::mechanics {

Eigen::Vector3d weight_moment_Nm(const Eigen::Vector3d& r_g, double weight_N) { return -r_g.cross(Eigen::Vector3d(0.0, 0.0, -weight_N)); }

Eigen::Vector3d net_hand_force_N(const Eigen::Vector3d& m, const Eigen::Vector3d& r) {
  const double r2 = r.squaredNorm();
  return r2 > 0.0 ? Eigen::Vector3d(m.cross(r) / r2) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d both_hands_net_moment_Nm(const Eigen::Vector3d& m, const Eigen::Vector3d& x_O) { return m - m.dot(x_O) * x_O; }

}  // namespace pivotal::mechanics
