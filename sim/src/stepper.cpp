#include "stepper.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace pivotal::sim {

using namespace SimTK;

namespace {
// The positions' absolute tolerance (m, rad) of our own integration paths, CVODE's and
// dopri5's: 1e-2 of the relative accuracy (1e-6 at the default 1e-4).
double position_tolerance(double accuracy) { return accuracy * 1e-2; }
}  // namespace

// SUNDIALS CVODE (BDF, Newton, dense) on y = (q, u, z) of the State: ydot from the
// World's equations in Eigen (servo_dynamics.h) when the stepper has the World, else from
// realize(Acceleration) on a scratch copy. It stops at every tick and restarts where a
// tick says the right-hand side jumped (quaternions renormalised then). dopri5 steps the
// high-gain plant's reduced state (reduced_dynamics.h) and writes it back at each tick;
// the Simbody integrators (CPodes, RK-Merson, ...) step on their own copy of the state.
Stepper::Stepper(const MultibodySystem& system, State& state, const StepperOptions& o, const World* world)
    : system_(system), state_(state), o_(o) {
  if (o.kind == IntegratorKind::Cvode && o.prescribed_motion)
    throw std::invalid_argument("the cvode path does not integrate prescribed motion (the high-gain plant)");
  if (o.kind == IntegratorKind::Cvode) {
    const int n = state.getNY();
    // The right-hand side: the World's equations in Eigen (servo_dynamics.h, equal to
    // Simbody's realisation to rounding: tests/sim_equations_test.cpp) when the
    // stepper has the World, else Simbody's realisation on a scratch copy of the state.
    if (world != nullptr && &world->system == &system) servo_ = std::make_unique<ServoDynamics>(*world);
    else scratch_ = state;
    const auto rhs = [this, n](double t, const double* y, double* ydot) {
      // A state the equations cannot evaluate (non-finite, a Newton iterate far off) is a
      // recoverable failure: CVODE retries with a smaller step.
      if (servo_) return servo_->derivative(t, y, ydot) ? 0 : 1;
      Vector& Y = scratch_.updY();
      for (int i = 0; i < n; ++i) Y[i] = y[i];
      scratch_.setTime(t);
      system_.realize(scratch_, Stage::Acceleration);
      const Vector& Yd = scratch_.getYDot();
      for (int i = 0; i < n; ++i) ydot[i] = Yd[i];
      return 0;
    };
    cvode::Options co;
    co.relative_tolerance = o.accuracy;
    // Absolute tolerances: accuracy x 1e-2 on the positions (q: m, rad; 1e-6 at accuracy
    // 1e-4), and on the velocities that divided by the time over which a velocity error
    // moves a position (u: m/s, rad/s): kVelocityErrorTimeScale_s unless the options give
    // one per u (a stiffly servoed light joint's velocity error dies out in far less).
    const double atol_q = position_tolerance(o.accuracy);
    co.absolute_tolerances.assign(static_cast<std::size_t>(n), atol_q);
    const int nq = state.getNQ(), nu = state.getNU();
    if (!o.u_time_scales_s.empty() && static_cast<int>(o.u_time_scales_s.size()) != nu)
      throw std::invalid_argument("StepperOptions::u_time_scales_s: " + std::to_string(o.u_time_scales_s.size()) +
                                  " time scales for " + std::to_string(nu) + " generalized speeds");
    for (int i = 0; i < nu; ++i) {
      const double T = o.u_time_scales_s.empty() ? kVelocityErrorTimeScale_s : o.u_time_scales_s[static_cast<std::size_t>(i)];
      if (!(T > 0.0)) throw std::invalid_argument("StepperOptions::u_time_scales_s: not positive at u " + std::to_string(i));
      co.absolute_tolerances[static_cast<std::size_t>(nq + i)] = atol_q / T;
    }
    co.max_steps = o.max_steps_per_period;
    // Newton matrix and Jacobian reuse (issue 13). CVODE's defaults rebuild the
    // difference-quotient Jacobian every 51 steps (one evaluation costs n + 1 right-hand
    // sides, n = 86) and refactorise whenever gamma = h b0 moves 30 % — which the 5 ms
    // control ticks' cut-short steps do about twice a tick. Measured on the paper run
    // (2026-12-19, this machine): 552 Jacobians, 7,638 factorisations, RTF 1.36 with the
    // defaults; 21 Jacobians, 1,907 factorisations, RTF 2.74 with these, the error control
    // unchanged; the run differs from the defaults' by at most 1.3e-5 m in the box's CoM,
    // 4.6e-5 m in the robot's, 0.06 N in a grip: the size of the difference between
    // accuracy 1e-4 and 1e-5 (tests/data/paper_regression.yaml), so within the run's own
    // integration error. A stale matrix only slows Newton's convergence (CVODE refreshes it
    // on a convergence failure); it never loosens the error test.
    co.linear_setup_frequency = kCvodeLinearSetupFrequency;
    co.jacobian_frequency = kCvodeJacobianFrequency;
    co.delta_gamma_max_setup = kCvodeDeltaGammaMaxSetup;
    cv_ = std::make_unique<cvode::Integrator>(static_cast<std::size_t>(n), rhs, co);
    y_.resize(static_cast<std::size_t>(n));
    system.realize(state, Stage::Acceleration);
    return;
  }
  if (o.kind == IntegratorKind::DormandPrince) {
    if (world == nullptr || &world->system != &system || !o.prescribed_motion)
      throw std::invalid_argument("dopri5 integrates the high-gain plant's reduced equations: its World, prescribed motion");
    reduced_ = std::make_unique<ReducedDynamics>(*world);
    DormandPrinceOptions dpo;
    // The tolerances of the CVODE path (above): relative `accuracy`, absolute accuracy x
    // 1e-2 on the positions and that over kVelocityErrorTimeScale_s on the velocities.
    dpo.relative_tolerance = o.accuracy;
    const double atol_q = position_tolerance(o.accuracy);
    for (int b = 0; b < reduced_->size(); b += ReducedDynamics::kFreeBodyStates)
      for (int i = 0; i < ReducedDynamics::kFreeBodyStates; ++i)
        dpo.absolute_tolerances.push_back(i < 7 ? atol_q : atol_q / kVelocityErrorTimeScale_s);
    dpo.quaternions = reduced_->quaternions();
    dpo.max_steps = o.max_steps_per_period;
    dpo.first_step_s = o.period_s / 4;
    dp_ = std::make_unique<DormandPrince>(static_cast<std::size_t>(reduced_->size()),
                                          [this](double t, const double* y, double* yd) { reduced_->derivative(t, y, yd); }, dpo);
    system.realize(state, Stage::Acceleration);
    return;
  }
  switch (o.kind) {
    case IntegratorKind::CPodes: integ_ = std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton); break;
    case IntegratorKind::SemiExplicitEuler2: integ_ = std::make_unique<SemiExplicitEuler2Integrator>(system); break;
    case IntegratorKind::RungeKutta3: integ_ = std::make_unique<RungeKutta3Integrator>(system); break;
    default: integ_ = std::make_unique<RungeKuttaMersonIntegrator>(system); break;
  }
  integ_->setAccuracy(o.accuracy);
  integ_->setConstraintTolerance(o.accuracy);
  integ_->setReturnEveryInternalStep(false);
  // The controller changes the forces at each tick: no step may pass a tick and be
  // interpolated back.
  integ_->setAllowInterpolation(false);
  integ_->setInternalStepLimit(static_cast<int>(o.max_steps_per_period));
  system.realize(state, Stage::Acceleration);
  integ_->initialize(state);
}

