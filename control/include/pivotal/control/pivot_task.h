// The pivot task: an explicit phase machine, with the paper's grip (eq. 1).
//   approach  the hands come from pre_grasp_m outside their side faces to approach_end_m
//             outside, over approach_s;
//   close     each hand moves into its face at close_speed_mps until its filtered wrist
//             force along its pushing direction reaches the grip force (or it is
//             max_squeeze_m deep); from then on an impedance hand (impedance_hand) holds
//             the grip force by eq. (1), its offset added to that depth, and a position
//             hand holds the depth (one that stopped at max_squeeze_m on its face short of
//             the grip closes on towards it until the sequence: settle_admittance_m_per_Ns);
//   settle    both hands closed: held until the sequence starts, at
//             approach_s + close_s + settle_s (a fixed time: close_s is the closing budget);
//   sequence  the plan's hand trajectories, tracked by the whole-body IK (the impedance
//             hands' depths along their faces' normals on top, and each hand's offset
//             towards its static share: hand_share_m_per_Ns, vertical, with one impedance
//             hand; hand_share_tangential_m_per_Ns, along the faces, in either mode),
//             with the CoM held over the soles' midpoint or, with balance, where balance.h
//             puts it;
//   step      at each of the plan's robot steps (models::RobotStepEvent: the object has
//             moved D since the robot last stepped), with stepping on: the plan's clock
//             stops (the hands stay on their contact points, the grip law runs on) and the
//             robot steps by step_length_m toward the object's motion, one foot then the
//             other, the leading foot alternating from one step to the next (the paper's
//             Fig. 11: the CoM onto the right foot, the left foot forward, then the same
//             for the right). The CoM follows the paper's resolved momentum law (Kajita et
//             al. 2003), P = k M (p~ - p), towards waypoints over the stance foot: p~ moves
//             on the quintic step profile over step_shift_s, and the reference p obeys
//             p' = k (p~ - p). Whole-body IK does not put its CoM where it is asked (the
//             hands and the posture pull it: 25-50 mm on the paper task), so the IK target
//             carries an integral of the IK's own CoM error (kinematic, no dynamics in that
//             loop): the CoM moves by the waypoints' offsets from where it stood;
//   hold      the plan's last pose, for hold_after_s (the hands still giving way along
//             their faces: the box stands on its face there).
// Each law is a value type of pivot_laws.h (the grip hand, the lift guard, the step
// admittance, the hands' share, the IK CoM integral, the step sequencer, the phase machine) and balance.h's
// BalanceLaw, tested alone there; PivotTask composes them over one state, in one order per
// tick: filter the wrist forces, the grip, the phase, a step's start or end, the CoM
// reference (the step sequencer's, or the balance's), the lift guard, the admittances (the
// step's, the hands' share), the IK.
// The scenario's keys become its options in one place, pivot_task_options().
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "pivotal/control/balance.h"
#include "pivotal/control/controller.h"
#include "pivotal/control/force_filter.h"
#include "pivotal/control/impedance_grip.h"
#include "pivotal/control/kinematics.h"
#include "pivotal/control/pivot_laws.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"

