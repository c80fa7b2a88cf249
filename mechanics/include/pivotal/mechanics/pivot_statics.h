// The statics of an object standing on its pivot vertex alone, held by two hands: the
// floor's point contact takes a force and no moment, so the hands must give the moment of
// the weight about the vertex. The preflight (analysis/preflight.h) models the floor's
// friction and the grip with these; the pivot task (control/pivot_task.h) feeds the same
// forces forward to its laws. Vectors are world-frame and taken from the vertex.
#pragma once

#include <Eigen/Core>

namespace pivotal::mechanics {

/// The moment the hands must give about the vertex for a weight W at r_g: -r_g x (0, 0, -W).
Eigen::Vector3d weight_moment_Nm(const Eigen::Vector3d& r_g, double weight_N);

/// The least-norm net force at the hands' midpoint r that gives the moment m about the
/// vertex, F = (m x r) / |r|^2 (exact where m is perpendicular to r; a part of m along r no
/// force at r gives). Zero where r is.
Eigen::Vector3d net_hand_force_N(const Eigen::Vector3d& m, const Eigen::Vector3d& r);

/// With both hands on eq. (1) their vertical forces take the moment about the object's x
/// axis x_O (the faces' in-plane horizontal) as a couple, and their net force only the rest:
/// m - (m . x_O) x_O, x_O unit.
Eigen::Vector3d both_hands_net_moment_Nm(const Eigen::Vector3d& m, const Eigen::Vector3d& x_O);

}  // namespace pivotal::mechanics
