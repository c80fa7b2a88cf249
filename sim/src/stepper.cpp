#include "stepper.h"

#include <cmath>
#include <memory>

#include "pivotal/cvode/integrator.h"

namespace pivotal::sim {

using namespace SimTK;

namespace {

// SUNDIALS CVODE (BDF, Newton, dense) on Simbody's right-hand side: y = (q, u, z) of
// the State, ydot from realize(Acceleration) on a scratch copy. It stops at every tick
// and restarts where a tick says the right-hand side jumped (quaternions renormalised
// then).
StepperStats run_cvode(const MultibodySystem& system, State& state, const StepperOptions& o,
                       const std::function<bool(State&)>& tick, const std::function<void(const State&)>& record) {
  StepperStats stats;
  State scratch = state;
  const int n = state.getNY();
  const auto rhs = [&](double t, const double* y, double* ydot) {
    Vector& Y = scratch.updY();
    for (int i = 0; i < n; ++i) Y[i] = y[i];
    scratch.setTime(t);
    system.realize(scratch, Stage::Acceleration);
    const Vector& Yd = scratch.getYDot();
    for (int i = 0; i < n; ++i) ydot[i] = Yd[i];
    return 0;
  };
  cvode::Options co;
  co.relative_tolerance = o.accuracy;
  // Absolute tolerances: accuracy x 1e-2 on the positions (q: m, rad; 1e-6 at accuracy
  // 1e-4), and on the velocities that divided by a time scale (u: m/s, rad/s): a velocity
  // error du moves a position by du T over the time scale T. Simbody weights u errors the
  // same way with its default time scale, 0.1 s.
  constexpr double T = 0.1;  // s
  co.absolute_tolerances.assign(static_cast<std::size_t>(n), o.accuracy * 1e-2);
  for (int i = state.getNQ(); i < state.getNQ() + state.getNU(); ++i)
    co.absolute_tolerances[static_cast<std::size_t>(i)] = o.accuracy * 1e-2 / T;
  co.max_steps = o.max_steps_per_period;
  cvode::Integrator cv(static_cast<std::size_t>(n), rhs, co);
  std::vector<double> y(static_cast<std::size_t>(n));
  const auto restart = [&] {
    system.realize(state, Stage::Acceleration);
    const Vector& Y = state.getY();
    for (int i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] = Y[i];
    cv.reset(state.getTime(), y.data());
  };
  const long periods = std::lround(std::ceil(o.end_s / o.period_s - 1e-9));
  system.realize(state, Stage::Acceleration);
  record(state);
  tick(state);
  restart();
  for (long k = 1; k <= periods; ++k) {
    const double t_next = std::min(o.end_s, static_cast<double>(k) * o.period_s);
    if (!cv.advance(t_next, y.data(), true)) {
      Vector& Y = state.updY();
      for (int i = 0; i < n; ++i) Y[i] = y[static_cast<std::size_t>(i)];
      state.setTime(cv.time());
      throw SimulationError(cv.time(), "CVODE failed: " + cv.message());
    }
    Vector& Y = state.updY();
    for (int i = 0; i < n; ++i) Y[i] = y[static_cast<std::size_t>(i)];
    state.setTime(t_next);
    system.realize(state, Stage::Acceleration);
    record(state);
    if (k < periods && tick(state)) {
      // Quaternion norms drift under a plain ODE solver: renormalised at each restart.
      system.realize(state, Stage::Position);
      system.projectQ(state, o.accuracy * 1e-2);
      restart();
    }
  }
  const auto st = cv.stats();
  stats.steps = st.steps;
  stats.rhs_evaluations = st.rhs_evaluations;
  return stats;
}

}  // namespace

StepperStats run(const MultibodySystem& system, State& state, const StepperOptions& o,
                 const std::function<bool(State&)>& tick, const std::function<void(const State&)>& record) {
  StepperStats stats;
  if (o.kind == IntegratorKind::Cvode) return run_cvode(system, state, o, tick, record);
  std::unique_ptr<Integrator> integ;
  if (o.kind == IntegratorKind::CPodes)
    integ = std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton);
  else
    integ = std::make_unique<RungeKuttaMersonIntegrator>(system);
  integ->setAccuracy(o.accuracy);
  integ->setConstraintTolerance(o.accuracy);
  integ->setReturnEveryInternalStep(false);
  // The controller changes the forces at each tick: no step may pass a tick and be
  // interpolated back.
  integ->setAllowInterpolation(false);
  integ->setInternalStepLimit(static_cast<int>(o.max_steps_per_period));
  system.realize(state, Stage::Acceleration);
  integ->initialize(state);
  const long periods = std::lround(std::ceil(o.end_s / o.period_s - 1e-9));
  try {
    {
      State& s = integ->updAdvancedState();
      record(s);
      tick(s);
      s.invalidateAllCacheAtOrAbove(Stage::Instance);
      system.realize(s, Stage::Acceleration);
      integ->reinitialize(Stage::Instance, false);
    }
    for (long k = 1; k <= periods; ++k) {
      const double t_next = std::min(o.end_s, static_cast<double>(k) * o.period_s);
      while (integ->getTime() < t_next - 1e-12) {
        const Integrator::SuccessfulStepStatus st = integ->stepTo(t_next, t_next);
        if (st == Integrator::ReachedStepLimit)
          throw SimulationError(integ->getTime(), "the integrator took more than " + std::to_string(o.max_steps_per_period) +
                                                      " internal steps in one control period (simulation.max_steps_per_period)");
        if (st == Integrator::EndOfSimulation || integ->isSimulationOver())
          throw SimulationError(integ->getTime(), std::string("the integrator stopped: ") +
                                                      Integrator::getTerminationReasonString(integ->getTerminationReason()));
      }
      State& s = integ->updAdvancedState();
      record(s);
      if (k < periods) {
        const bool jump = tick(s);
        // What the forces depend on may have changed (controller targets, friction
        // anchors): the cached forces are recomputed; a discontinuity restarts.
        s.invalidateAllCacheAtOrAbove(jump ? Stage::Instance : Stage::Dynamics);
        system.realize(s, Stage::Acceleration);
        if (jump) integ->reinitialize(Stage::Instance, false);
      }
    }
  } catch (const SimulationError&) {
    state = integ->getAdvancedState();
    throw;
  } catch (const std::exception& e) {
    state = integ->getAdvancedState();
    throw SimulationError(state.getTime(), std::string("the integrator failed: ") + e.what());
  }
  stats.steps = integ->getNumStepsTaken();
  stats.rhs_evaluations = integ->getNumRealizations();
  state = integ->getAdvancedState();
  return stats;
}

}  // namespace pivotal::sim