namespace pivotal::control {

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
  double max_squeeze_m = 0.01;    // a hand that has not reached the grip by then stops here
  // A position hand that stops at max_squeeze_m short of the grip (its arm and the palm,
  // ~6e3 N/m along the face's normal in the simulation: 62 N at 10 mm, need more depth for
  // a larger grip: the family's six boxes over 60 N) keeps closing
  // through the settle, along its normal towards the grip force, and holds that depth from
  // the sequence's start (GripHand). Measured without it on box_13 (a 148 N grip): the
  // position hand stopped at 10 mm with 62 N, the impedance hand pushed on to 148 N, and the
  // box stood pushed sideways by 33 N onto the floor's friction until the incline turned the
  // imbalance round (-29 N): p_s swung 46 mm across in 0.3 s, 60 mm from the soles' centre
  // at the 99th percentile; with it, 1.4 N at the sequence's start and 43 mm (5e-4: 46 mm;
  // 2e-3: 41 mm). Loop: the ~6e3 N/m times the gain, 6 /s, against the filter's 47.5 ms
  // (0.29 rad): settled within the 1 s settle. A hand that closes at the grip (every grip
  // up to ~60 N: the paper's) is not moved. 0: off.
  double settle_admittance_m_per_Ns = 1.0e-3;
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
  // Stepping (scenario pivot.stepping, pivot.step_threshold_m): at each of the plan's
  // robot steps, each foot moves step_length_m along the object's motion since the last.
  bool stepping = false;
  double step_length_m = 0.05;    // D
  // The CoM from the soles' middle onto a foot (quintic; foot to foot takes sqrt 2 longer):
  // the ZMP leads the CoM by z a / g, 5.77 d z / (g T^2) at the profile's peak, 24 mm for
  // d = 0.095 m, z = 0.8 m, T = 1.4 s (the sole's half-width is 69 mm).
  double step_shift_s = 1.4;
  double step_swing_s = 1.0;      // a foot's lift, travel and set-down
  double step_height_m = 0.03;    // the swing foot's clearance at mid-swing
  double rmc_gain_per_s = 20.0;   // k in P = k M (p~ - p): 50 ms behind the waypoints' profile
  double ik_com_integral_s = 0.05;  // the IK CoM error's integral time (kinematic loop, one GN step per tick)
  double ik_com_max_correction_m = 0.1;
  // With balance, the same correction on the balance's CoM reference, slower than the
  // balance's own loop (balance.h): it starts from the IK's standing error (25 mm) at t = 0.
  // Measured on the paper task: 3 s holds p_s within 13.5 mm of the centre; without it
  // (the balance's integral alone) 25 mm.
  double balance_ik_com_integral_s = 3.0;
  // The balance's feed-forward from the plan (BalanceLaw::step's planned shift): the
  // balancing point's shift by the hands' net force in the grip mode's statics where the
  // object stands on its pivot vertex alone (static_hand_force_N: the preflight's models;
  // 0 on more than the vertex), at the hands' targets, low-passed over this time (balance.h
  // gives the response it makes). Why: the balance's own 1 s low-pass lags the push an
  // incline brings in 0.3 s. Measured on box_13 (one hand on eq. 1; its push across the
  // faces 1 -> -35 N as it leaves its face): p_s 43 -> 38.5 mm from the soles' centre at
  // the 99th percentile. 0.5-2 s: the family's verdicts the same, box_13 37-39 mm; 0.35 s:
  // 40.4 mm; 0.2 s: boxes 06 and 13 slid 1.1-1.4 mm. The stepping run (at its cones for a
  // few samples whatever the setting) holds at 0.5, 1.5 and 2 s, not at 0.2, 0.35, 0.7 or
  // 1 s. 0: off.
  double balance_planned_feedforward_s = 1.5;
  // The floor carries the object (its weight on the pivot vertex, as the plan and eqs. 2-3
  // assume): when the wrist sensors say the hands carry more than (1 - min_floor_share) of
  // its weight (object_weight_N, the scenario's), both hands are lowered together at
  // lift_guard_gain per newton of excess; below, they return to their targets over
  // lift_guard_return_s. Why: the hands' height is set by the arms' compliance to within
  // a centimetre, and against a floor the vertical load sharing is ill-conditioned (the
  // hands' vertical stiffness, ~1e4 N/m, takes the whole weight of a 3 kg box for 3 mm):
  // after a step the hands were measured carrying all of it, the vertex off the floor.
  // Loop: the hands' vertical stiffness k times the gain, 1e4 x 1e-3 = 10 /s, against the
  // 20-sample filter's 47.5 ms delay (0.48 rad there): phase margin ~60 deg. 0: off.
  double object_weight_N = 0.0;
  double min_floor_share = 0.5;
  double lift_guard_gain_m_per_Ns = 1.0e-3;
  double lift_guard_return_s = 2.0;
  double lift_guard_max_m = 0.03;
  // While the robot steps the object stands still, and each hand is compliant along the
  // vertical: its height follows its vertical force's change since the step began
  // (admittance, the same gain as the lift guard's), so that the body's motion under the
  // fixed hand targets does not load the faces tangentially past their friction (measured
  // without it: 15-27 N up and down on a 25 N grip, at the cone). After the step the
  // offsets return over lift_guard_return_s.
  double step_admittance_m_per_Ns = 1.0e-3;
  // While a hand closes on its face (from the approach's end until it holds the grip
  // force) it is compliant along the vertical the same way, towards no vertical force, and
  // keeps the height it reached (GripHand, pivot_laws.h): the arm's sag changes as the hand
  // moves in, and a palm that drags its face under a few newtons of normal force is at its
  // friction cone (measured on a 5 kg box at palm friction 0.6: the palm 0.3 mm up while
  // closing, 2.9 N up at 5 N normal, at its cone for 35 ms; returning the offset after the
  // closing lifted a 3 kg box off its floor friction in the first incline). Loop: the palm's
  // tangential stiffness on the face (~1e4 N/m) times the gain, 10 /s, the lift guard's
  // margin against the filter's delay. 0: off.
  double close_admittance_m_per_Ns = 1.0e-3;
  // Through the sequence and the hold each hand carries what the plan's statics give it (HandShare,
  // pivot_laws.h), not what the arms' sag and the floor's and the palms' compliance leave.
  // With one hand on eq. (1), while the object stands on its pivot vertex alone, each hand
  // is compliant along the vertical towards its vertical force there (static_hand_lift_N:
  // the preflight's one-hand floor model; hand_share_m_per_Ns). Measured without it on a
  // 3 kg box (the family's box_02): the hand over the vertex carried 12.8 N against the
  // model's 1.5 N, the floor's normal force 17 N of 29 N, at its friction cone for 0.45 s.
  // Loop: the hands' vertical stiffness (~1e4 N/m) times the gain, 20 /s, against the
  // 20-sample filter's 47.5 ms delay (0.95 rad there): phase margin ~35 deg; at 1e-3
  // box_02's floor still reached its cone. Off with both hands on eq. (1): their vertical
  // couple takes the roll moment (the preflight's both-hands model), and the same law
  // towards that model's shares slid boxes 04 and 06 by 7-8 mm. Each hand's own vertical
  // force, the squeeze's vertical part on a tilted face included, goes to its share, so the
  // law also takes out the squeeze's vertical couple (2.6 N a hand on box_02 at 5 deg).
  // Measured instead: the squeeze's part kept (targets F_z / 2 + (f . n) n_z), 13 of 16
  // boxes hold and the stepping run lifts the box for 25 ms; the mean alone regulated
  // (the couple left to the arms), 14 of 16 hold and the stepping run's floor reaches its
  // cone for 0.1 s.
  // In either mode, while the object stands on more than its vertex (a face, an edge: the
  // floor holds it), each hand is compliant along its face's horizontal tangent towards no
  // force (hand_share_tangential_m_per_Ns). Measured without it: an 11 kg box (box_13),
  // back on its face after an incline, pushed forward by 29 N and tipped onto its far
  // edge, its next pivot vertex starting 4 mm off. Its gain: 5e-4, 5 /s on the palms'
  // ~1e4 N/m tangential stiffness, so that the plan's own motion of the hands while the box
  // lands is mostly kept: at 2e-3 the family's boxes ended 3-12 mm short of the plan and
  // box_13 still slid 1.2 mm; at 4e-3 (with 2e-3 vertical) the ripple check failed on 3 boxes (the filter's
  // delay). The cost at 5e-4: the boxes end 1-15 mm from the plan's displacement (0.2-7 mm
  // without; the check allows 3 cm), the paper box 0.1 mm.
  // Both held while the robot steps (the step admittance's turn). object_size_m (the box's)
  // gives the vertices; 0 there, or zero gains: off.
  double hand_share_m_per_Ns = 2.0e-3;
  double hand_share_tangential_m_per_Ns = 5.0e-4;
  // The vertical part's bound. The law moves a few newtons from one hand to the other or
  // to the floor, on the hands' ~1e4 N/m: a few millimetres (at most 6.6 mm on the family's
  // one-hand boxes). A hand whose force does not follow its height winds the integral up:
  // with the vertex fixed and the other hand held in position, the object turns about the
  // line between them as the hand moves, and the moment of its weight about that line, not
  // the hand's height, sets the hand's force. Measured on box_13 (11 kg, its left hand on
  // eq. 1) at the old bound (the lift guard's 3 cm): the left hand went 23.7 mm down with
  // its force unchanged, the object inclined 1.0 deg of the plan's 4.2 (roll), landed 0.5 s
  // early and was pushed 46 N along the floor, p_s 78 mm from the soles' centre at the 99th
  // percentile. 8 mm: 3.3 deg of 4.2, 60 mm; 6 mm: 60 mm; 12 mm: 66 mm; the family's 14
  // of 16 and the stepping run unchanged at each.
  double hand_share_max_vertical_m = 0.008;
  Eigen::Vector3d object_size_m = Eigen::Vector3d::Zero();
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

/// The one place the scenario's keys become the task's options (the grip, the balance,
/// the stepping, the object's weight for the lift guard; every other option its default).
/// The scenario loader has checked each key's range; the task's constructor checks the
/// whole (PivotTaskOptions::validate).
PivotTaskOptions pivot_task_options(const models::Scenario& scenario);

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
  std::vector<Signal> outputs() const override;

