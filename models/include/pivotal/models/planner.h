// The kinematic pivot planner: the object's rigid-body motion through the sequence of
// the paper's Table 2 (incline about a vertex, rotate about the vertical, incline back
// about the turned axis a'), and the hand contact points moving rigidly with it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pivotal/models/check.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::models {

// A vertex is "on the floor" within this height. Composing a few hundred rotations
// errs by ~1e-15 m; any real misplacement of a vertex is orders above a nanometre.
inline constexpr double kOnFloorTolerance_m = 1e-9;
// After an incline the other bottom vertices must clear the floor by this much for the
// object to stand "on the named vertex alone": a micrometre, far above rounding and far
// below any incline a robot would command (5 degrees lifts them by centimetres).
inline constexpr double kLiftedTolerance_m = 1e-6;

struct PlanOptions {
  double sample_period_s = 0.0;  // 0: the scenario's control period
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct PlannedStep {
  int index = 0;           // 1-based, over the whole plan
  int cycle = 0;           // 1-based
  int index_in_cycle = 0;  // 1-based, as in the scenario's list
  PivotStep step;
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();  // unit axis used (a' for incline_back)
  Eigen::Vector3d p_WV = Eigen::Vector3d::Zero();     // pivot: the named vertex at the step's start
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  std::size_t first_sample = 0;  // the sample at the step's start
  std::size_t last_sample = 0;   // the sample at its end
  double pivot_height_m = 0.0;           // the named vertex's height at the start
  double min_corner_height_m = 0.0;      // lowest of the box's eight corners during the step
  double min_other_bottom_height_m = 0.0;  // lowest other bottom vertex at the end
  std::string label() const;  // "step 3 (cycle 1) incline_back near-right"
};

struct RobotStepEvent {  // the object's CoM has moved at least D since the robot last stepped
  int after_step = 0;
  double t_s = 0.0;
  Eigen::Vector2d object_moved_m = Eigen::Vector2d::Zero();
};

struct Plan {
  // One entry per sample, in time order (n samples).
  std::vector<double> t_s;
  std::vector<Eigen::Matrix3d> R_WO;
  std::vector<Eigen::Vector3d> p_WO;    // object-frame origin (bottom-face centre)
  std::vector<Eigen::Vector3d> p_WOcm;  // object centre of mass
  std::vector<Eigen::Vector3d> p_WRH;   // right-hand contact point
  std::vector<Eigen::Vector3d> p_WLH;   // left-hand contact point

  std::vector<PlannedStep> steps;
  std::vector<RobotStepEvent> robot_steps;
  Eigen::Vector2d displacement_m = Eigen::Vector2d::Zero();  // CoM on the floor, end minus start
  double final_yaw_rad = 0.0;
  double duration_s = 0.0;
  double final_bottom_height_m = 0.0;  // the highest bottom vertex at the end (0: on its face)
  // The plan's feasibility checks are analysis::plan_checks(plan) (analysis/plan_checks.h).
};

/// The C2 angle profile of a step: s(0) = 0, s(1) = 1, zero rate and acceleration at
/// both ends (quintic 10 tau^3 - 15 tau^4 + 6 tau^5).
double step_profile(double tau);

/// Hand contact points in O: the side faces (-y right, +y left) at the grasp height and mid-depth.
Eigen::Vector3d hand_point_O(const Scenario& sc, Hand hand);

Plan plan_pivot(const Scenario& scenario, const PlanOptions& options = {});

/// plan.csv: t, the object pose columns, com_obj_*, the hand contact points.
Trace plan_trace(const Plan& plan);

/// The plan's clock inside a run's: the sequence starts at sequence_start_s and the plan
/// is held still (its clock stopped) for each pause, at the plan time where the pause
/// falls: the robot stepping at a RobotStepEvent. A hardware log tracked without pauses
/// has none.
struct PlanPause {
  double plan_t_s = 0.0;
  double duration_s = 0.0;
};
struct PlanTimeline {
  double sequence_start_s = 0.0;
  std::vector<PlanPause> pauses;  // in plan-time order, durations positive
  /// The run's time at plan time tau. The pauses at tau itself count when after_pauses:
  /// a step starting at tau starts after them (true), one ending at tau ends before (false).
  double run_time(double tau, bool after_pauses) const;
  /// The plan's time at run time t: t - sequence_start_s less the pauses already taken,
  /// frozen inside a pause (may be negative before the sequence).
  double plan_time(double t) const;
  /// The pause running at run time t (its index), or -1.
  int pause_at(double t) const;
  /// When pause k starts in the run's time.
  double pause_start_s(std::size_t k) const;
  double total_pause_s() const;
};

/// A foot step a controller commanded while the plan's clock stood still: which foot
/// ("left" | "right"), when (run time), and where its sole went from and to (world).
struct FootStep {
  std::string foot;
  double t_start_s = 0.0, t_end_s = 0.0;
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero(), to_W = Eigen::Vector3d::Zero();
};

}  // namespace pivotal::models
