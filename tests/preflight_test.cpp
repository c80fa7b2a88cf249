// The preflight (analysis/preflight.h) against what it did not compute: the squeeze a
// symmetric grasp needs in closed form, its linearity in the object's mass, the grip loop's
// limit from the mechanics' own model (which control_test runs the controller against), and
// through the command line: a refused task exits 1 with its one sentence and nothing
// simulated.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "pivotal/analysis/preflight.h"
#include "pivotal/mechanics/grip_loop.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "support.h"

namespace pivotal::analysis {
namespace {

// Floating-point rounding in a 3 x 6 least-norm solve of entries of order 1-100.
constexpr double kSolveTolerance_N = 1e-9;

TEST(PreflightSqueeze, ASymmetricGraspNeedsTheWeightsMomentOverTwiceTheHandsHeightAndMu) {
  // The vertex at the origin, the palms at (0, -+a, h) on faces whose normals are -+y, the
  // CoM at (c, 0, z): the weight's moment about the vertex is (0, c W, 0); by symmetry the
  // least-norm palm forces are equal, f = (-c W / (2 h), 0, 0) each, tangential to both
  // faces, so each palm must squeeze c W / (2 h mu).
  const double a = 0.175, h = 0.62, c = 0.1, z = 0.6, W = 29.42;
  const Eigen::Vector3d rR(0, -a, h), rL(0, a, h), rg(c, 0, z), nR(0, 1, 0), nL(0, -1, 0);
  for (const double mu : {1.0, 0.5, 0.8}) {
    EXPECT_NEAR(least_norm_squeeze_N(rR, rL, rg, nR, nL, W, mu), c * W / (2 * h * mu), kSolveTolerance_N) << mu;
  }
  // The CoM over the vertex: no moment, nothing to squeeze.
  EXPECT_NEAR(least_norm_squeeze_N(rR, rL, Eigen::Vector3d(0, 0, z), nR, nL, W, 1.0), 0.0, kSolveTolerance_N);
}

TEST(Preflight, TheNeedScalesWithTheMassAndTheDerivedGripIsFourTimesIt) {
  models::Scenario sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  const Preflight p = preflight(sc, plan);
  ASSERT_TRUE(p.feasible) << p.headline;
  EXPECT_EQ(p.grip_source, "scenario");  // the paper sets its 25 N
  EXPECT_EQ(p.grip_N, 25.0);
  EXPECT_GT(p.vertex_samples, 0u);
  // The weight's moment, and so the least-norm forces, are linear in the mass: twice the
  // mass, twice the need (the plan is the same: it is kinematic).
  models::Scenario heavy = sc;
  heavy.object.mass_kg = 2.0 * sc.object.mass_kg;
  heavy.key_lines.erase("grasp.impedance.force_N");  // the grip not set: derived
  const Preflight q = preflight(heavy, plan);
  EXPECT_NEAR(q.required_squeeze_N, 2.0 * p.required_squeeze_N, 1e-9 * p.required_squeeze_N);
  EXPECT_EQ(q.grip_source, "derived");
  EXPECT_DOUBLE_EQ(q.grip_N, std::max(PreflightOptions{}.min_grip_N, PreflightOptions{}.grip_safety_factor * q.required_squeeze_N));
  EXPECT_EQ(with_preflight_grip(heavy, q).grasp.impedance.force_N, q.grip_N);
  EXPECT_EQ(with_preflight_grip(sc, p).grasp.impedance.force_N, 25.0);
}

TEST(PreflightFloor, TheHandsNetForceThatHoldsAMomentAndTheFloorsShareOfFriction) {
  // A moment m = (0, M_y, 0) about the vertex from hands at r = (0, 0, h): the least-norm
  // force is (M_y / h, 0, 0) (r x F = m), the floor's reaction (-M_y / h, 0, W), its share
  // of the friction (M_y / h) / (mu W).
  const double My = 6.0, h = 0.6, W = 49.0;
  for (const double mu : {0.4, 0.8}) {
    EXPECT_NEAR(floor_use(Eigen::Vector3d(0, My, 0), Eigen::Vector3d(0, 0, h), W, mu), (My / h) / (mu * W), 1e-12) << mu;
  }
  // A roll moment held across the faces adds its push: (M_x, M_y) from the same point.
  const double Mx = -8.0;
  EXPECT_NEAR(floor_use(Eigen::Vector3d(Mx, My, 0), Eigen::Vector3d(0, 0, h), W, 0.5), std::hypot(Mx, My) / h / (0.5 * W), 1e-12);
  // A force that would lift the object off the floor: the floor cannot give it.
  EXPECT_TRUE(std::isinf(floor_use(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, h), -1.0, 0.5)));
}

TEST(PreflightFloor, TheGripsModeFollowsTheFloorsFrictionWhereTheScenarioSetsNone) {
  // The paper names its impedance hand: kept, whatever the floor.
  models::Scenario sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  const Preflight p = preflight(sc, plan);
  EXPECT_EQ(p.mode_source, "scenario");
  EXPECT_FALSE(p.both_hands);
  // Without the key the mode is derived: on the paper's floor (mu 0.8) one hand; on a floor
  // half as slippery the same plan's one-hand share doubles (the share is 1 / mu), and past
  // 0.8 the hands are both on eq. (1). The couple's share is always below the push's.
  models::Scenario open = sc;
  open.key_lines.erase("grasp.impedance.hand");
  open.key_lines.erase("grasp.impedance.both_hands");
  const Preflight q = preflight(open, plan);
  EXPECT_EQ(q.mode_source, "derived");
  EXPECT_FALSE(q.both_hands);
  EXPECT_NEAR(q.floor_use_one_hand, p.floor_use_one_hand, 1e-12);
  EXPECT_LT(q.floor_use_both_hands, q.floor_use_one_hand);
  models::Scenario slippery = open;
  slippery.floor.friction = 0.8 * q.floor_use_one_hand / (PreflightOptions{}.max_floor_use + 0.05);
  const Preflight r = preflight(slippery, plan);
  EXPECT_NEAR(r.floor_use_one_hand, q.floor_use_one_hand * 0.8 / slippery.floor.friction, 1e-9);
  EXPECT_TRUE(r.both_hands) << r.mode_why;
  EXPECT_TRUE(with_preflight_grip(slippery, r).grasp.impedance.both_hands);
  EXPECT_FALSE(with_preflight_grip(sc, p).grasp.impedance.both_hands);
  // The family's box_04 (5 kg, floor 0.5): 1.02 by the one-hand model and 0.53 by the
  // couple's, as a second computation from its plan.csv (object pose, CoM and palms, in a
  // script of the note) gave.
  const models::Scenario b4 = models::load_scenario(testing::source_path("tests/data/family/box_04.yaml"));
  const Preflight f = preflight(b4, models::plan_pivot(b4));
  EXPECT_NEAR(f.floor_use_one_hand, 1.02, 0.005);
  EXPECT_NEAR(f.floor_use_both_hands, 0.53, 0.005);
  EXPECT_TRUE(f.both_hands);
}

// The landings (analysis/preflight.h): the chosen mode's statics times its landing factor
// within the floor's friction. Box_08 (3.5 kg, floor 0.45, both hands derived): the couple's
// use computed here by a second algorithm (the hands' least-norm net force from the SVD
// pseudo-inverse of r's cross-product matrix, not the closed form m x r / |r|^2), the
// refusal's figure 2.05 times that, the friction it names mu times that (rounded up); and the boundary where
// the model puts it, the use going as 1 / mu: a floor 1 % above that friction passes, 1 %
// below is refused.
TEST(PreflightFloor, TheLandingsNeedTwiceTheCouplesStaticsWithBothHandsAndMore) {
  const models::Scenario b8 = models::load_scenario(testing::source_path("tests/data/family/box_08.yaml"));
  const models::Plan plan = models::plan_pivot(b8);
  const Preflight p = preflight(b8, plan);
  ASSERT_TRUE(p.both_hands) << p.mode_why;
  double use = 0.0;
  const double W = b8.object.mass_kg * kStandardGravity_mps2;
  for (const models::PlannedStep& st : plan.steps)
    for (std::size_t k = st.first_sample; k <= st.last_sample; ++k) {
      const Eigen::Matrix3d& R = plan.R_WO[k];
      if (!models::on_vertex_alone(b8.object, R, plan.p_WO[k], st.step.vertex, PreflightOptions{}.lifted_m)) continue;
      const Eigen::Vector3d v = plan.p_WO[k] + R * models::vertex_position_O(b8.object, st.step.vertex);
      const Eigen::Vector3d r = 0.5 * (plan.p_WRH[k] + plan.p_WLH[k]) - v, rg = plan.p_WOcm[k] - v;
      Eigen::Vector3d m = -rg.cross(Eigen::Vector3d(0.0, 0.0, -W));
      m -= m.dot(R.col(0)) * R.col(0);  // the couple of the vertical forces takes the moment about the faces' normal
      Eigen::Matrix3d S;
      S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;  // S f = r x f
      const Eigen::Vector3d F = S.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(m);
      const Eigen::Vector3d Rf = Eigen::Vector3d(0.0, 0.0, W) - F;
      use = std::max(use, std::hypot(Rf.x(), Rf.y()) / (b8.floor.friction * Rf.z()));
    }
  constexpr double kSvdRounding = 1e-9;
  EXPECT_NEAR(p.floor_use_both_hands, use, kSvdRounding);
  EXPECT_NEAR(p.floor_use_both_hands, 0.673, 0.0005);  // as summary.json has it
  EXPECT_NEAR(p.floor_landing_use, 2.05 * use, 2.05 * kSvdRounding);
  EXPECT_FALSE(p.feasible);
  char mu[32];
  std::snprintf(mu, sizeof mu, "a floor of mu %.2f or more", std::ceil(100.0 * b8.floor.friction * 2.05 * use) / 100.0);
  EXPECT_NE(p.headline.find(mu), std::string::npos) << p.headline;
  EXPECT_EQ(std::string(mu), "a floor of mu 0.63 or more");  // 0.6209, rounded up: 0.62 would be refused
  models::Scenario b = b8;
  b.floor.friction = 1.01 * 0.45 * p.floor_landing_use;
  const Preflight above = preflight(b, plan);
  EXPECT_TRUE(above.both_hands);  // the one-hand push still over 0.8 there
  EXPECT_TRUE(above.feasible) << above.headline;
  EXPECT_NEAR(above.floor_landing_use, 1.0 / 1.01, 1e-9);
  b.floor.friction = 0.99 * 0.45 * p.floor_landing_use;
  EXPECT_FALSE(preflight(b, plan).feasible);
  // With one impedance hand, as a scenario sets it: the push's model times 1.2.
  models::Scenario one = b8;
  one.key_lines["grasp.impedance.hand"] = 1;
  one.grasp.impedance.both_hands = false;
  const Preflight q = preflight(one, plan);
  EXPECT_FALSE(q.both_hands);
  EXPECT_NEAR(q.floor_landing_use, 1.2 * q.floor_use_one_hand, 1e-12);
  EXPECT_FALSE(q.feasible);
  EXPECT_NE(q.headline.find("with one impedance hand the plan's statics use at most 1.18"), std::string::npos) << q.headline;
  // A floor without friction: nothing holds the vertex, said as such.
  models::Scenario ice = b8;
  ice.floor.friction = 0.0;
  const Preflight z = preflight(ice, plan);
  EXPECT_FALSE(z.feasible);
  EXPECT_EQ(z.headline, "the floor has no friction (mu 0): nothing holds the pivot vertex");
}

TEST(Preflight, RefusesWithTheFigureAndTheCapacityItNames) {
  const models::Scenario paper = models::paper_scenario();
  // A grip below the need: no controller holds the object.
  {
    models::Scenario sc = paper;
    sc.object.mass_kg = 20.0;
    sc.grasp.impedance.force_N = 25.0;  // set (the paper's key line stands)
    const models::Plan plan = models::plan_pivot(sc);
    const Preflight p = preflight(sc, plan);
    ASSERT_GT(p.required_squeeze_N, 25.0);
    EXPECT_FALSE(p.feasible);
    EXPECT_EQ(p.headline.rfind("each palm must squeeze ", 0), 0u) << p.headline;
    EXPECT_NE(p.headline.find("to hold 20 kg at mu 1"), std::string::npos) << p.headline;
    EXPECT_NE(p.headline.find("the grip is set to 25 N"), std::string::npos) << p.headline;
  }
  // A need that asks more than a hand gives.
  {
    models::Scenario sc = paper;
    sc.object.mass_kg = 20.0;
    sc.key_lines.erase("grasp.impedance.force_N");
    const Preflight p = preflight(sc, models::plan_pivot(sc));
    ASSERT_GT(PreflightOptions{}.grip_safety_factor * p.required_squeeze_N, PreflightOptions{}.max_grip_N);
    EXPECT_FALSE(p.feasible);
    EXPECT_NE(p.headline.find("a hand squeezes at most 150 N"), std::string::npos) << p.headline;
  }
  // Palms too slippery for the grip as built.
  {
    models::Scenario sc = paper;
    sc.grasp.friction = 0.3;
    const Preflight p = preflight(sc, models::plan_pivot(sc));
    EXPECT_FALSE(p.feasible);
    EXPECT_NE(p.headline.find("the palms' friction 0.3 is below the 0.5"), std::string::npos) << p.headline;
  }
  // Impedance gains that cannot settle on the palm: the limit is the mechanics' model's.
  {
    models::Scenario sc = paper;
    sc.grasp.impedance.mass_kg = 12.0;
    sc.grasp.impedance.damping_Ns_per_m = 100.0;
    const Preflight p = preflight(sc, models::plan_pivot(sc));
    const double limit = mechanics::grip_loop_stiffness_limit({12.0, 100.0, sc.control.period_s, sc.control.force_filter_samples});
    const double palm = mechanics::palm_contact_stiffness_N_per_m(sc.simulation.hand_box.stiffness_N_per_m1_5, 25.0);
    ASSERT_LT(limit, palm);
    EXPECT_FALSE(p.feasible);
    EXPECT_NEAR(p.grip_loop_stiffness_limit_N_per_m, limit, 1e-9 * limit);
    char figures[128];
    std::snprintf(figures, sizeof figures, "settles only on faces softer than %.0f N/m; the palm is %.0f N/m", limit, palm);
    EXPECT_NE(p.headline.find(figures), std::string::npos) << p.headline;
    EXPECT_GT(p.grip_loop_radius, 1.0);
  }
}

// Through `simulate`: exit 1, the sentence as the line's reason, summary.json saying the
// task was not simulated and why, no trace.
TEST(PreflightCli, ARefusedTaskIsNotSimulated) {
  testing::ScratchDir d;
  const auto sc = d.write("slippery.yaml", "version: 1\nname: slippery\ngrasp: {friction: 0.3}\n");
  const auto out = d.path() / "o";
  const auto r = testing::run_pivotal({"simulate", sc.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("pivotal simulate: the task cannot be done: the palms' friction 0.3 is below the 0.5"), std::string::npos)
      << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
  EXPECT_FALSE(s["simulated"].get<bool>());
  EXPECT_FALSE(s["preflight"]["feasible"].get<bool>());
  EXPECT_FALSE(s["passed"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(out / "trace.csv"));
  // `plan` says the same, and exits 1.
  const auto p = testing::run_pivotal({"plan", sc.string(), "--out", (d.path() / "p").string()});
  EXPECT_EQ(p.exit_code, 1) << p.err;
  EXPECT_NE(p.err.find("the task cannot be done"), std::string::npos) << p.err;
}

}  // namespace
}  // namespace pivotal::analysis