  double sequence_start_s() const { return t_plan0_; }
  double end_s() const;
  /// The plan's clock in the run's (the steps' pauses).
  const models::PlanTimeline& timeline() const { return timeline_; }
  /// Each planned foot step: which foot, when (run time), from and to (world).
  const std::vector<models::FootStep>& foot_steps() const { return foot_steps_; }
  Phase phase() const { return phase_; }
  /// When each phase began (the tick time); NaN for a phase not reached.
  const std::array<double, kPhaseCount>& phase_start_s() const { return phase_start_s_; }
  const std::array<Eigen::Vector3d, 2>& filtered_force_N() const { return filtered_; }

 private:
  void planned(double tau, std::size_t hand, Eigen::Vector3d& p_W, Eigen::Vector3d& n_W) const;
  std::size_t plan_sample_at(double t) const;
  IkTargets targets_at(double t) const;

  const models::Plan& plan_;
  Eigen::Isometry3d X_WLS_, X_WRS_;  // the soles' targets (moved by the steps)
  WholeBodyKinematics& kin_;
  PivotTaskOptions o_;
  double t_plan0_ = 0.0;
  models::PlanTimeline timeline_;
  std::vector<models::FootStep> foot_steps_;
  // The task's state: the laws (pivot_laws.h), each a value, and what they share.
  std::array<ForceFilter, 2> filter_;
  std::array<Eigen::Vector3d, 2> filtered_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<GripHand, 2> hands_;
  BalanceLaw balance_;
  IkComIntegral ik_com_;
  LiftGuard lift_;
  StepAdmittance step_admittance_;
  HandShare share_;
  bool share_enabled_ = false;
  std::vector<std::array<double, 2>> share_N_;  // static_hand_lift_N at each plan sample
  std::vector<char> share_on_vertex_;           // the object on its pivot vertex alone there
  std::vector<Eigen::Vector3d> plan_F_N_;       // static_hand_force_N at each plan sample (0 on more than the vertex)
  Eigen::Vector2d planned_shift_ = Eigen::Vector2d::Zero();  // the balance's planned feed-forward D_p
  StepSequencer steps_;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();  // the soles' midpoint, where the balance puts p_s
  Eigen::Vector2d com_ref_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_s_ = Eigen::Vector2d::Zero();  // the controller's balancing point (trace ps_ctrl_*)
  std::array<Eigen::Vector3d, 2> p_W_hand_ref_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Phase phase_ = Phase::Approach;
  std::array<double, kPhaseCount> phase_start_s_;
  double t_next_s_ = 0.0;                                        // the time the last step's commands are for
  Eigen::Vector2d after_step_offset_ = Eigen::Vector2d::Zero();  // com_ref - nominal as the last step ended
  double t_step_end_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace pivotal::control
