// Integrates a Simbody system with a controller that runs every control period.
// Internal header (Simbody types).
#pragma once

#include <Simbody.h>

#include <functional>
#include <memory>
#include <vector>

#include "pivotal/cvode/integrator.h"
#include "dormand_prince.h"
#include "pivotal/sim/simulation.h"
#include "reduced_dynamics.h"
#include "servo_dynamics.h"

namespace pivotal::sim {

using namespace pivotal::models;  // the descriptions (internal header)

struct StepperOptions {
  IntegratorKind kind = IntegratorKind::CPodes;
  double accuracy = 1e-4;
  double period_s = 0.005;
  double end_s = 1.0;
  long max_steps_per_period = 20000;  // more internal steps in one control period: a failure
  // CVODE: per generalized speed u of the state, the time over which an error in it
  // moves a position (its absolute tolerance is the positions' divided by it); empty:
  // kVelocityErrorTimeScale_s for each (World::velocity_error_time_scales argues it).
  std::vector<double> u_time_scales_s;
  // The system has prescribed motion that a tick may change (the high-gain plant's joint
  // references): each advance recomputes from Stage::Time. Not with CVODE, which does not
  // prescribe q(t) (the constructor throws std::invalid_argument).
  bool prescribed_motion = false;
};

// The time over which a velocity error moves a position, where nothing shorter is known
// (Simbody's integrators weight u errors with the same default time scale).
inline constexpr double kVelocityErrorTimeScale_s = 0.1;

// CVODE's matrix reuse (stepper.cpp argues the figures): steps between Newton-matrix
// setups, steps between Jacobian evaluations, and the relative change of gamma that
// forces a setup.
inline constexpr long kCvodeLinearSetupFrequency = 100;
inline constexpr long kCvodeJacobianFrequency = 2000;
inline constexpr double kCvodeDeltaGammaMaxSetup = 1.0;

struct StepperStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;  // CVODE: difference-quotient Jacobians (0 for Simbody's integrators)
  long linear_setups = 0;         // CVODE: factorisations of the Newton matrix
};

/// Integrates the system one control period at a time. The state it advances is
/// state(): realized to Acceleration after the constructor and after each advance_to
/// (to Velocity where the stepper evaluates the World's equations itself: CVODE with the
/// World, dopri5; realize it further to read accelerations or motion forces).
/// Between two advances a controller may change what the forces depend on;
/// advance_to(t, jump) then recomputes them, and restarts the integrator when `jump`
/// says the right-hand side is discontinuous there (the first advance always starts it).
/// Throws SimulationError when the integrator fails; state() then holds the last state
/// reached.
class Stepper {
 public:
  /// `world`: the system's World, which dopri5 (the high-gain plant's reduced equations)
  /// needs; the other integrators work on the system alone.
  Stepper(const SimTK::MultibodySystem& system, SimTK::State& state, const StepperOptions& options,
          const World* world = nullptr);
  SimTK::State& state();
  void advance_to(double t_next, bool jump = false);
  StepperStats stats() const;

 private:
  void restart_cvode();
  void advance_own(double t_next, bool jump);      // CVODE, dopri5
  void advance_simbody(double t_next, bool jump);  // Simbody's integrators
  const SimTK::MultibodySystem& system_;
  SimTK::State& state_;  // the CVODE path's state (the Simbody integrators keep their own)
  StepperOptions o_;
  bool started_ = false;
  std::unique_ptr<SimTK::Integrator> integ_;   // CPodes, RK-Merson
  std::unique_ptr<cvode::Integrator> cv_;      // CVODE
  std::unique_ptr<ServoDynamics> servo_;       // CVODE with the World: the equations
  std::unique_ptr<ReducedDynamics> reduced_;   // dopri5: the equations
  std::unique_ptr<DormandPrince> dp_;          // dopri5: the integrator
  SimTK::State scratch_;                       // CVODE's right-hand side works on this copy
  std::vector<double> y_;
};

/// At t = 0 and every period: record(state), then tick(state), which may change what the
/// forces depend on. A tick returns true when it made the right-hand side discontinuous
/// (a force switched on, say): the integrator then restarts there; otherwise it goes on
/// with its history (controllers hold their outputs continuous across ticks). Throws
/// SimulationError when the integrator fails; `state` then holds the last state reached.
StepperStats run(const SimTK::MultibodySystem& system, SimTK::State& state, const StepperOptions& options,
                 const std::function<bool(SimTK::State&)>& tick, const std::function<void(const SimTK::State&)>& record,
                 const World* world = nullptr);

}  // namespace pivotal::sim
