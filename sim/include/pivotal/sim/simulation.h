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
#include "pivotal/models/simulation_record.h"
#include "pivotal/models/trace.h"

namespace pivotal::sim {

using models::BoxObject;
using models::ContactMaterial;
using models::ImpliedTorque;
using models::IntegratorKind;
using models::Scenario;
using models::SimulationResult;  // the trace and the plain record (models/simulation_record.h)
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
  // Pivot: the plan to track, when the caller has planned the scenario already (`run` plans
  // once for its plan stage and its simulation); null: planned here. It must be the
  // scenario's own plan (models::plan_pivot of the same scenario).
  const models::Plan* plan = nullptr;
  // The most control ticks the run may take (its memory: models/memory.h); 0: half this
  // machine's memory. Checked on the task's own timeline, stepping pauses included, before
  // the first tick: a run over it is refused (InputError naming pivot.cycles).
  double max_ticks = 0.0;
  // Diagnostics of the whole-body IK (no scenario key sets them): the fraction of each
  // Gauss-Newton step it takes (0: its own, sim/src/ik.h IkWeights::step_fraction), and
  // every ik_map_every_ticks control ticks its iteration map into the result's ik_map
  // (0: never; each costs 72 linearisations).
  double ik_step_fraction = 0.0;
  int ik_map_every_ticks = 0;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};


/// Throws InputError ("simulation options") when the options are not valid.
SimulationResult simulate(const Scenario& scenario, const SimulationOptions& options);

}  // namespace pivotal::sim