State& Stepper::state() { return cv_ || dp_ ? state_ : integ_->updAdvancedState(); }

void Stepper::restart_cvode() {
  system_.realize(state_, Stage::Acceleration);
  const Vector& Y = state_.getY();
  for (int i = 0; i < state_.getNY(); ++i) y_[static_cast<std::size_t>(i)] = Y[i];
  cv_->reset(state_.getTime(), y_.data());
}

void Stepper::advance_to(double t_next, bool jump) {
  if (cv_ || dp_) {
    // Our own paths: whatever fails in them (Simbody's realisation of the state they
    // write back, say) is the integration's failure, with the state reached.
    try {
      advance_own(t_next, jump);
    } catch (const SimulationError&) {
      throw;
    } catch (const std::exception& e) {
      throw SimulationError(state_.getTime(), std::string("the integration failed: ") + e.what());
    }
    return;
  }
  advance_simbody(t_next, jump);
}

void Stepper::advance_own(double t_next, bool jump) {
  const int n = state_.getNY();
  if (cv_) {
    if (!started_) {
      restart_cvode();
    } else if (jump) {
      // Quaternion norms drift under a plain ODE solver: renormalised at each restart.
      system_.realize(state_, Stage::Position);
      system_.projectQ(state_, position_tolerance(o_.accuracy));
      restart_cvode();
    }
    started_ = true;
    if (!cv_->advance(t_next, y_.data(), true)) {
      Vector& Y = state_.updY();
      for (int i = 0; i < n; ++i) Y[i] = y_[static_cast<std::size_t>(i)];
      state_.setTime(cv_->time());
      throw SimulationError(cv_->time(), "CVODE failed: " + cv_->message());
    }
    Vector& Y = state_.updY();
    for (int i = 0; i < n; ++i) Y[i] = y_[static_cast<std::size_t>(i)];
    state_.setTime(t_next);
    // Velocity: what the recorder and the controllers read (Simbody's own forward
    // dynamics here would cost a right-hand side per tick that nothing uses).
    system_.realize(state_, servo_ ? Stage::Velocity : Stage::Acceleration);
    return;
  }
  if (dp_) {
    // The tick may have moved the joints' references and the friction anchors: the
    // integrator re-evaluates the right-hand side at the start of every advance.
    reduced_->read(state_, y_);
    dp_->reset(state_.getTime());
    const bool ok = dp_->advance(t_next, y_);
    if (!ok) {
      const SimulationError failure(dp_->time(), "dopri5 failed: " + dp_->message());
      try {
        reduced_->write(dp_->time(), y_, state_);  // the last state reached, for the trace
      } catch (const std::exception&) {
      }
      throw failure;
    }
    reduced_->write(dp_->time(), y_, state_);
    system_.realize(state_, Stage::Velocity);
  }
}

