// The pivot task's laws, each a value type: its Options, its state and its step, stepped
// once per control period by PivotTask (pivot_task.h), which composes them over one
// copyable state and documents why each gain is what it is. Each law here knows nothing of
// the others, of the plan's geometry or of the kinematics: what it needs comes in as
// numbers, so that it is tested alone against its closed form (tests/control_laws_test.cpp).
//   GripHand       one hand's depth into its face: approach, close to the grip force,
//                  then eq. (1) (impedance) or held (position);
//   LiftGuard      both hands lowered while they carry more than their share of the weight;
//   StepAdmittance each hand vertically compliant while the robot steps;
//   HandShare      each hand compliant towards what the plan's statics give it to carry;
//   IkComIntegral  the integral of the CoM error the whole-body IK leaves;
//   StepSequencer  the soles' and the CoM's targets through a step (the paper's Fig. 11);
//   next_phase     the phase machine.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "pivotal/control/impedance_grip.h"
#include "pivotal/models/planner.h"

namespace pivotal::control {

enum class Phase { Approach = 0, Close = 1, Settle = 2, Sequence = 3, Hold = 4, Step = 5 };
inline constexpr std::size_t kPhaseCount = 6;  // = models::kPhaseNames.size() (pivot_task.cpp checks)
const char* to_string(Phase p);

/// The phase of the period ending at t_next: approach until approach_s; a step while a
/// pause runs (pause >= 0); hold after the sequence's end (run_end_s); the sequence after
/// its start (sequence_start_s); before it, closing until both hands hold, then settling.
Phase next_phase(double t_next_s, int pause, double approach_s, double run_end_s, double sequence_start_s, bool both_closed);

struct GripHandOptions {
  double period_s = 0.005;
  double approach_s = 1.0;
  double pre_grasp_m = 0.03;     // where the hand starts, outside its face
  double approach_end_m = 0.005; // where the approach leaves it
  double close_speed_mps = 0.01;
  double max_squeeze_m = 0.01;   // a hand that has not reached the grip by then stops here
  double grip_force_N = 25.0;    // the closing stops at this normal force
  bool impedance = false;        // once closed: eq. (1) (true) or held in position
  ImpedanceGripOptions impedance_law;  // its force_N is grip_force_N, its period_s period_s
  // While closing, the hand is compliant along the vertical towards no vertical force on its
  // face: dz' = -close_admittance f_z, dz within +-max_dz_m, kept once it holds (0: off).
  double close_admittance_m_per_Ns = 0.0;
  double max_dz_m = 0.03;
  // A position hand that stopped at max_squeeze_m short of the grip force but on its face
  // (at least settle_min_force_N: ten times the 0.5 N wrist noise the family's logs carry;
  // a hand that felt no face stays where it stopped) keeps closing until settle_until_s,
  // along its normal towards the grip: depth' = settle_admittance (grip - f), at most
  // max_settle_depth_m deep; then holds that depth (0: off).
  double settle_admittance_m_per_Ns = 0.0;
  double settle_until_s = 0.0;
  double settle_min_force_N = 5.0;
  double max_settle_depth_m = 0.06;
};

class GripHand {
 public:
  explicit GripHand(const GripHandOptions& o);
  /// One period: the depth of the hand's target past its face (along the face's inward
  /// normal; negative outside) for the period ending at t_next. f_start_N: the filtered
  /// force along the face's normal at the plan's start (what the closing feels); f_now_N:
  /// along its normal now (what eq. (1) regulates once the hand holds).
  /// f_vertical_N: the hand's vertical force on the object (the closing's admittance).
  double step(double t_next_s, double f_start_N, double f_now_N, double f_vertical_N = 0.0);
  double depth_m() const { return depth_m_; }
  /// The hand's height offset the closing left (kept once it holds).
  double dz_m() const { return dz_m_; }
  bool closed() const { return closed_; }

