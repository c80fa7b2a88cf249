// Invariants on in every build: Options are validated at the public entry that takes them
// (a user's value: InputError, exit 2 from the command line, naming what is wrong), and a
// programmer error is a PIVOTAL_DEMAND that aborts with its file and condition, Release
// included (this suite runs in the Release and the Debug build).
#include <gtest/gtest.h>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/statics.h"
#include "pivotal/control/force_filter.h"
#include "pivotal/models/error.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/trace.h"

namespace pivotal {
namespace {

TEST(Invariants, PlanOptionsAreValidatedAtPlanPivot) {
  models::PlanOptions o;
  o.sample_period_s = -0.01;
  try {
    models::plan_pivot(models::paper_scenario(), o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "plan options: sample_period_s must be zero (use the control period) or positive");
  }
}

TEST(Invariants, MarginsOptionsAreValidatedAtComputeMargins) {
  analysis::MarginsOptions o;
  o.friction.at_cone_share = 1.5;
  models::Trace t;
  try {
    analysis::compute_margins(t, models::paper_scenario(), o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "margins options: friction.at_cone_share must be in [0, 1)");
  }
}

TEST(Invariants, StaticsOptionsAreValidatedAtObjectStatics) {
  analysis::StaticsOptions o;
  o.gravity_mps2 = 0.0;
  try {
    analysis::object_statics(models::paper_scenario(), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), {}, std::nullopt, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "statics options: gravity must be positive");
  }
}

TEST(InvariantsDeathTest, AProgrammerErrorAbortsNamingTheCondition) {
  // A force filter over no samples: the scenario refuses force_filter_samples < 1, so only
  // a programmer can ask for one.
  EXPECT_DEATH(control::ForceFilter(0), "internal error: .*force_filter.cpp:[0-9]+: failed PIVOTAL_DEMAND\\(samples >= 1\\)");
  models::Trace t;
  t.add_column("t");
  EXPECT_DEATH(t.add_column("t"), "failed PIVOTAL_DEMAND\\(find\\(name\\) < 0\\)");
}

}  // namespace
}  // namespace pivotal
