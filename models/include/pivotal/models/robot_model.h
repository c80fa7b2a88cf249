// A humanoid's description, loaded from URDF (urdfdom): the kinematic tree with masses,
// inertias and joint limits, and the frames Pivotal needs (soles, palm contact points,
// wrist and ankle force/torque sensors). Immutable after loading; no Simbody types.
//
// The frame contract any URDF must meet (models/robots/README.md): links named
// r_sole, l_sole (sole-bottom centre, x forward, z up, with a <collision><box> whose x
// and y sizes are the sole), r_hand_contact, l_hand_contact (palm centre, z along the
// palm's outward normal), r_wrist_ft, l_wrist_ft, r_ankle_ft, l_ankle_ft; one root link;
// revolute, continuous or fixed joints.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

namespace pivotal::models {

/// A link's visual shape as its URDF gives it (for the report's 3D replay; the simulation
/// uses the inertias and the documented frames, never these).
struct RobotVisual {
  enum class Shape { Box, Cylinder, Sphere, Mesh } shape = Shape::Box;
  Eigen::Isometry3d X_LV = Eigen::Isometry3d::Identity();  // in the link's frame
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();          // box
  double radius_m = 0.0, length_m = 0.0;                     // cylinder (along z), sphere
  std::string filename;                                      // mesh
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();           // mesh
};

struct RobotLink {
  std::string name;
  int parent = -1;                      // index of the parent link; -1 for the root
  std::string joint;                    // the joint from the parent
  enum class Joint { Root, Fixed, Revolute } type = Joint::Root;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link's frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit, in the joint frame
  double lower_rad = 0.0, upper_rad = 0.0, effort_Nm = 0.0, velocity_radps = 0.0;
  double mass_kg = 0.0;
  Eigen::Vector3d com_L = Eigen::Vector3d::Zero();          // in the link's frame
  Eigen::Matrix3d inertia_com_L = Eigen::Matrix3d::Zero();  // about the CoM, link frame axes
  std::vector<RobotVisual> visuals;
};

// The most links a robot description may have: a humanoid has 30-60 (the built-in HRP-2
// class model 39), and every link costs the simulation, the IK and the report's replay
// work per step. A description beyond it is refused (exit 2) before anything walks it.
inline constexpr std::size_t kMaxRobotLinks = 1000;
// The largest robot description read: a humanoid's URDF is 20-200 kB (the built-in one
// 40 kB; 1000 links of it about 1 MB), meshes being separate files.
inline constexpr std::size_t kMaxRobotDescriptionBytes = 8u << 20;
// The heaviest robot accepted: humanoids weigh 30-300 kg (HRP-2 58 kg); beyond this a
// description is in the wrong unit or not a humanoid's.
inline constexpr double kMaxRobotMass_kg = 1000.0;

struct RobotModel {
  std::string name;
  std::string source;
  std::vector<RobotLink> links;  // parents before children; links[0] is the root
  // Indices into links of the documented frames.
  int r_sole = -1, l_sole = -1, r_hand = -1, l_hand = -1;
  int r_wrist_ft = -1, l_wrist_ft = -1, r_ankle_ft = -1, l_ankle_ft = -1;
  Eigen::Vector2d sole_size_m = Eigen::Vector2d::Zero();
  double mass_kg = 0.0;
  double height_m = 0.0;  // a figure of the built-in model, informative only (0 when unknown)

  int find(const std::string& link) const;
  /// Pose of every link in the root frame at q = 0 (FK of the zero pose).
  std::vector<Eigen::Isometry3d> zero_pose_X_RL() const;
  /// Revolute joints, in link order.
  std::vector<int> actuated() const;
};

/// An oriented box: centre, axes (columns of R) and half-extents, world frame.
struct OrientedBox {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();
};
/// Whether two oriented boxes share a volume (separating-axis test over the 15 axes of
/// two boxes: Gottschalk et al. 1996, Ericson, Real-Time Collision Detection §4.4.1);
/// boxes that only touch do not.
bool boxes_overlap(const OrientedBox& a, const OrientedBox& b);

/// The robot's shapes as boxes in the world, standing in posture `q_rad` (joint name to
/// angle; a joint not named at 0) with the soles' midpoint at the world origin on the floor:
/// each visual box as it is, a cylinder or a sphere as the box around it (meshes are not
/// known here and left out). Each with the name of its link.
struct RobotShape {
  std::string link;
  OrientedBox box_W;
  bool arm = false;  // on one arm only: the link leads to one hand and not the other (or hangs off such a link)
};
std::vector<RobotShape> robot_boxes_W(const RobotModel& robot, const std::map<std::string, double>& q_rad);

/// Parses URDF text; throws InputError naming `source` and what is missing or wrong.
RobotModel parse_robot_urdf(const std::string& urdf_text, const std::string& source);
RobotModel load_robot_urdf(const std::string& path);
/// The built-in HRP-2-class model (models/robots/hrp2_like.urdf, compiled in).
const RobotModel& builtin_robot();

/// The largest torque a joint took over a run (the high-gain plant's, which its prescribed
/// motion implied), against the joint's URDF effort limit.
struct ImpliedTorque {
  std::string joint;        // the URDF's name
  double effort_Nm = 0.0;   // the URDF's effort limit (0: none given)
  double max_abs_Nm = 0.0;  // the largest |tau| over the recorded samples
  double at_max_Nm = 0.0;   // tau (signed) there
  double t_s = 0.0;         // when
  /// max_abs_Nm / effort_Nm; 0 without a limit.
  double ratio() const { return effort_Nm > 0.0 ? max_abs_Nm / effort_Nm : 0.0; }
};

/// The joint whose largest torque is the largest share of its limit (joints without a
/// limit left out); nullptr when no joint has one.
const ImpliedTorque* largest_effort_ratio(const std::vector<ImpliedTorque>& torques);

}  // namespace pivotal::models
