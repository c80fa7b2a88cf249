// What a simulated run amounts to besides its trace, as plain data: the simulator
// (pivotal::sim) fills it, the analysis (simulate_figures) judges it, the reports render
// it. It lives here, apart from the simulator, so that neither the analysis nor the
// reports link Simbody to read a run (a margins report of a hardware log links no
// simulator at all).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pivotal/models/planner.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/trace.h"

namespace pivotal::models {

/// The whole-body IK's one-iteration map linearised where it stood (sim's IkIterationMap),
/// sampled when a simulation is asked to (sim::SimulationOptions::ik_map_every_ticks): the
/// per-tick IK is a discrete-time system, unstable once a mode leaves the unit circle.
struct IkMapSample {
  double t_s = 0.0;
  double spectral_radius = 0.0;
  double most_negative = 1.0;  // the most negative real mode (below -1: the commands flip tick to tick)
  double com_residual_m = 0.0; // how far the IK's CoM stood from its target
};

struct SimulationRecord {
  bool fell = false;
  std::string fell_reason;
  double fell_t_s = 0.0;
  bool failed = false;         // the integrator gave up: the trace holds what was computed
  bool stopped = false;        // the caller's stop ended it early (SIGINT): the trace holds what was computed
  std::string failure;
  double failure_t_s = 0.0;
  double sim_s = 0.0, wall_s = 0.0;
  long steps = 0, rhs_evaluations = 0;
  long jacobian_evaluations = 0, linear_setups = 0;  // CVODE's (0 for Simbody's integrators)
  // The plan's clock in simulation time: the sequence's start (plan t = 0; 0 for a task
  // without one) and the stepping pauses.
  PlanTimeline timeline;
  std::vector<FootStep> foot_steps;  // pivot task with stepping: each foot step commanded
  // Pivot task: when each phase of its controller began (name, time), in phase order.
  std::vector<std::pair<std::string, double>> phase_start_s;
  std::vector<std::pair<std::string, double>> phase_wall_s;  // wall time spent in each phase (s)
  bool balance_in_loop = false;       // the pivot task's hand-force balance moved the CoM
  std::string robot_profile;          // where the servo gains and the nominal posture came from
  // What the joints were (PlantKind's name). The high-gain plant's joints follow their
  // references whatever it takes: the largest torque each took, against its limit.
  std::string plant = "torque-servo";
  std::string integrator;              // the integrator that ran (IntegratorKind's name)
  double accuracy = 0.0;               // the accuracy it ran at (the options' or the scenario's)
  std::vector<ImpliedTorque> implied_torques;  // the high-gain plant's, servo order (empty otherwise)
  std::vector<std::string> warnings;  // for the user (e.g. no robot profile: the default was used)
  std::vector<IkMapSample> ik_map;    // a diagnostic, when asked for (empty otherwise)
};

/// A simulated run: its trace (the trace schema's columns, models/trace_schema.h) and the
/// record of what happened besides.
struct SimulationResult : SimulationRecord {
  Trace trace;
};

}  // namespace pivotal::models
