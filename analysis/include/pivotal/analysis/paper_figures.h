// The paper's figures beside a simulated run's (summary.json "paper", the report's table):
// each with the definition used, so that a user sees what is compared with what.
//   Fig. 8 / text: the object displaced 0.073 m in x (OpenHRP), ~0.06 m on HRP-2; the plan's
//     rigid-contact figure is 0.0906 m. The simulated difference from the plan is taken
//     apart step by step, exactly (rigid-body identity): the pivot vertex is a point of the
//     object, so over step k, with R_k the object's rotation over the step, c its CoM and v
//     the pivot vertex at the step's start,
//       c_end - c_start = (R_k - I)(c_start - v_start) + (v_end - v_start).
//     Against the plan's (R_k^p, c^p, v^p) the difference splits into
//       rotation:    (R_k - R_k^p)(c_start - v_start)    the hands turned the box otherwise
//       start pose:  (R_k^p - I)((c - v)_start - (c^p - v^p)_start)   what earlier steps left
//       vertex:      (v_end - v_start) - (v^p_end - v^p_start)          drift on the floor
//     plus the motion outside the steps (closing, settling, holding). They sum to the
//     difference up to the plan's and the trace's sampling. The rotation term's causes are
//     measured beside it: each hand's drift on its face (object frame) and each step's
//     rotation angle against the plan's.
//   Fig. 9: both grip forces stabilise around f_d = 25 N at the start and decrease during
//     the manipulation: the settled force (mean over the last 0.5 s before the sequence),
//     its least and largest during the sequence, after it (the hold's mean).
//   Fig. 10: with balance the waist shifts 0.015 m along x and p_s stays at the soles'
//     centre; without it p_s "would keep increasing" until the robot falls.
//   Eqs. 4-5: the balancing point, derived and as printed, against the simulated CoP.
//   Stepping: the robot steps 50 mm forward after the manipulation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::analysis {

// The paper's figures themselves (0.073 m, 0.06 m, the waist's -0.015 m) are in one place,
// models/references/paper_figures.yaml (models::paper_figure); its D = 50 mm is the paper
// scenario's pivot.step_threshold_m.
// The settled grip: the mean over this long before the sequence starts.
inline constexpr double kSettledWindow_s = 0.5;
// The quasi-static window for p_s against the CoP: the last 0.9 s of the settle phase (the
// hands closed and still).
inline constexpr double kQuasiStaticWindow_s = 0.9;

struct StepAttribution {
  int step = 0;
  std::string type;
  Eigen::Vector2d simulated_m = Eigen::Vector2d::Zero(), planned_m = Eigen::Vector2d::Zero();  // CoM on the floor over the step
  Eigen::Vector2d rotation_m = Eigen::Vector2d::Zero(), start_pose_m = Eigen::Vector2d::Zero(),
                  vertex_m = Eigen::Vector2d::Zero();
  double rotation_deg = 0.0, planned_rotation_deg = 0.0;  // the object's rotation angle over the step
};

struct DisplacementAttribution {
  Eigen::Vector2d simulated_m = Eigen::Vector2d::Zero(), planned_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d rotation_m = Eigen::Vector2d::Zero(), start_pose_m = Eigen::Vector2d::Zero(),
                  vertex_m = Eigen::Vector2d::Zero(), outside_steps_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d unexplained_m = Eigen::Vector2d::Zero();  // difference - the four (sampling)
  std::array<double, 2> hand_slip_on_face_m{};               // right, left: largest drift in O during the sequence
  bool hand_slip_from_palm_frames = false;                   // else from the hands' centres of pressure
  std::vector<StepAttribution> steps;
};

struct GripFigures {
  std::array<double, 2> settled_N{}, min_N{}, max_N{}, mean_N{}, after_N{};  // right, left
};

struct PaperFigures {
  bool valid = false;  // the trace holds the pose, the hands and the soles
  std::string why_not;
  DisplacementAttribution displacement;
  GripFigures grip;
  double grip_desired_N = 0.0;
  // Fig. 10: p_s along x relative to the soles' centre, at the sequence's start and its
  // largest during it; the waist's x shift (signed extreme from the sequence's start).
  double ps_x_at_start_m = 0.0, ps_x_max_m = 0.0, ps_x_mean_m = 0.0;
  double waist_shift_x_m = 0.0;
  // Eqs. 4-5 against the simulated CoP.
  double quasi_static_derived_max_m = 0.0, quasi_static_printed_max_m = 0.0;
  double sequence_derived_rms_m = 0.0, sequence_printed_rms_m = 0.0;
  // Per phase of the trace's `phase` column (when it has one): the static (derived) and
  // the dynamic balancing point (with the CoM's acceleration) against the simulated CoP.
  struct PhaseBalance {
    std::string phase;
    std::size_t samples = 0;
    double static_rms_m = 0.0, static_max_m = 0.0, dynamic_rms_m = 0.0, dynamic_max_m = 0.0;
  };
  std::vector<PhaseBalance> by_phase;
  // Fig. 8's analogue, per trace row: the object's CoM on the floor relative to where it
  // started, simulated and planned (the plan at t - sequence_start_s, held before and after).
  std::vector<Eigen::Vector2d> simulated_com_m, planned_com_m;
  // The object's heading from where it started (deg, unwrapped), simulated and planned.
  std::vector<double> simulated_yaw_deg, planned_yaw_deg;
  // Each hand's drift on its face from where it was at the sequence's start, per trace row
  // during the sequence (NaN elsewhere): right, left.
  std::array<std::vector<double>, 2> hand_drift_m;
};

/// The first row at or after time t (to within 1 ns); the last row when there is none.
std::size_t row_at(const std::vector<double>& ts, double t);

/// Whether the trace logs both palm frames (rh_palm_*, lh_palm_*).
bool has_palm_frames(const models::Trace& trace);

/// A hand's (0 right, 1 left) largest drift on its face from where it was at row `from`,
/// over the rows from..to that `counted` accepts (every one when empty): its point in the
/// object frame, in the face's plane (x_O, z_O: the side faces are y_O = const). From the
/// palm frames when the trace has both (a hand's centre of pressure also wanders over the
/// palm as the pressure shifts), else from the hands' points; 0 when neither is logged.
/// `series`, when given (one entry per trace row), receives each counted row's drift.
double hand_drift_on_face_m(const models::Trace& trace, const models::ObjectPoseColumns& pose, std::size_t hand,
                            std::size_t from, std::size_t to, const std::function<bool(std::size_t)>& counted = {},
                            std::vector<double>* series = nullptr);

/// The figures of a simulated run (its trace, the plan it tracked, its margins), the
/// plan's clock in the trace's time by timeline (the sequence's start, the steps' pauses;
/// the figures "during the sequence" leave the pauses out).
PaperFigures paper_figures(const models::Scenario& scenario, const models::Plan& plan, const models::Trace& trace,
                           const MarginsSummary& margins, const models::PlanTimeline& timeline);

}  // namespace pivotal::analysis
