// The loop that chattered: the whole-body IK run one Gauss-Newton iteration per control
// tick is a discrete-time system, and where the tasks' residuals times their curvature
// outweigh the posture pull its most negative mode leaves the unit circle at -1 (a flip:
// the joint commands alternate tick to tick, the hand forces with them). sim/src/ik.h
// (IkWeights::step_fraction) argues it. Here the linearised step map (IkIterationMap, by
// finite differences of the IK's own step: not the simulation) predicts when the simulated
// hand forces begin to alternate, over placements of the paper's box, with the full
// Gauss-Newton step the controller used to take; and with the half step it now takes, the
// map stays inside the unit circle and the forces stay smooth.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/phase.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace_schema.h"
#include "pivotal/sim/simulation.h"

namespace pivotal::sim {
namespace {

// The flip's signature in a hand force, found without the map: the force's distance from
// the mean of its two neighbours (a second difference, half of it), which a smooth force
// keeps well under a newton per 5 ms tick (0.2 N at the 95th percentile on the paper run)
// and an alternation of amplitude a raises to 2a.
constexpr double kFlipSignature_N = 2.0;
// It counts once it lasts: 20 ticks (0.1 s) in a row over the signature. A contact event
// (a palm's stick-slip) gives a single sample of a few newtons.
constexpr int kFlipSustained_ticks = 20;
// The map sampled every 10 ticks (50 ms): the mode moves by ~0.01 between samples.
constexpr int kMapEvery_ticks = 10;

struct LoopRun {
  double predicted_t_s = NAN;  // the map's first sample below -1 in the sequence
  double flip_t_s = NAN;       // the simulated forces' first sustained alternation
  double least_mode = 1.0;     // the most negative mode in the sequence
  double largest_radius = 0.0; // the largest spectral radius in the sequence
  double t0_s = 0.0;
  double t_end_s = NAN;        // the sequence's last sample
  // The margins' limit-cycle checks on the run's trace (analysis/margins.h): each hand's
  // ripple check and the balancing point against the simulated CoP.
  std::array<bool, 2> ripple_passed{false, false};
  std::array<double, 2> ripple_p95_N{NAN, NAN};
  bool cop_agreement_passed = false;
};

// The prediction's tolerance, on the time from the sequence's start to the onset: 20 %
// (the issue's). What it leaves out: the map is sampled every 10 ticks, and the seed is the
// quiet level, not what the targets' motion feeds the mode as it grows.
constexpr double kOnsetTolerance = 0.20;

LoopRun run_at(double x_m, double step_fraction) {
  Scenario sc = models::paper_scenario();
  sc.name = "ik-loop";
  sc.object.pose.x_m = x_m;
  SimulationOptions o;
  o.ik_step_fraction = step_fraction;
  o.ik_map_every_ticks = kMapEvery_ticks;
  const SimulationResult r = simulate(sc, o);
  EXPECT_FALSE(r.failed) << r.failure;
  LoopRun out;
  const double t0 = r.timeline.sequence_start_s;
  const auto& t = r.trace.column("t");
  const auto& phase = r.trace.column(models::kPhaseColumn);
  // The alternation in the hand forces, tick by tick (the larger of the two hands').
  std::vector<double> flip(t.size(), 0.0);
  for (std::size_t k = 1; k + 1 < t.size(); ++k)
    for (const char* c : {"rh_fz", "lh_fz"}) {
      const auto& f = r.trace.column(c);
      flip[k] = std::max(flip[k], std::abs(f[k] - 0.5 * (f[k - 1] + f[k + 1])));
    }
  // Its level before anything grows: the median over the sequence's first second.
  std::vector<double> quiet;
  for (std::size_t k = 1; k + 1 < t.size(); ++k)
    if (t[k] >= t0 && t[k] < t0 + 1.0) quiet.push_back(flip[k]);
  std::nth_element(quiet.begin(), quiet.begin() + static_cast<std::ptrdiff_t>(quiet.size() / 2), quiet.end());
  const double seed_N = quiet[quiet.size() / 2];
  // The map's prediction: the flip mode grows by |mode| a tick where the mode is below -1
  // and dies away where it is above; from the seed level to the signature it needs a
  // growth of ln(signature / seed).
  double growth = 0.0;
  for (const models::IkMapSample& m : r.ik_map) {
    if (m.t_s < t0) continue;
    out.least_mode = std::min(out.least_mode, m.most_negative);
    out.largest_radius = std::max(out.largest_radius, m.spectral_radius);
    growth = std::max(0.0, growth + kMapEvery_ticks * std::log(std::max(std::abs(m.most_negative), 1e-3)));
    if (std::isnan(out.predicted_t_s) && growth >= std::log(kFlipSignature_N / seed_N)) out.predicted_t_s = m.t_s;
  }
  int run = 0;
  for (std::size_t k = 1; k + 1 < t.size() && std::isnan(out.flip_t_s); ++k) {
    if (t[k] < t0 || phase[k] != static_cast<double>(models::kPhaseSequenceCode)) {
      run = 0;
      continue;
    }
    run = flip[k] > kFlipSignature_N ? run + 1 : 0;
    if (run >= kFlipSustained_ticks) out.flip_t_s = t[k - kFlipSustained_ticks + 1];
  }
  out.t0_s = t0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (phase[k] == static_cast<double>(models::kPhaseSequenceCode)) out.t_end_s = t[k];
  const analysis::MarginsSummary ms = analysis::compute_margins(r.trace, sc);
  int found = 0;
  for (const Check& c : ms.checks) {
    for (std::size_t h = 0; h < 2; ++h)
      if (c.name == std::string("hand force ripple: ") + (h == 0 ? "right" : "left") + " hand") {
        out.ripple_passed[h] = c.passed;
        out.ripple_p95_N[h] = c.value;
        ++found;
      }
    if (c.name == "balance: dynamic balancing point agrees with the measured centre of pressure") {
      out.cop_agreement_passed = c.passed;
      ++found;
    }
  }
  EXPECT_EQ(found, 3) << "the margins' limit-cycle checks";
  std::printf("x %.3f m, step %.2f: seed %.4f N, least mode %.3f, radius %.3f, predicted %.3f s, flip %.3f s, ripple %.2f / %.2f N\n",
              x_m, step_fraction, seed_N, out.least_mode, out.largest_radius, out.predicted_t_s, out.flip_t_s,
              out.ripple_p95_N[0], out.ripple_p95_N[1]);
  return out;
}

TEST(IkLoop, TheIterationMapPredictsTheFlip) {
  // The full Gauss-Newton step, as the controller took it before: the box at the paper's
  // 0.45 m and moved out by 1 to 3 cm. Measured: the forces flip at 13.2 s at 0.46 m to
  // 8.4 s at 0.48 m; at 0.45 m the map's onset, 13.4 s, falls in the sequence's last
  // 0.15 s, and no flip lasts inside it (before the hands' vertical share, pivot_task.h,
  // they flipped at 13.1 s there).
  constexpr double kLastPart_s = 0.5;  // an onset predicted in it may not show before the end
  for (double x : {0.45, 0.46, 0.47, 0.48}) {
    SCOPED_TRACE("x_m " + std::to_string(x));
    const LoopRun r = run_at(x, 1.0);
    ASSERT_FALSE(std::isnan(r.predicted_t_s));
    if (std::isnan(r.flip_t_s)) {
      // No flip: the map must have put the onset at the sequence's very end.
      EXPECT_GT(r.predicted_t_s, r.t_end_s - kLastPart_s) << "the map predicts a flip the forces do not show";
      EXPECT_EQ(x, 0.45) << "the full step's flip no longer shows: the test pins nothing";
    } else {
      EXPECT_NEAR(r.predicted_t_s, r.flip_t_s, kOnsetTolerance * (r.flip_t_s - r.t0_s));
    }
    // The destabilised loop fails the margins' ripple check on both hands (measured: 19-48 N
    // against the 3 N limit; 0.22 N with the half step).
    EXPECT_FALSE(r.ripple_passed[0]) << r.ripple_p95_N[0];
    EXPECT_FALSE(r.ripple_passed[1]) << r.ripple_p95_N[1];
  }
}

TEST(IkLoop, TheHalfStepKeepsTheMapInsideTheUnitCircle) {
  // The step the IK takes now (IkWeights::step_fraction = 1/2), at the paper's placement
  // and the farthest of the test above: every mode inside the unit circle with a margin,
  // and no flip in the forces.
  for (double x : {0.45, 0.48}) {
    SCOPED_TRACE("x_m " + std::to_string(x));
    const LoopRun r = run_at(x, 0.0);  // 0: the IK's own step
    // The flip mode: at most half way to -1 (the mode is 1 - mu / 2; -1 is twice the mu).
    constexpr double kLeastModeAllowed = -0.5;
    EXPECT_GT(r.least_mode, kLeastModeAllowed);
    EXPECT_LT(r.largest_radius, 1.0);
    EXPECT_TRUE(std::isnan(r.flip_t_s));
    EXPECT_TRUE(r.ripple_passed[0]) << r.ripple_p95_N[0];
    EXPECT_TRUE(r.ripple_passed[1]) << r.ripple_p95_N[1];
    EXPECT_TRUE(r.cop_agreement_passed);
  }
}

}  // namespace
}  // namespace pivotal::sim
