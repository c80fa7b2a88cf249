// Whole-body inverse kinematics: weighted damped least squares over the free base and
// every joint, its kinematics and Jacobians on the robot's tree in Eigen (robot_tree.h),
// its result in a kinematic copy of the State.
#pragma once

#include <Simbody.h>

#include "pivotal/control/kinematics.h"
#include "pivotal/models/simulation_record.h"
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
  // against them, the waist's uprightness and the posture give way first. Near-hard means
  // far above the CoM's: at the optimum a task's error is the others' pull over its
  // weight, and the CoM's residual (its target out of reach: 3-10 cm on the paper task
  // and the boxes beyond it) at 300 against hands at 1000 left the hands 4-18 mm off their
  // targets on a 12 kg box and 10-25 mm off their heights on a 2.5 kg one, so that the
  // IK's compromise, not the plan, decided how the weight was shared between the hands and
  // the floor (the hands lifted the box, or pushed it down 27 N). At 1e5 the soles stay
  // within 0.05 mm and the hands within ~0.1 mm (1 mm at the worst sample) of their
  // targets; the step fraction below keeps the iteration stable with them (the weights
  // scale the residuals' curvature too: the test pins the map with these weights).
  double soles = 1.0e5, hand_position = 1.0e5, palm_normal = 1.0, com = 300.0, waist_upright = 30.0;
  double damping = 1e-3;   // Levenberg-Marquardt damping on every velocity
  double posture = 1.0;    // pull of the joints towards their nominal angles (1e-2 let the robot squat 20 cm to reach)
  // The fraction f of each Gauss-Newton step taken (closed-loop IK with gain f / T per
  // control period T). Why not the whole step: the controller runs one iteration per tick,
  // so the iteration is a discrete-time system q+ = q + f H_GN^-1 g(q) whose modes are
  // 1 - f mu, mu the eigenvalues of H_GN^-1 H (IkIterationMap). Gauss-Newton leaves out
  // the tasks' residuals times their curvature; where the CoM's target is out of reach its
  // residual r (times its weight 300) outweighs the posture pull (1) in the directions
  // the soles and hands leave free, and mu grows with r: measured on the paper box moved
  // to 0.47 m, the most negative mode 1 - mu went from -0.45 at r = 33 mm to -1.0 at
  // r = 66 mm (about -14 per metre of residual), and past -1 the joint commands flipped
  // from tick to tick (the hand forces chattering at half the control rate, 30 N
  // peak to peak); with the near-hard hands above, the full step flips on the paper task
  // itself (modes to -1.3; -2.0 at 0.48 m). With f = 1/2 a mode is stable for mu < 4:
  // measured, the most negative mode stays above -0.31 over 0.45-0.48 m. The price is a
  // lag of (1/f - 1) T = 5 ms behind the targets, and the null space's slowest mode
  // (mu ~ 0.1, the posture pull) settling in 0.2 s rather than 0.1 s.
  // IkLoop.TheIterationMapPredictsTheFlip (sim_ik_loop_test) pins the onset against the
  // simulation.
  double step_fraction = 0.5;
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

/// The IK's one-iteration map linearised at its current solution (WholeBodyIk::iteration_map):
/// the solver is run one Gauss-Newton step per control tick, so this map is a discrete-time
/// system of its own; it settles only where every eigenvalue of dq+/dq = I - H_GN^-1 H lies
/// inside the unit circle (H_GN the Gauss-Newton matrix, H the cost's true Hessian: they
/// differ by the tasks' residuals times their curvature). An eigenvalue below -1 is a flip:
/// the joint commands alternate from one tick to the next.
struct IkIterationMap {
  double spectral_radius = 0.0;
  double most_negative = 1.0;  // the most negative real eigenvalue (1 when none)
  double cost = 0.0;           // the weighted cost there
  double com_residual_m = 0.0; // |CoM target - CoM|, floor
};

class WholeBodyIk {
 public:
  WholeBodyIk(const World& world, const SimTK::State& model_state, std::vector<double> nominal);
  /// Iterates from the last solution towards the targets; returns the square root of the
  /// weighted cost (posture pull included).
  double solve(const IkTargets& targets, int iterations, const IkWeights& weights = {});
  /// The one-iteration map linearised where the IK stands, for these targets (IkIterationMap).
  IkIterationMap iteration_map(const IkTargets& targets, const IkWeights& weights = {}) const;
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
  struct Linearisation;
};

/// Exact conversions at the boundary (Simbody's Ground is our world W): element copies,
/// no re-orthonormalisation, so that a pose makes the round trip bit for bit.
SimTK::Transform to_simtk(const Eigen::Isometry3d& X);
Eigen::Isometry3d to_eigen(const SimTK::Transform& X);

/// The controllers' kinematics interface on the Simbody IK.
class SimbodyKinematics : public control::WholeBodyKinematics {
 public:
  /// Every map_every_solves-th solve, the iteration map where it ended (IkIterationMap),
  /// stamped with *t_s, into *out: a diagnostic (72 linearisations each), off by default.
  struct Diagnostics {
    int map_every_solves = 0;
    std::vector<models::IkMapSample>* out = nullptr;
    const double* t_s = nullptr;
  };
  explicit SimbodyKinematics(WholeBodyIk& ik) : ik_(ik) {}
  SimbodyKinematics(WholeBodyIk& ik, const IkWeights& weights, const Diagnostics& diagnostics)
      : ik_(ik), weights_(weights), diagnostics_(diagnostics) {}
  double solve(const control::IkTargets& targets, int iterations) override;
  std::vector<double> joint_angles() const override { return ik_.joint_angles(); }
  Eigen::Isometry3d base() const override { return to_eigen(ik_.base()); }
  Eigen::Vector3d com_W() const override;
  double mass_kg() const override;

 private:
  WholeBodyIk& ik_;
  IkWeights weights_;
  Diagnostics diagnostics_;
  long solves_ = 0;
};

}  // namespace pivotal::sim
