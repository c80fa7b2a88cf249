// Real-time factor of the simulation on one core, accuracy 1e-4, per integrator: the
// HRP-2-class robot standing (10 s), standing beside the box (5 s), and `simulate paper`
// (the whole pivot task: approach, grip, settle, Table 2, hold; 14.5 s) with its IK
// controller every 5 ms; RK-Merson on the first 0.5 s of it. Baseline in the
// same run: the explicit Runge-Kutta-Merson integrator (stiffness-limited). For scale,
// the issue quotes MuJoCo 2.2.2 at ~28x real time on a matched scene with a 1 ms explicit
// step and no error control (not measured here: MuJoCo is not a Debian package).
#include <benchmark/benchmark.h>

#include "pivotal/sim/simulation.h"

namespace {

void run(benchmark::State& state, pivotal::sim::SimulationTask task, pivotal::models::IntegratorKind kind,
         double duration_s) {
  pivotal::sim::SimulationOptions o;
  o.task = task;
  o.integrator = kind;
  o.accuracy = 1e-4;
  o.duration_s = duration_s;  // 0 with the pivot task: the whole sequence
  double sim = 0, wall = 0;
  long steps = 0;
  for (auto _ : state) {
    const auto r = pivotal::sim::simulate(pivotal::models::paper_scenario(), o);
    sim += r.sim_s;
    wall += r.wall_s;
    steps += r.steps;
  }
  state.counters["realtime_factor"] = sim / wall;
  state.counters["steps_per_sim_s"] = static_cast<double>(steps) / sim;
}

using pivotal::models::IntegratorKind;
using pivotal::sim::SimulationTask;
BENCHMARK_CAPTURE(run, stand_cpodes, SimulationTask::Stand, IntegratorKind::CPodes, 10.0)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, stand_cvode, SimulationTask::Stand, IntegratorKind::Cvode, 10.0)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, stand_rkmerson, SimulationTask::Stand, IntegratorKind::RungeKuttaMerson, 0.5)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, box_cpodes, SimulationTask::StandWithBox, IntegratorKind::CPodes, 5.0)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, box_cvode, SimulationTask::StandWithBox, IntegratorKind::Cvode, 5.0)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, pivot_cpodes, SimulationTask::Pivot, IntegratorKind::CPodes, 0.0)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, pivot_cvode, SimulationTask::Pivot, IntegratorKind::Cvode, 0.0)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, pivot_rkmerson, SimulationTask::Pivot, IntegratorKind::RungeKuttaMerson, 0.5)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, box_rkmerson, SimulationTask::StandWithBox, IntegratorKind::RungeKuttaMerson, 0.25)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
