// The robot-box-floor multibody system in Simbody, built from descriptions (a RobotModel,
// the box, contact materials). Internal header (Simbody types).
#pragma once

#include <Simbody.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "contact_force.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/robot_profile.h"
#include "pivotal/models/scenario.h"

namespace pivotal::sim {

using namespace pivotal::models;  // the descriptions (internal header)

// Stiff joint position servos, as on HRP-2's position-controlled joints:
// tau = kp (q_ref - q) + kd (u_ref - u) + g(q), saturated at the joint's effort limit, where
// g(q) cancels the robot's own weight (gravity feedforward: HRP-2's high-ratio geared
// servos hold their posture to well below a millimetre at the hand; without it these
// gains would let the arms sag by several).
class JointServo : public SimTK::Force::Custom::Implementation {
 public:
  struct Joint {
    SimTK::MobilizedBodyIndex body;
    ServoGains gains;
    double effort_Nm = 0.0;  // 0: unlimited
  };
  JointServo(const SimTK::SimbodyMatterSubsystem& matter, std::vector<Joint> joints,
             std::vector<SimTK::MobilizedBodyIndex> robot_bodies, double g)
      : matter_(matter), robot_bodies_(std::move(robot_bodies)), g_(g), joints_(std::move(joints)), q_ref_(joints_.size(), 0.0), u_ref_(joints_.size(), 0.0),
        a_ref_(joints_.size(), 0.0), q_from_(joints_.size(), 0.0), u_from_(joints_.size(), 0.0), a_from_(joints_.size(), 0.0) {}
  /// From time t the reference moves from where it is, at the speed and acceleration it
  /// has, to q over one period on a quintic (a command latency of one period; reference
  /// position, velocity and acceleration continuous, so no jump for the integrator).
  void command(double t, const std::vector<double>& q, double period);
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
  /// Holds q from now on (no motion towards it: the initial posture).
  void hold(const std::vector<double>& q) {
    q_ref_ = q;
    std::fill(u_ref_.begin(), u_ref_.end(), 0.0);
    std::fill(a_ref_.begin(), a_ref_.end(), 0.0);
    period_ = 0.0;
    ++commands_;
  }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Joint j's torque: PD towards the reference (q_r, u_r) from (q, u), less the weight's
  /// generalized force on it (`gravity`, so that it cancels), clamped at the effort limit.
  /// The one law calcForce applies and the torque-servo equations (servo_dynamics.h) use.
  double torque(std::size_t j, double q_r, double q, double u_r, double u, double gravity) const {
    double tau = joints_[j].gains.kp_Nm_per_rad * (q_r - q) + joints_[j].gains.kd_Nms_per_rad * (u_r - u) - gravity;
    const double lim = joints_[j].effort_Nm;
    return lim > 0.0 ? std::clamp(tau, -lim, lim) : tau;
  }
  /// Joint j's reference at time t: angle, speed, acceleration (what the servo tracks; on
  /// the high-gain plant, the joint's prescribed motion).
  void reference(std::size_t j, double t, double& q, double& u, double& a) const { reference(basis(t), j, q, u, a); }
  /// The same for many joints at one time: the time's part computed once.
  struct Basis {
    enum Kind { Held, Quintic, Past } kind = Held;
    double h[6] = {}, d[6] = {}, dd[6] = {};  // Quintic: the Hermite basis, its first and second derivatives
    double dt = 0.0;                          // Past: time beyond the period
    bool on = false;                          // Past: still moving
  };
  Basis basis(double t) const;
  void reference(const Basis& b, std::size_t j, double& q, double& u, double& a) const;
  /// The high-gain plant: the joints follow reference() exactly (World adds a Motion per
  /// joint) and the servo applies no torque.
  void set_prescribed(bool prescribed) { prescribed_ = prescribed; }
  bool prescribed() const { return prescribed_; }
  /// Counts the commands: a reference cached at a time is stale once this changes.
  long commands() const { return commands_; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<SimTK::MobilizedBodyIndex> robot_bodies_;
  double g_;
  std::vector<Joint> joints_;
  std::vector<double> q_ref_, u_ref_;
  std::vector<double> a_ref_;
  std::vector<double> q_from_, u_from_, a_from_;
  double t_from_ = 0.0, period_ = 0.0;
  bool prescribed_ = false;
  long commands_ = 0;
};

struct WorldOptions {
  bool with_robot = true;
  bool with_box = true;
  ContactMaterial sole_floor, box_floor, hand_box;
  double sole_sphere_radius_m = 0.005;   // rubber sole pads at the sole's corners
  double palm_sphere_radius_m = 0.01;    // palm pads, 4 on a 4 cm square
  double palm_pad_half_m = 0.02;
  RobotProfile profile = default_robot_profile();  // the servo gains
  // The high-gain plant (PlantKind::HighGain): every servoed joint follows its reference
  // as prescribed motion instead of the servo's torque.
  bool prescribed_joints = false;
};

/// Contact groups (which sensor sees a contact point).
enum Group : int { kLeftSole = 0, kRightSole = 1, kBoxFloor = 2, kRightHand = 3, kLeftHand = 4 };

class World {
 public:
  World(const RobotModel& robot, const Scenario& scenario, const WorldOptions& options);

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;

