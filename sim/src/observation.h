// What the simulator knows at a sample, ground truth, world frame: read from the multibody
// state once per control tick (Observer, observer.h), then used three ways, each by its own
// unit: the sensor model turns it into what the robot measures (sensor_model.h), the trace
// recorder writes it (trace_recorder.h), the fall detector judges it (fall_detector.h).
// Plain Eigen (no Simbody type), so that those three are tested without a simulation.
// Arrays over the soles are [left, right]; over the hands [right, left] (control's kRight,
// kLeft).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace pivotal::sim {

struct SoleTruth {
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();  // sole frame origin on the floor
  double yaw_rad = 0.0;
  bool in_contact = false;
  Eigen::Vector3d f_W_N = Eigen::Vector3d::Zero();    // the floor's force on the sole
  Eigen::Vector3d tau_W_Nm = Eigen::Vector3d::Zero(); // its moment about the sole frame's origin
};

struct Observation {
  double t_s = 0.0;
  Eigen::Vector3d p_WCom = Eigen::Vector3d::Zero();  // the robot's CoM
  std::array<SoleTruth, 2> soles;                    // [left, right]
  // The centre of pressure of the sole forces; with no sole force, the soles' midpoint (a
  // trace holds no NaN; lf_contact = rf_contact = 0 say so).
  Eigen::Vector3d p_WCop = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // the base (waist) link
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // its orientation, as Simbody converts it
  double base_tilt_deg = 0.0;                               // from vertical
  Eigen::Vector3d L_WCom = Eigen::Vector3d::Zero();         // angular momentum about the CoM
  std::vector<double> q_rad, v_radps;                       // joints, servo order
  // The object (with_box only).
  bool with_box = false;
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();
  std::array<Eigen::Vector3d, 2> f_H_W_N{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};    // BY each hand ON the object
  std::array<Eigen::Vector3d, 2> p_WH{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};       // its contact point
  std::array<Eigen::Vector3d, 2> tau_H_W_Nm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}; // its couple about that point
  std::array<Eigen::Vector3d, 2> p_WPalm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};    // the hand links' origins
  Eigen::Vector3d f_floor_W_N = Eigen::Vector3d::Zero();  // the floor's force on the object
  Eigen::Vector3d p_WContact = Eigen::Vector3d::Zero();   // its point (force-weighted; airborne, the lowest corner)
  // The high-gain plant: the largest |tau| / effort limit over the joints' implied torques.
  double torque_effort_ratio = 0.0;
};

}  // namespace pivotal::sim
