// The verdicts on a simulated run (`pivotal simulate`, the simulate stage of `run`): the
// robot stays up, the integration completes, the object ends where planned, each hand
// keeps its grip, the pivot vertex does not slip, and the margins' checks of the same
// trace (compute_margins: the very checks `pivotal margins trace.csv` gives). reports/
// renders them; app/ exits on them.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/paper_figures.h"
#include "pivotal/models/check.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/simulation_record.h"
#include "pivotal/models/trace.h"

namespace pivotal::analysis {

/// The robot's steps as the trace shows them (a foot step's sole from the trace's lf_*/rf_*
/// columns, the hands on their faces from the palm frames or the hands' points).
struct SteppingFigures {
  struct Step {
    std::string foot;
    double t_start_s = 0.0, t_end_s = 0.0;
    Eigen::Vector2d planned_m = Eigen::Vector2d::Zero(), simulated_m = Eigen::Vector2d::Zero();  // sole on the floor, end - start
    double placement_error_m = 0.0;  // |where the sole ended - where it was sent|, on the floor
    double min_swing_fz_N = 0.0;      // the swing sole's least floor force mid-swing (0: it lifted)
  };
  std::vector<Step> steps;
  double max_placement_error_m = 0.0;
  std::array<double, 2> hand_drift_on_face_m{};  // right, left: largest drift in O over the steps' pauses
  double min_margin_m = std::numeric_limits<double>::quiet_NaN();  // the least stability margin while stepping
  double time_stepping_s = 0.0;
};

/// What a simulated run amounts to, from its trace (m: the margins of that trace).
struct SimulateFigures {
  Eigen::Vector2d displacement_m = Eigen::Vector2d::Zero();          // object CoM on the floor, end - start
  Eigen::Vector2d planned_displacement_m = Eigen::Vector2d::Zero();
  std::array<double, 2> grip_mean_N{}, grip_min_N{}, grip_max_N{};  // right, left; over the tracked sequence
  double waist_shift_m = 0.0;  // largest horizontal waist excursion from where it was at the sequence start
  // The pivot vertex on the floor: how far it moved during its step (the plan keeps it
  // fixed; more is slip), the worst step, and when.
  double max_vertex_slip_m = 0.0;
  std::vector<double> vertex_drift_m;  // per trace row: the drift in its step so far (NaN outside the steps)
  int slip_step = 0;
  double t_max_slip_s = 0.0;
  // The pivot vertex's height above the floor during its step (the plan keeps it at 0):
  // the largest, the step and when. A lifted box is not a sliding one.
  double max_vertex_lift_m = 0.0;
  int lift_step = 0;
  double t_max_lift_s = 0.0;
  double airborne_s = 0.0;         // time in the sequence with no floor force on the object
  double first_airborne_t_s = -1.0;
  std::vector<Check> checks;
  PaperFigures paper;  // the paper's figures beside the run's (paper_figures.h)
  SteppingFigures stepping;  // empty when the robot did not step
};

// Tolerances of the checks, each with its reason:
// The plan assumes rigid, non-slipping contacts; the paper's own simulation moved the box
// 0.073 m where this plan says 0.091 m (2 cm): a tracked run within 3 cm ends where intended.
inline constexpr double kDisplacementTolerance_m = 0.03;
// The object "does not slip": its pivot vertex stays within 1 mm of where its step found
// it (the corner spheres' rolling moves it by under 0.1 mm over 5 degrees).
inline constexpr double kMaxVertexSlip_m = 0.001;
// The object "stays on the floor": the floor's normal force on it (fo_fz) is above
// kLiftOff_N at every sample of the sequence but for at most kMaxAirborne_s (the 20 ms
// contact dwell the margins use: one bounce at a landing is not a lift). The pivot
// vertex's height is reported beside it: it also rises without a lift, when the hands
// over-rotate a box that has already landed on its face (1.4 mm on the paper task).
inline constexpr double kLiftOff_N = 0.5;
inline constexpr double kMaxAirborne_s = 0.02;
// A hand whose normal force falls below this has let go of its face.
inline constexpr double kMinGrip_N = 1.0;
// Stepping. A sole lands within 1 cm of where it was sent (the servos track the IK to a
// few mm; more is a slide on touch-down or a foot that could not reach), and the hands stay
// within 1 cm of their points on the faces while the robot steps (the figure: the
// hands "kept on the object"; the grip's pad is 3 cm across).
inline constexpr double kMaxFootPlacementError_m = 0.01;
inline constexpr double kMaxHandDriftWhileStepping_m = 0.01;

/// The figures and checks of a simulated run from its trace and the simulator's record of
/// it (models/simulation_record.h: a fall, a numerical failure, the plan's clock, the foot
/// steps commanded, the plant); m = compute_margins(trace, scenario).
SimulateFigures simulate_figures(const models::Scenario& scenario, const models::Plan& plan, const models::Trace& trace,
                                 const models::SimulationRecord& record, const MarginsSummary& m);

}  // namespace pivotal::analysis