 private:
  GripHandOptions o_;
  ImpedanceGrip law_;
  double depth_m_;
  double closed_depth_m_ = 0.0;  // where the hand stopped closing
  double dz_m_ = 0.0;
  bool closed_ = false;
  bool short_ = false;  // closed at max_squeeze_m on its face, below the grip force
};

struct LiftGuardOptions {
  double period_s = 0.005;
  double object_weight_N = 0.0;
  double min_floor_share = 0.5;
  double gain_m_per_Ns = 1.0e-3;
  double return_s = 2.0;
  double max_m = 0.03;
};

/// dz' = -gain (carried - (1 - share) W) while that is positive, else dz' = -dz / return_s;
/// dz within [-max_m, 0].
class LiftGuard {
 public:
  explicit LiftGuard(const LiftGuardOptions& o) : o_(o) {}
  /// One period with the hands' upward force on the object; returns the hands' lowering.
  double step(double carried_N);
  double dz_m() const { return dz_m_; }

 private:
  LiftGuardOptions o_;
  double dz_m_ = 0.0;
};

struct StepAdmittanceOptions {
  double period_s = 0.005;
  double gain_m_per_Ns = 1.0e-3;
  double return_s = 2.0;
  double max_m = 0.03;
};

/// Per hand [right, left]: while stepping, dz' = -gain (f_z - f_z at the step's start);
/// otherwise dz' = -dz / return_s; each dz within +-max_m.
class StepAdmittance {
 public:
  explicit StepAdmittance(const StepAdmittanceOptions& o) : o_(o) {}
  void begin(const std::array<double, 2>& fz_N) { fz0_N_ = fz_N; }
  void step(bool stepping, const std::array<double, 2>& fz_N);
  const std::array<double, 2>& dz_m() const { return dz_m_; }

 private:
  StepAdmittanceOptions o_;
  std::array<double, 2> dz_m_{};
  std::array<double, 2> fz0_N_{};
};

/// The vertical force each hand [right, left] puts on the object in the plan's statics at
/// one instant, the object on its pivot vertex alone and one hand on eq. (1): r_R, r_L,
/// r_g the hands' points and the centre of mass from the vertex. The hands hold the moment
/// m = -r_g x (0, 0, -weight) about the vertex (the floor's reaction there has none) by
/// their net force, the least-norm one at their midpoint r, F = m x r / |r|^2, shared
/// evenly: each hand F_z / 2 (analysis/preflight.h's one-hand floor model).
/// That net force F itself (world; the hands' force on the object), which the balance
/// takes as its feed-forward (BalanceLaw::step's planned shift). With couple_axis (the
/// object's x axis, unit: both hands on eq. 1) the hands' vertical couple takes the moment
/// about it and F only the rest (the preflight's both-hands model, mechanics/pivot_statics.h).
Eigen::Vector3d static_hand_force_N(const Eigen::Vector3d& r_R, const Eigen::Vector3d& r_L, const Eigen::Vector3d& r_g, double weight_N,
                                    const Eigen::Vector3d* couple_axis = nullptr);
std::array<double, 2> static_hand_lift_N(const Eigen::Vector3d& r_R, const Eigen::Vector3d& r_L, const Eigen::Vector3d& r_g,
                                         double weight_N);

struct HandShareOptions {
  double period_s = 0.005;
  double vertical_gain_m_per_Ns = 2.0e-3;    // 0: the vertical part held
  double tangential_gain_m_per_Ns = 5.0e-4;  // 0: the horizontal part held
  double max_m = 0.03;            // the horizontal part's length at most
  double max_vertical_m = 0.008;  // the vertical part within +-max_vertical_m
};

/// Each hand's [right, left] offset from its target, while active: with the object on its
/// pivot vertex alone, vertical, dz' = -vertical_gain (f_z - wanted_z), its horizontal part
/// held; with it on more (a face, an edge: the floor holds it), along the face's horizontal
/// tangent t, dx' = -tangential_gain (f . t) t, its vertical part held; held while not
/// active. f is the hand's force on the object; the vertical part within +-max_vertical_m,
/// the horizontal part's length at most max_m.
class HandShare {
 public:
  explicit HandShare(const HandShareOptions& o) : o_(o) {}
  void step(bool active, bool on_vertex, const std::array<double, 2>& wanted_z_N, const Eigen::Vector3d& t_W,
            const std::array<Eigen::Vector3d, 2>& f_W_N);
  const std::array<Eigen::Vector3d, 2>& offset_m() const { return offset_m_; }

