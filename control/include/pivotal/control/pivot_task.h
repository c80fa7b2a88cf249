// The pivot task: an explicit phase machine, with the paper's grip (eq. 1).
//   approach  the hands come from pre_grasp_m outside their side faces to approach_end_m
//             outside, over approach_s;
//   close     each hand moves into its face at close_speed_mps until its filtered wrist
//             force along its pushing direction reaches the grip force (or it is
//             max_squeeze_m deep); from then on an impedance hand (impedance_hand) holds
//             the grip force by eq. (1), its offset added to that depth, and a position
//             hand holds the depth;
//   settle    both hands closed: held until the sequence starts, at
//             approach_s + close_s + settle_s (a fixed time: close_s is the closing budget);
//   sequence  the plan's hand trajectories, tracked by the whole-body IK (the impedance
//             hands' depths along their faces' normals on top), with the CoM held over the
//             soles' midpoint or, with balance, where balance.h puts it;
//   hold      the plan's last pose, for hold_after_s.
// Stepping (the robot's feet) comes with the next issue.
#pragma once

#include <array>
#include <string>

#include "pivotal/control/balance.h"
#include "pivotal/control/controller.h"
#include "pivotal/control/force_filter.h"
#include "pivotal/control/impedance_grip.h"
#include "pivotal/control/kinematics.h"
#include "pivotal/models/planner.h"

namespace pivotal::control {

enum class Phase { Approach = 0, Close = 1, Settle = 2, Sequence = 3, Hold = 4 };
inline constexpr std::size_t kPhaseCount = 5;
const char* to_string(Phase p);

struct PivotTaskOptions {
  double period_s = 0.005;        // control period (scenario control.period_s)
  int force_filter_samples = 20;  // scenario control.force_filter_samples
  double grip_force_N = 25.0;     // scenario grasp.impedance.force_N: the closing stops here
  double settle_s = 1.0;          // scenario simulation.settle_s
  double approach_s = 1.0;
  double close_s = 1.5;           // budget for closing (5 mm + the squeeze at close_speed_mps)
  double pre_grasp_m = 0.03;
  double approach_end_m = 0.005;
  double close_speed_mps = 0.01;
  double max_squeeze_m = 0.01;    // a hand that has not felt its face by then stops here
  double hold_after_s = 1.0;
  // One damped Gauss-Newton step of the IK per control tick: its damping persists across
  // ticks and the targets move under 1 mm per tick, so it tracks them; measured on the paper
  // task, the same trajectory as with 2 steps to 0.03 mm, with 40 % fewer integrator steps
  // (more iterations per tick make the joint commands sharper, not the tracking better).
  int ik_iterations_per_tick = 1;
  // The grip, eq. (1): once a hand has closed, the hands named here hold their grip force
  // by the impedance law (its output added to the closing depth along the face normal);
  // the others hold their closing depth in position (the paper: one hand of each).
  // impedance.force_N is grip_force_N; impedance.period_s is period_s.
  std::array<bool, 2> impedance_hand{true, false};  // [right, left]
  ImpedanceGripOptions impedance;
  // Balance (scenario control.balance): the CoM moves so that the static balancing point
  // from the filtered hand forces stays at the soles' midpoint (balance.h); off, the CoM
  // is held over the midpoint. balance_law.robot_mass_kg is the kinematics' mass.
  bool balance = true;
  BalanceOptions balance_law;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

class PivotTask : public Controller {
 public:
  /// X_WLS, X_WRS: where the soles stand (held there). Throws std::invalid_argument when
  /// the options are not valid.
  PivotTask(const models::Plan& plan, const Eigen::Isometry3d& X_WLS, const Eigen::Isometry3d& X_WRS,
            WholeBodyKinematics& kinematics, const PivotTaskOptions& options);

  /// The ready posture before t = 0 (hands pre_grasp_m outside their faces), solved on
  /// the kinematics; read it back from there.
  void prepare();
  JointCommands step(const Sensors& s) override;
  std::vector<std::string> signal_names() const override;
  std::vector<double> signals() const override;

  double sequence_start_s() const { return t_plan0_; }
  double end_s() const;
  Phase phase() const { return phase_; }
  /// When each phase began (the tick time); NaN for a phase not reached.
  const std::array<double, kPhaseCount>& phase_start_s() const { return phase_start_s_; }
  const std::array<Eigen::Vector3d, 2>& filtered_force_N() const { return filtered_; }

 private:
  void planned(double tau, std::size_t hand, Eigen::Vector3d& p_W, Eigen::Vector3d& n_W) const;
  IkTargets targets_at(double t) const;

  const models::Plan& plan_;
  Eigen::Isometry3d X_WLS_, X_WRS_;
  WholeBodyKinematics& kin_;
  PivotTaskOptions o_;
  double t_plan0_ = 0.0;
  std::array<ForceFilter, 2> filter_;
  std::array<Eigen::Vector3d, 2> filtered_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> depth_m_{};
  std::array<double, 2> closed_depth_m_{};  // where each hand stopped closing
  std::array<ImpedanceGrip, 2> grip_;
  BalanceLaw balance_;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();  // the soles' midpoint, where the balance puts p_s
  Eigen::Vector2d com_ref_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_s_ = Eigen::Vector2d::Zero();  // the controller's balancing point (trace ps_ctrl_*)
  std::array<bool, 2> closed_{false, false};
  std::array<Eigen::Vector3d, 2> p_W_hand_ref_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Phase phase_ = Phase::Approach;
  std::array<double, kPhaseCount> phase_start_s_;
};

}  // namespace pivotal::control
