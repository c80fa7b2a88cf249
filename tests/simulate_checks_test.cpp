// The simulate verdicts are a library function of the trace (analysis::simulate_figures),
// and its margins checks are compute_margins' own: on a synthetic log with known truth
// (the planner's motion held in quasi-static equilibrium, tests/synthetic.h) they agree
// one for one, and the figures are the ones that log was made with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/simulate_checks.h"
#include "pivotal/models/planner.h"
#include "synthetic.h"

namespace pivotal::analysis {
namespace {

// The synthetic log is the plan sampled exactly: its displacement and its pivot vertices
// are the plan's up to rounding of a few rotations.
constexpr double kRoundOff_m = 1e-9;
// The last sample before a step's end is short of its angle by the quintic profile's
// 10 (dt / T)^3: under 1e-7 of it at the plan's rate, a nanometre of chord.
constexpr double kProfileEnd_m = 1e-8;

TEST(SimulateChecks, TheMarginsChecksAreComputeMarginsOwnAndTheFiguresTheLogsTruth) {
  models::Scenario sc = models::paper_scenario();
  sc.object.corner_radius_m = 0.0;  // the plan's box, sharp-cornered: it pivots on its corners
  const models::Plan plan = models::plan_pivot(sc);
  testing::SyntheticOptions so;
  so.floor_force = true;
  so.zmp = true;
  const models::Trace trace = testing::synthetic_trace(sc, plan, so);
  const MarginsSummary m = compute_margins(trace, sc);
  models::SimulationRecord outcome;  // the log starts with the sequence
  const SimulateFigures f = simulate_figures(sc, plan, trace, outcome, m);

  std::vector<Check> from_margins;
  for (const Check& c : f.checks)
    if (c.name.rfind("margins: ", 0) == 0) from_margins.push_back(c);
  ASSERT_EQ(from_margins.size(), m.checks.size());
  for (std::size_t k = 0; k < m.checks.size(); ++k) {
    EXPECT_EQ(from_margins[k].name, "margins: " + m.checks[k].name);
    EXPECT_EQ(from_margins[k].value, m.checks[k].value) << m.checks[k].name;
    EXPECT_EQ(from_margins[k].limit, m.checks[k].limit) << m.checks[k].name;
    EXPECT_EQ(from_margins[k].passed, m.checks[k].passed) << m.checks[k].name;
    EXPECT_EQ(from_margins[k].detail, m.checks[k].detail) << m.checks[k].name;
  }
  EXPECT_LT((f.displacement_m - plan.displacement_m).norm(), kRoundOff_m);
  EXPECT_LT(f.max_vertex_slip_m, kRoundOff_m);
}

// The slip check follows where a rounded corner touches, its rounding's centre, inset by
// r along each of the corner's three faces: on the plan's motion (the box turning about its
// sharp corner) that centre moves along a circle about the vertical through the corner
// while the box rotates by theta, the chord 2 d sin(theta / 2), d its horizontal distance
// from the corner (r sqrt(2) on a level box; the box is inclined while it rotates).
TEST(SimulateChecks, TheSlipCheckFollowsTheRoundedCornersCentre) {
  models::Scenario sc = models::paper_scenario();
  constexpr double r = 0.002;
  sc.object.corner_radius_m = r;
  const models::Plan plan = models::plan_pivot(sc);
  const models::Trace trace = testing::synthetic_trace(sc, plan, {});
  models::SimulationRecord outcome;
  const SimulateFigures f = simulate_figures(sc, plan, trace, outcome, compute_margins(trace, sc));
  const auto& ts = trace.column("t");
  int rotations = 0;
  for (const models::PlannedStep& st : plan.steps) {
    if (st.step.type != models::StepType::Rotate) continue;
    ++rotations;
    const Eigen::Vector3d v_O = models::vertex_position_O(sc.object, st.step.vertex);
    const Eigen::Vector3d inset_O(v_O.x() > 0 ? -r : r, v_O.y() > 0 ? -r : r, r);
    const double d = (plan.R_WO[st.first_sample] * inset_O).head<2>().norm();
    // Its largest drift, at its end (the next step's start measures from there).
    double largest = 0.0;
    for (std::size_t k = 0; k < ts.size(); ++k)
      if (ts[k] >= st.t_start_s && ts[k] < st.t_end_s) largest = std::max(largest, f.vertex_drift_m[k]);
    const double theta = std::abs(st.step.angle_rad);
    EXPECT_NEAR(largest, 2.0 * d * std::sin(theta / 2.0), kProfileEnd_m) << "step " << st.index;
  }
  EXPECT_GT(rotations, 0);
}

TEST(SimulateChecks, AFallIsAFailedCheckWithItsReason) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  const models::Trace trace = testing::synthetic_trace(sc, plan, {});
  models::SimulationRecord outcome;
  outcome.fell = true;
  outcome.fell_t_s = 4.25;
  outcome.fell_reason = "the base tilted 31 deg from vertical";
  const SimulateFigures f = simulate_figures(sc, plan, trace, outcome, compute_margins(trace, sc));
  ASSERT_FALSE(f.checks.empty());
  EXPECT_EQ(f.checks[0].name, "robot stays up");
  EXPECT_FALSE(f.checks[0].passed);
  EXPECT_NE(f.checks[0].detail.find("the base tilted 31 deg"), std::string::npos) << f.checks[0].detail;
}

}  // namespace
}  // namespace pivotal::analysis
