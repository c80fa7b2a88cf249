// The simulate verdicts are a library function of the trace (analysis::simulate_figures),
// and its margins checks are compute_margins' own: on a synthetic log with known truth
// (the planner's motion held in quasi-static equilibrium, tests/synthetic.h) they agree
// one for one, and the figures are the ones that log was made with.
#include <gtest/gtest.h>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/simulate_checks.h"
#include "pivotal/models/planner.h"
#include "synthetic.h"

namespace pivotal::analysis {
namespace {

// The synthetic log is the plan sampled exactly: its displacement and its pivot vertices
// are the plan's up to rounding of a few rotations.
constexpr double kRoundOff_m = 1e-9;

TEST(SimulateChecks, TheMarginsChecksAreComputeMarginsOwnAndTheFiguresTheLogsTruth) {
  const models::Scenario& sc = models::paper_scenario();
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