void Stepper::advance_simbody(double t_next, bool jump) {
  try {
    // What the forces depend on may have changed (controller targets, friction anchors):
    // the cached forces are recomputed; a discontinuity (and the first step) restarts.
    State& s = integ_->updAdvancedState();
    const bool restart = !started_ || jump;
    s.invalidateAllCacheAtOrAbove(restart ? Stage::Instance : o_.prescribed_motion ? Stage::Time : Stage::Dynamics);
    system_.realize(s, Stage::Acceleration);
    if (restart) integ_->reinitialize(Stage::Instance, false);
    started_ = true;
    while (integ_->getTime() < t_next - 1e-12) {
      const Integrator::SuccessfulStepStatus st = integ_->stepTo(t_next, t_next);
      if (st == Integrator::ReachedStepLimit)
        throw SimulationError(integ_->getTime(), "the integrator took more than " + std::to_string(o_.max_steps_per_period) +
                                                     " internal steps in one control period (simulation.max_steps_per_period)");
      if (st == Integrator::EndOfSimulation || integ_->isSimulationOver())
        throw SimulationError(integ_->getTime(), std::string("the integrator stopped: ") +
                                                     Integrator::getTerminationReasonString(integ_->getTerminationReason()));
    }
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {
    throw SimulationError(integ_->getTime(), std::string("the integrator failed: ") + e.what());
  }
}

StepperStats Stepper::stats() const {
  StepperStats stats;
  if (cv_) {
    const auto st = cv_->stats();
    stats.steps = st.steps;
    stats.rhs_evaluations = st.rhs_evaluations;
    stats.jacobian_evaluations = st.jacobian_evaluations;
    stats.linear_setups = st.linear_setups;
  } else if (dp_) {
    stats.steps = dp_->stats().steps;
    stats.rhs_evaluations = dp_->stats().rhs_evaluations;
  } else {
    stats.steps = integ_->getNumStepsTaken();
    stats.rhs_evaluations = integ_->getNumRealizations();
  }
  return stats;
}

StepperStats run(const MultibodySystem& system, State& state, const StepperOptions& o,
                 const std::function<bool(State&)>& tick, const std::function<void(const State&)>& record,
                 const World* world) {
  Stepper stepper(system, state, o, world);
  const long periods = std::lround(std::ceil(o.end_s / o.period_s - 1e-9));
  try {
    record(stepper.state());
    bool jump = tick(stepper.state());
    for (long k = 1; k <= periods; ++k) {
      stepper.advance_to(std::min(o.end_s, static_cast<double>(k) * o.period_s), jump);
      record(stepper.state());
      if (k < periods) jump = tick(stepper.state());
    }
  } catch (...) {
    if (&stepper.state() != &state) state = stepper.state();
    throw;
  }
  if (&stepper.state() != &state) state = stepper.state();
  return stepper.stats();
}

}  // namespace pivotal::sim