 private:
  HandShareOptions o_;
  std::array<Eigen::Vector3d, 2> offset_m_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

/// The IK's CoM target for a wanted CoM: the wanted one plus the integral, over
/// integral_s, of the error the IK leaves (wanted - the IK's CoM), each axis within
/// +-max_m. The integral is the law's state, shared by whoever asks for a CoM.
class IkComIntegral {
 public:
  IkComIntegral(double period_s, double max_m) : period_s_(period_s), max_m_(max_m) {}
  Eigen::Vector2d target(const Eigen::Vector2d& wanted, const Eigen::Vector2d& ik_com, double integral_s);
  const Eigen::Vector2d& bias() const { return bias_; }
  void set_bias(const Eigen::Vector2d& b) { bias_ = b; }

 private:
  double period_s_, max_m_;
  Eigen::Vector2d bias_ = Eigen::Vector2d::Zero();
};

struct StepSequencerOptions {
  double period_s = 0.005;
  double shift_s = 1.4;      // the CoM from the soles' middle onto a foot
  double swing_s = 1.0;      // a foot's lift, travel and set-down
  double height_m = 0.03;    // the swing foot's clearance at mid-swing
  double rmc_gain_per_s = 20.0;  // k in P = k M (p~ - p)
};

/// The steps: at each pause of the plan's clock, the CoM onto the right foot, the left foot
/// forward by the pause's displacement, the CoM onto it, the right foot forward, the CoM
/// to the middle (the paper's Fig. 11); the CoM's reference p on p' = k (p~ - p) towards
/// the waypoints p~ (Kajita et al.'s resolved momentum).
class StepSequencer {
 public:
  StepSequencer() = default;
  /// The pauses of `timeline` and the displacement of each (one per pause).
  StepSequencer(const StepSequencerOptions& o, const models::PlanTimeline& timeline, std::vector<Eigen::Vector2d> delta_W);
  /// How long one step's pause lasts: 2 shifts, a foot-to-foot shift (sqrt 2 longer: the
  /// same peak acceleration over twice the distance) and two swings.
  static double pause_s(const StepSequencerOptions& o);
  /// Each foot step of the plan from the soles' start (X_WRS, X_WLS translations).
  std::vector<models::FootStep> foot_steps(const Eigen::Vector3d& p_WRS, const Eigen::Vector3d& p_WLS) const;
  /// A pause begins: the soles where they stand [right, left], the CoM to start the
  /// reference from and the support's centre it stood over.
  void begin(int pause, const std::array<Eigen::Isometry3d, 2>& soles, const Eigen::Vector2d& com_W,
             const Eigen::Vector2d& centre_W);
  /// One period ending at t_next: the soles' targets (only their translations move) and
  /// the CoM reference p.
  Eigen::Vector2d step(double t_next_s, Eigen::Isometry3d& X_WRS, Eigen::Isometry3d& X_WLS);
  int pause() const { return pause_; }
  void end() { pause_ = -1; }

 private:
  StepSequencerOptions o_;
  models::PlanTimeline timeline_;
  std::vector<Eigen::Vector2d> delta_W_;
  int pause_ = -1;
  std::array<Eigen::Isometry3d, 2> soles_{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  Eigen::Vector2d com_W_ = Eigen::Vector2d::Zero(), centre_W_ = Eigen::Vector2d::Zero(), rmc_p_ = Eigen::Vector2d::Zero();
};

}  // namespace pivotal::control
