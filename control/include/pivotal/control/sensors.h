// One control tick of what the robot measures, and what the controller commands back.
// SI units; the frame of each quantity is in its name (W world, B base, H hand, S sole).
// Arrays over the hands and over the feet are indexed [right, left] (kRight, kLeft).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace pivotal::control {

inline constexpr std::size_t kRight = 0;
inline constexpr std::size_t kLeft = 1;

struct Sensors {
  double t_s = 0.0;
  std::vector<double> q_rad;     // joint encoders, servo order
  std::vector<double> v_radps;   // joint velocities, servo order
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // base pose (the robot's state estimate)
  // Wrist force/torque sensors, as read (the plant adds its sensor noise): the force each
  // hand exerts ON the object and the couple about its contact point, world [right, left].
  std::array<Eigen::Vector3d, 2> f_H_W_N{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> tau_H_W_Nm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  // Ankle force/torque sensors: the floor's force on each sole and its moment about the
  // sole frame's origin, world [right, left].
  std::array<Eigen::Vector3d, 2> f_S_W_N{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> tau_S_W_Nm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

struct JointCommands {
  std::vector<double> q_rad;  // joint position references, servo order; empty: hold the last ones
  // The base height the whole-body controller holds, world (NaN: none). The plant's fall
  // detection tells a commanded squat from a collapse by it.
  double base_z_ref_m = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace pivotal::control
