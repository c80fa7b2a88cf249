// The robot-box-floor simulation (Simbody; SUNDIALS CVODE as a second integrator).
// This header has no Simbody types: the multibody system lives in sim/src/.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pivotal/control/controller.h"
#include "pivotal/models/contact_model.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::sim {

using models::BoxObject;
using models::ContactMaterial;
using models::ImpliedTorque;
using models::IntegratorKind;
using models::Scenario;
using models::Trace;

/// A numerical failure of the simulation (exit 3): what failed and when.
using SimulationError = control::PlantFailure;

// ---- a box alone on the floor (the contact model's acceptance scene) ----
struct BoxSceneOptions {
  BoxObject box;                       // size, mass, CoM; its pose below
  ContactMaterial material;            // box-floor
  Eigen::Matrix3d R_WO = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Vector3d push_N = Eigen::Vector3d::Zero();    // constant external force, world
  Eigen::Vector3d push_point_O = Eigen::Vector3d::Zero();
  double push_start_s = 0.0;
  double duration_s = 1.0;
  IntegratorKind integrator = IntegratorKind::CPodes;
  double accuracy = 1e-4;
  double control_period_s = 0.005;     // friction anchors are updated at this period
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct BoxSceneSample {
  double t_s = 0.0;
  Eigen::Matrix3d R_WO;
  Eigen::Vector3d p_WO;
  Eigen::Vector3d v_WO;                // velocity of the object-frame origin
  Eigen::Vector3d floor_force_W;       // sum of the floor's contact forces on the box
};

/// Throws InputError ("box scene options") when the options are not valid.
std::vector<BoxSceneSample> simulate_box(const BoxSceneOptions& options);

// ---- the robot, the box and the floor ----
enum class SimulationTask {
  Stand,          // the robot alone, holding its initial posture
  StandWithBox,   // the robot in its ready posture before the box, hands off it
  Pivot,          // `pivotal simulate`: the hands from the ready posture onto the
                  // side faces, closed in position until each feels the grip force, then the
                  // impedance hand(s) on eq. (1) (grasp.impedance), held for settle_s, then
                  // the plan's hand trajectories tracked by the whole-body IK (the CoM where
                  // the balance puts it, control.balance; with pivot.stepping the robot
                  // steps at the plan's robot steps), then a 1 s hold.
};

struct SimulationOptions {
  SimulationTask task = SimulationTask::Pivot;
  std::optional<IntegratorKind> integrator;  // unset: the scenario's simulation.integrator
  double accuracy = 0.0;       // 0: the scenario's simulation.accuracy
  double duration_s = 0.0;     // Stand tasks: how long; Pivot: 0 means the whole sequence
  std::function<void(double sim_s, double wall_s)> progress;  // called about once a wall second
  std::function<bool()> stop;  // asked at each control tick: true ends the simulation there (SIGINT)
  // The most control ticks the run may take (its memory: models/memory.h); 0: half this
  // machine's memory. Checked on the task's own timeline, stepping pauses included, before
  // the first tick: a run over it is refused (InputError naming pivot.cycles).
  double max_ticks = 0.0;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct SimulationResult {
  Trace trace;                 // SPEC.md columns and what the simulator knows besides
  bool fell = false;
  std::string fell_reason;
  double fell_t_s = 0.0;
  bool failed = false;         // the integrator gave up: the trace holds what was computed
  bool stopped = false;        // SimulationOptions::stop ended it early: the trace holds what was computed
  std::string failure;
  double failure_t_s = 0.0;
  double sim_s = 0.0, wall_s = 0.0;
  long steps = 0, rhs_evaluations = 0;
  long jacobian_evaluations = 0, linear_setups = 0;  // CVODE's (0 for Simbody's integrators)
  double grasp_start_s = 0.0;  // when the pivot sequence starts (plan t = 0), in simulation time
  models::PlanTimeline timeline;  // the plan's clock in simulation time (the steps' pauses)
  std::vector<models::FootStep> foot_steps;  // pivot task with stepping: each foot step commanded
  // Pivot task: when each phase of its controller began (name, time), in phase order.
  std::vector<std::pair<std::string, double>> phase_start_s;
  std::vector<std::pair<std::string, double>> phase_wall_s;  // wall time spent in each phase (s)
  bool balance_in_loop = false;       // the pivot task's hand-force balance moved the CoM
  std::string robot_profile;          // where the servo gains and the nominal posture came from
  std::string plant = "torque-servo";  // models::PlantKind's name: what the joints are
  std::string integrator;              // the integrator that ran (models::IntegratorKind's name)
  double accuracy = 0.0;               // the accuracy it ran at (the options' or the scenario's)
  std::vector<ImpliedTorque> implied_torques;  // the high-gain plant's, servo order (empty otherwise)
  std::vector<std::string> warnings;  // for the user (e.g. no robot profile: the default was used)
};

/// Throws InputError ("simulation options") when the options are not valid.
SimulationResult simulate(const Scenario& scenario, const SimulationOptions& options);

}  // namespace pivotal::sim
