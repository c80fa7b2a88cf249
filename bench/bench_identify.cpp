// Identification throughput for 1e4, 1e5 and 1e6 samples (the paper's sequence repeated,
// 0.3 N noise, 2 % spikes, 200 Hz), one thread. Per stage: selection (the motion fit,
// contact, spike filter, sample setup), the closed-form least squares (the baseline,
// measured in the same run), the IRLS passes, the covariance (wall clock, as identify
// reports them: under other load compare ratios within a run); the samples per second of
// the whole identification per CPU second and per wall second, and its time over the
// closed form's; with the default options, plain least squares, and the instruments forced. BM_Motion times the smoothing differentiator alone (part of the selection).
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>

#include "pivotal/analysis/motion.h"
#include "pivotal/estimation/identify.h"
#include "synthetic.h"

namespace {

const pivotal::models::Trace& log_of(int samples) {
  static std::map<int, pivotal::models::Trace> cache;
  auto it = cache.find(samples);
  if (it != cache.end()) return it->second;
  pivotal::models::Scenario sc = pivotal::models::paper_scenario();
  sc.pivot.cycles = std::max(1, samples / 2000);
  auto plan = pivotal::models::plan_pivot(sc);
  pivotal::testing::SyntheticOptions o;
  o.force_noise_N = 0.3;
  o.spike_fraction = 0.02;
  o.true_mass_kg = 3.4;
  auto tr = pivotal::testing::synthetic_trace(sc, plan, o);
  return cache.emplace(samples, std::move(tr)).first->second;
}

void BM_Identify(benchmark::State& state) {
  const auto& log = log_of(static_cast<int>(state.range(0)));
  // Second argument: 1 the default options (the instruments where the log's orientation
  // noise calls for them: not on this clean pose), 0 plain least squares always, 2 the
  // instruments always (the default before issue 27: the baseline of its speed-up).
  pivotal::estimation::IdentifyOptions options;
  options.errors_in_variables = state.range(1) != 0;
  if (state.range(1) == 2) options.max_orientation_noise_plain_rad = 1e-12;
  double cf = 0, irls = 0, cov = 0, select = 0, total = 0;
  std::size_t used = 0;
  int passes = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = pivotal::estimation::identify_object(log, pivotal::models::paper_scenario(), options);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cf += r.timing.closed_form_s;
    irls += r.timing.robust_s;  // the IRLS passes
    cov += r.timing.covariance_s;
    select += r.timing.select_s;
    used = r.samples_used;
    passes = r.iterations;
  }
  const double it = static_cast<double>(state.iterations());
  const double rows = static_cast<double>(log.rows());
  state.counters["samples"] = rows;
  state.counters["used"] = static_cast<double>(used);
  state.counters["irls_passes"] = passes;
  state.counters["select_ms"] = 1e3 * select / it;
  state.counters["closed_form_ms"] = 1e3 * cf / it;
  state.counters["irls_ms"] = 1e3 * irls / it;
  state.counters["covariance_ms"] = 1e3 * cov / it;
  state.counters["total_ms"] = 1e3 * total / it;
  state.counters["samples_per_s"] = benchmark::Counter(rows, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples_per_s_wall"] = rows * it / total;
  state.counters["closed_form_samples_per_s"] = rows * it / cf;
  state.counters["total_over_closed_form"] = total / cf;
}
BENCHMARK(BM_Identify)
    ->ArgNames({"samples", "options"})
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 0, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

void BM_Motion(benchmark::State& state) {
  const auto& log = log_of(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(pivotal::analysis::object_motion(log));
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(log.rows()), benchmark::Counter::kIsIterationInvariantRate);
}
void BM_MotionHalf(benchmark::State& state) {  // one parity's fit (the instruments need both)
  const auto& log = log_of(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(pivotal::analysis::object_motion_half(log, 0));
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(log.rows()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MotionHalf)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Motion)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