  const RobotModel& robot;
  // Per RobotLink: the Simbody body it is on and its frame on that body.
  std::vector<SimTK::MobilizedBodyIndex> link_body;
  std::vector<SimTK::Transform> X_BL;
  std::vector<int> joint_link;  // servoed joints: the RobotLink index of each, servo order
  SimTK::MobilizedBodyIndex base, box;
  ContactForce* contact = nullptr;  // owned by the force subsystem
  JointServo* servo = nullptr;

  /// Ground-frame transform of a link's frame.
  SimTK::Transform link_in_ground(const SimTK::State& s, int link) const;
  /// Sets the robot's joint angles (servo order) and base pose, and the box pose.
  void set_robot(SimTK::State& s, const SimTK::Transform& X_GBase, const std::vector<double>& q) const;
  void set_box(SimTK::State& s, const SimTK::Transform& X_GO) const;
  std::vector<double> joint_angles(const SimTK::State& s) const;
  std::vector<double> joint_speeds(const SimTK::State& s) const;
  /// The high-gain plant's joint Motions released in state s (a kinematics solver's copy:
  /// its joints move where it puts them); nothing to release on the torque-servo plant.
  void release_prescribed(SimTK::State& s) const;
  std::vector<SimTK::Motion> motions;  // the high-gain plant's, servo order
  /// The torque each joint applies to follow its prescribed motion (servo order); the
  /// state realised to Acceleration.
  std::vector<double> prescribed_joint_torques(const SimTK::State& s) const;

  /// The robot's centre of mass in ground (the box, a body of the same system, left out);
  /// the state realised to Position.
  SimTK::Vec3 robot_com(const SimTK::State& s) const;
  /// The robot's mass (the box left out); the state realised to Instance.
  double robot_mass_kg(const SimTK::State& s) const;
  /// Per generalized speed, the time over which an error in it moves a position
  /// (StepperOptions::u_time_scales_s): at most t_max_s, and for a servoed joint its
  /// velocity's relaxation time M_jj / kd (world.cpp argues it); the state realised to Position.
  std::vector<double> velocity_error_time_scales(const SimTK::State& s, double t_max_s) const;

 private:
  void build_robot(const WorldOptions& o);
  void build_box(const Scenario& sc);
};

SimTK::Rotation rotation(const Eigen::Matrix3d& R);
SimTK::Transform transform(const Eigen::Isometry3d& X);
SimTK::MassProperties box_mass_properties(const BoxObject& box);
/// The box's eight corner spheres: radius b.corner_radius_m at models::corner_centre_O.
void add_box_corners(ContactForce& contact, SimTK::MobilizedBodyIndex box, const BoxObject& b, int material, int group);

}  // namespace pivotal::sim
