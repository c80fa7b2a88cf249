// Identification on synthetic logs with known truth. Generator: tests/synthetic.cpp
// (the planner's motion of the paper's sequence; hand forces solved for quasi-static
// equilibrium with the TRUE mass and CoM below; Gaussian force noise; spikes of
// 15-40 N in random directions on a share of the hand-force samples); seeds stated
// per test. Scores are errors against that truth.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "../estimation/src/sliding_median.h"
#include "pivotal/analysis/motion.h"
#include "pivotal/estimation/identify.h"
#include "pivotal/models/error.h"
#include <nlohmann/json.hpp>

#include "degrade.h"
#include "support.h"
#include "synthetic.h"

namespace pivotal::estimation {
namespace {

const Eigen::Vector3d kTrueCom_O(0.03, -0.05, 0.52);  // off-centre, inside the 0.2 x 0.35 x 1.2 m box
constexpr double kTrueMass_kg = 3.4;                   // the scenario says 3.0: the log must say 3.4
// Acceptance 1: mass within 3 %, CoM within 1 cm horizontally and 2 cm vertically.
constexpr double kMassRel = 0.03, kComHorizontal_m = 0.01, kComVertical_m = 0.02;

// The synthetic logs hold the object in quasi-static equilibrium while the plan moves it
// (no inertia in the generator): they are fitted with the model they were made with.
IdentifyOptions quasi() {
  IdentifyOptions o;
  o.dynamics = false;
  // The generator puts the floor reaction exactly at the geometric vertex.
  o.contact_offset_sigma_m = 1e-6;
  return o;
}

testing::SyntheticOptions noisy(std::uint64_t seed) {
  testing::SyntheticOptions o;
  o.true_mass_kg = kTrueMass_kg;
  o.true_com_O = kTrueCom_O;
  o.force_noise_N = 0.3;
  o.spike_fraction = 0.02;
  o.seed = seed;
  return o;
}

using testing::paper_log;

// A log's only defect: motion-capture orientation noise (tests/degrade.h), every row kept.
testing::DegradeOptions orientation_noise_only(double deg, std::uint64_t seed) {
  testing::DegradeOptions d;
  d.drop_simulator_columns = false;
  d.rate_hz = 0.0;
  d.drop_fraction = 0.0;
  d.position_noise_m = 0.0;
  d.force_noise_N = 0.0;
  d.couple_noise_Nm = 0.0;
  d.bias_right_N.setZero();
  d.time_jitter_s = 0.0;
  d.orientation_noise_deg = deg;
  d.seed = seed;
  return d;
}

double horiz(const Solution& s) {
  return std::hypot(s.com.value[0].value() - kTrueCom_O.x(), s.com.value[1].value() - kTrueCom_O.y());
}

// A noise-free, consistent log gives the truth up to the pose smoothing: the quadratic
// fit over +-0.15 s of the planner's quintic steps moves the pose by ~1e-5 rad, which
// measured 1e-4 kg and 0.1 mm on the paper sequence.
constexpr double kSmoothedExactMass_kg = 5e-4, kSmoothedExactCom_m = 3e-4;
void expect_exact(const Solution& s) {
  EXPECT_NEAR(*s.mass.value, kTrueMass_kg, kSmoothedExactMass_kg);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(*s.com.value[static_cast<std::size_t>(k)], kTrueCom_O[k], kSmoothedExactCom_m);
}

// How far the CoM estimate is outside the acceptance tolerances: above 1, it misses them.
double tolerance_miss(const Solution& s) {
  return std::hypot(horiz(s) / kComHorizontal_m, (*s.com.value[2] - kTrueCom_O.z()) / kComVertical_m);
}

TEST(Identify, PaperSequenceWithNoiseAndSpikes) {
  const auto& sc = models::paper_scenario();
  const IdentifySummary r = identify_object(paper_log(noisy(11)), sc, quasi());
  ASSERT_TRUE(r.robust.mass.identifiable) << r.robust.mass.reason;
  ASSERT_TRUE(r.robust.com.identifiable) << r.robust.com.reason;
  EXPECT_NEAR(*r.robust.mass.value, kTrueMass_kg, kMassRel * kTrueMass_kg);
  EXPECT_LT(horiz(r.robust), kComHorizontal_m);
  EXPECT_NEAR(*r.robust.com.value[2], kTrueCom_O.z(), kComVertical_m);
  EXPECT_EQ(r.robust.first_moments.size(), 2u);  // near-right and near-left
  // The 15-40 N spikes on 2 % of the samples are caught by the Hampel filter first.
  EXPECT_GT(r.excluded_spikes, 0u);
  EXPECT_EQ(r.excluded_face > 0, true);
  EXPECT_TRUE(r.converged) << r.solver_message;
}

TEST(Identify, NoiseFreeLogIsExact) {
  // Without noise every estimator must return the truth to rounding.
  testing::SyntheticOptions o;
  o.true_mass_kg = kTrueMass_kg;
  o.true_com_O = kTrueCom_O;
  const IdentifySummary r = identify_object(paper_log(o), models::paper_scenario(), quasi());
  expect_exact(r.robust);
  EXPECT_NEAR(*r.closed_form.mass.value, kTrueMass_kg, kSmoothedExactMass_kg);
}

TEST(Identify, DynamicLogNeedsTheInertia) {
  // A noise-free log whose hands also supply the object's inertial wrench (the planner's
  // quintic steps, peak ~0.5 rad/s^2): with the Newton-Euler model identify returns the
  // truth up to the smoothing differentiator; the quasi-static model misses it.
  testing::SyntheticOptions o;
  o.true_mass_kg = kTrueMass_kg;
  o.true_com_O = kTrueCom_O;
  o.dynamics = true;
  IdentifyOptions nd = quasi(), dyn = quasi();
  dyn.dynamics = true;
  const IdentifySummary with = identify_object(paper_log(o), models::paper_scenario(), dyn);
  const IdentifySummary without = identify_object(paper_log(o), models::paper_scenario(), nd);
  expect_exact(with.robust);
  // The inertia's share on this slow sequence (measured: CoM height +1.3 mm, mass +1.3 g):
  // the quasi-static fit is off by more than three times the smoothing's own error.
  ASSERT_TRUE(without.robust.com.value[2]) << without.robust.com.reason;
  EXPECT_GT(std::abs(*without.robust.com.value[2] - kTrueCom_O.z()), 3 * kSmoothedExactCom_m);
}

TEST(Identify, PalmCouplesInTheLogAreUsedAndMatter) {
  // Palms exert couples besides their forces: 0.15 N m each about the face normal, as the
  // simulated palms do. Logged, the identification is exact; unlogged, the moment about the
  // palms' normals is left out (a palm's torsion is unknown), so the couples bias nothing,
  // c_x (which that moment carries) is coarser, and a warning says so with the sigma the
  // couples would bring. Put into the balance as if zero (the estimator before), the same
  // couples moved the CoM by more than the tolerance (0.3 N m / (3 kg g) = 10 mm).
  testing::SyntheticOptions o;
  o.true_mass_kg = kTrueMass_kg;
  o.true_com_O = kTrueCom_O;
  o.couple_right_O = Eigen::Vector3d(0.0, -0.15, 0.0);
  o.couple_left_O = Eigen::Vector3d(0.0, -0.15, 0.0);
  o.log_couples = true;
  const auto& sc = models::paper_scenario();
  const IdentifySummary with = identify_object(paper_log(o), sc, quasi());
  EXPECT_TRUE(with.hand_couples_logged);
  expect_exact(with.robust);
  EXPECT_TRUE(with.couples.warning.empty());
  o.log_couples = false;
  const IdentifySummary without = identify_object(paper_log(o), sc, quasi());
  EXPECT_FALSE(without.hand_couples_logged);
  ASSERT_TRUE(without.robust.com.value[0]) << without.robust.com.reason;
  EXPECT_LE(tolerance_miss(without.robust), 1.0)
      << "x " << *without.robust.com.value[0] << " z " << without.robust.com.value[2].value_or(NAN);
  EXPECT_NE(without.couples.warning.find("palm couples (rh_t*, lh_t*) are not logged"), std::string::npos)
      << without.couples.warning;
  EXPECT_GT(without.couples.samples_left_out, 0u);
  // The cost, on a log with sensor noise (0.3 N, no spikes): c_x's sigma grows, and the
  // warning predicts the sigma the logged run has within 30 % (issue 27, acceptance 3's
  // tolerance for a prediction from the information matrix).
  constexpr double kPrediction = 0.3;
  testing::SyntheticOptions n = noisy(31);
  n.spike_fraction = 0.0;
  n.couple_right_O = n.couple_left_O = o.couple_right_O;
  const IdentifySummary logged = identify_object(paper_log(n), sc, quasi());
  n.log_couples = false;
  const IdentifySummary unlogged = identify_object(paper_log(n), sc, quasi());
  ASSERT_TRUE(logged.robust.com.value[0] && unlogged.robust.com.value[0]) << unlogged.robust.com.reason;
  EXPECT_GT(unlogged.robust.com.std[0], 2.0 * logged.robust.com.std[0]);
  EXPECT_LT(std::abs(*unlogged.robust.com.value[0] - kTrueCom_O.x()), 4.0 * unlogged.robust.com.std[0]);
  EXPECT_NEAR(unlogged.couples.sigma_if_logged[1], logged.robust.com.std[0], kPrediction * logged.robust.com.std[0]);
}

TEST(Identify, LoggedFloorContactPointIsTheMomentPoint) {
  // A rounded corner touching 1 cm beside its geometric vertex: with the floor's contact
  // point logged the identification is exact; without it, the CoM misses the tolerance.
  testing::SyntheticOptions o;
  o.true_mass_kg = kTrueMass_kg;
  o.true_com_O = kTrueCom_O;
  o.contact_offset_W = Eigen::Vector2d(0.01, -0.01);
  o.log_contact_point = true;
  const auto& sc = models::paper_scenario();
  const IdentifySummary with = identify_object(paper_log(o), sc, quasi());
  EXPECT_TRUE(with.contact_point_logged);
  expect_exact(with.robust);
  o.log_contact_point = false;
  const IdentifySummary without = identify_object(paper_log(o), sc, quasi());
  EXPECT_FALSE(without.contact_point_logged);
  EXPECT_GT(tolerance_miss(without.robust), 1.0)
      << "x " << *without.robust.com.value[0] << " z " << *without.robust.com.value[2];
}

TEST(Identify, QuasiStaticFilterLeavesOutWhatThePlanAccelerates) {
  // The plan's angle profile is the quintic s(tau): the object's angular acceleration in a
  // step of angle a and duration T is a s''(tau) / T^2, s'' = 60 tau - 180 tau^2 + 120 tau^3.
  // The 5 deg, 1 s inclines peak at 0.50 rad/s^2, the 15 deg, 3 s rotations at 0.17: a
  // limit of 0.25 leaves out the inclines' fast middles and no rotation sample.
  constexpr double kLimit_radps2 = 0.25;
  // Central differences of the sampled pose against the closed form: a sample either side
  // of each crossing may go either way (4 crossings per incline).
  constexpr std::size_t kBoundarySamples = 2;
  const auto& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  testing::SyntheticOptions o;
  o.true_mass_kg = kTrueMass_kg;
  o.true_com_O = kTrueCom_O;
  const IdentifySummary all = identify_object(paper_log(o), sc, quasi());  // no filter: which samples are on a vertex or edge
  EXPECT_EQ(all.excluded_dynamic, 0u);
  std::size_t expected = 0, crossings = 0;
  for (const auto& st : plan.steps) {
    bool above = false;
    for (std::size_t i = st.first_sample; i <= st.last_sample; ++i) {
      const double tau = (plan.t_s[i] - st.t_start_s) / (st.t_end_s - st.t_start_s);
      const double a = std::abs(st.step.angle_rad) * std::abs(60 * tau - 180 * tau * tau + 120 * tau * tau * tau) /
                       std::pow(st.t_end_s - st.t_start_s, 2);
      if (a > kLimit_radps2 && all.used[i]) ++expected;
      if ((a > kLimit_radps2) != above) ++crossings, above = !above;
    }
  }
  ASSERT_GT(expected, 0u);
  IdentifyOptions opt = quasi();
  opt.max_angular_acceleration_radps2 = kLimit_radps2;
  const IdentifySummary r = identify_object(paper_log(o), sc, opt);
  // The smoothed angular acceleration (quartic over +-0.4 s) spreads each peak: the
  // filter leaves out at least the samples the plan's closed form puts over the limit.
  EXPECT_GE(static_cast<double>(r.excluded_dynamic) + static_cast<double>(kBoundarySamples * crossings),
            static_cast<double>(expected));
  (void)all;
  // What is left is still exact up to the smoothing (quasi-static by construction).
  EXPECT_NEAR(*r.robust.mass.value, kTrueMass_kg, kSmoothedExactMass_kg);
}

models::Scenario one_vertex_scenario() {
  // Incline on near-right, turn, set down: one pivot vertex only.
  return models::parse_scenario(
      "version: 1\npivot:\n  steps:\n"
      "    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: 5, duration_s: 1}\n"
      "    - {type: rotate, vertex: near-right, angle_deg: -15, duration_s: 3}\n"
      "    - {type: incline_back, vertex: near-right, angle_deg: -5, duration_s: 1}\n",
      "one-vertex.yaml");
}

TEST(Identify, OneVertexWithoutForcePlateCannotSeparateMassAndCom) {
  const models::Scenario sc = one_vertex_scenario();
  const IdentifySummary r = identify_object(paper_log(noisy(12), sc), sc, quasi());
  EXPECT_FALSE(r.robust.mass.identifiable);
  EXPECT_FALSE(r.robust.mass.value.has_value());
  EXPECT_FALSE(r.robust.com.identifiable);
  for (const auto& v : r.robust.com.value) EXPECT_FALSE(v.has_value());
  EXPECT_NE(r.robust.mass.reason.find("M (c - v)"), std::string::npos) << r.robust.mass.reason;
  EXPECT_GE(r.null_space_dimension, 1);
  // What is identifiable is reported with its value: M (c - v) about near-right.
  ASSERT_EQ(r.robust.first_moments.size(), 1u);
  const FirstMoment& fm = r.robust.first_moments[0];
  EXPECT_EQ(fm.vertex, models::Vertex::NearRight);
  ASSERT_TRUE(fm.value.identifiable) << fm.value.reason;
  const Eigen::Vector3d truth = kTrueMass_kg * (kTrueCom_O - models::vertex_position_O(sc.object, models::Vertex::NearRight));
  for (int k = 0; k < 3; ++k) {
    // Within 4 standard deviations of the truth (and the deviations are small).
    const auto kk = static_cast<std::size_t>(k);
    EXPECT_NEAR(*fm.value.value[kk], truth[k], 4 * fm.value.std[kk] + 1e-9) << k;
    EXPECT_LT(fm.value.std[kk], 0.05 * truth.norm()) << k;
  }
}

TEST(Identify, OneVertexWithForcePlateDeterminesTheMass) {
  const models::Scenario sc = one_vertex_scenario();
  testing::SyntheticOptions o = noisy(13);
  o.floor_force = true;
  const IdentifySummary r = identify_object(paper_log(o, sc), sc, quasi());
  ASSERT_TRUE(r.robust.mass.identifiable) << r.robust.mass.reason;
  EXPECT_NEAR(*r.robust.mass.value, kTrueMass_kg, kMassRel * kTrueMass_kg);
  EXPECT_NE(r.robust.mass.reason.find("force plate"), std::string::npos);
  // One 5 deg incline leaves the CoM height poorly determined (sigma ~2 cm): the
  // horizontal components are precise, the height reported as coarse (not precise, with
  // its sigma and why), within 4 of its sigma of the truth.
  ASSERT_TRUE(r.robust.com.component_precise[0] && r.robust.com.component_precise[1]) << r.robust.com.reason;
  EXPECT_LT(horiz(r.robust), kComHorizontal_m);
  EXPECT_GT(r.robust.com.std[2], IdentifyOptions{}.max_sigma_com_vertical_m);
  ASSERT_TRUE(r.robust.com.value[2].has_value()) << r.robust.com.reason;
  EXPECT_FALSE(r.robust.com.component_precise[2]);
  EXPECT_LT(std::abs(*r.robust.com.value[2] - kTrueCom_O.z()), 4.0 * r.robust.com.std[2]);
  EXPECT_NE(r.robust.com.reason.find("coarser than the 12 mm a precise vertical CoM needs"), std::string::npos) << r.robust.com.reason;
}

TEST(Identify, OneVertexWithMassPriorTheComFollows) {
  const models::Scenario sc = one_vertex_scenario();
  IdentifyOptions opt = quasi();
  opt.max_sigma_com_vertical_m = 0.0;  // the height is coarse here (~2 cm); this test follows the prior into it
  opt.mass_prior = MassPrior{kTrueMass_kg, 0.02};
  const IdentifySummary r = identify_object(paper_log(noisy(14), sc), sc, opt);
  ASSERT_TRUE(r.robust.mass.identifiable);
  EXPECT_NEAR(*r.robust.mass.value, kTrueMass_kg, 3 * 0.02);
  // The log adds nothing to the prior on M; the reported sigma may only be wider (the
  // sandwich and the autocorrelation inflation).
  EXPECT_GE(r.robust.mass.std, 0.02 * 0.99);
  EXPECT_LE(r.robust.mass.std, 0.02 * 1.25);
  ASSERT_TRUE(r.robust.com.identifiable) << r.robust.com.reason;
  EXPECT_LT(horiz(r.robust), kComHorizontal_m);
  EXPECT_NEAR(*r.robust.com.value[2], kTrueCom_O.z(), kComVertical_m);
  // A wrong prior moves the CoM with it: c = m_v / M + v stays consistent with the moments.
  opt.mass_prior = MassPrior{2.0 * kTrueMass_kg, 0.02};
  const IdentifySummary wrong = identify_object(paper_log(noisy(14), sc), sc, opt);
  const Eigen::Vector3d v = models::vertex_position_O(sc.object, models::Vertex::NearRight);
  EXPECT_NEAR(*wrong.robust.com.value[0] - v.x(), (kTrueCom_O.x() - v.x()) / 2, 0.01);
}

TEST(Identify, IntervalsAreHonestOverFiftySeeds) {
  // Acceptance 3: the 95 % intervals (+-1.96 std) cover the truth 85-100 % of the time,
  // for the mass and for each CoM component.
  const auto& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  int covered_mass = 0, covered_com[3] = {0, 0, 0};
  constexpr int kSeeds = 50;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const IdentifySummary r = identify_object(testing::synthetic_trace(sc, plan, noisy(1000 + seed)), sc, quasi());
    covered_mass += std::abs(*r.robust.mass.value - kTrueMass_kg) <= 1.96 * r.robust.mass.std;
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      covered_com[k] += std::abs(*r.robust.com.value[kk] - kTrueCom_O[k]) <= 1.96 * r.robust.com.std[kk];
    }
  }
  const auto in_range = [](int c) { return c >= 0.85 * kSeeds && c <= kSeeds; };
  EXPECT_TRUE(in_range(covered_mass)) << covered_mass << " of " << kSeeds;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(in_range(covered_com[k])) << "com " << k << ": " << covered_com[k];
}

TEST(Identify, ACleanTwoVertexLogGivesTheMassAndTheHeight) {
  // Issue 27, acceptance 2: the paper's two-vertex sequence logged cleanly as a robot logs
  // it (no force plate, no contact point; the object's own dynamics in the forces, 0.5 N of
  // wrist noise, 2 % force spikes): the mass within 2 %, and the CoM height reported
  // (precise or coarse) within 2.5 of its sigma. Over five seeds.
  constexpr double kMassShare = 0.02, kHeightSigmas = 2.5;
  for (std::uint64_t seed = 51; seed <= 55; ++seed) {
    testing::SyntheticOptions o = noisy(seed);
    o.dynamics = true;
    o.force_noise_N = 0.5;
    const IdentifySummary r = identify_object(paper_log(o), models::paper_scenario());
    ASSERT_TRUE(r.robust.mass.value) << seed << ": " << r.robust.mass.reason;
    EXPECT_NEAR(*r.robust.mass.value, kTrueMass_kg, kMassShare * kTrueMass_kg) << seed << ": sigma " << r.robust.mass.std;
    ASSERT_TRUE(r.robust.com.value[2]) << seed << ": " << r.robust.com.reason;
    EXPECT_LE(std::abs(*r.robust.com.value[2] - kTrueCom_O.z()), kHeightSigmas * r.robust.com.std[2])
        << seed << ": " << *r.robust.com.value[2] << " +- " << r.robust.com.std[2];
    std::printf("seed %d: mass %.4f +- %.4f (%+.2f %%), height %.4f +- %.4f (%+.2f sigma), %s\n", static_cast<int>(seed),
                *r.robust.mass.value, r.robust.mass.std, 100.0 * (*r.robust.mass.value / kTrueMass_kg - 1.0),
                *r.robust.com.value[2], r.robust.com.std[2], (*r.robust.com.value[2] - kTrueCom_O.z()) / r.robust.com.std[2],
                r.instruments ? "instruments" : "plain");
  }
}

TEST(Identify, FaceContactWithAPlateUsesItsForceRowsOnly) {
  // The box on its face the whole log (a rotate step of 1e-4 deg), a force plate logged and
  // no contact point: no moment holds about a point the log gives (the face's reaction acts
  // anywhere on it), so those samples enter through the plate's force balance alone: the
  // mass is the plate's (noise-free: within 1e-3), the CoM undetermined.
  constexpr double kNoiseFreeMassRel = 1e-3;
  const models::Scenario sc = models::parse_scenario(
      "version: 1\npivot:\n  steps:\n    - {type: rotate, vertex: near-right, angle_deg: 0.0001, duration_s: 1}\n", "f.yaml");
  testing::SyntheticOptions o;
  o.true_mass_kg = kTrueMass_kg;
  o.true_com_O = kTrueCom_O;
  o.floor_force = true;
  IdentifyOptions opt = quasi();
  opt.contact_check_force_N = 0.0;  // the plan's hands stay at the inclined points, off this box's faces
  const IdentifySummary r = identify_object(paper_log(o, sc), sc, opt);
  EXPECT_GT(r.samples_face, 0u);
  EXPECT_EQ(r.samples_vertex + r.samples_edge, 0u);
  ASSERT_TRUE(r.robust.mass.value) << r.robust.mass.reason;
  EXPECT_NEAR(*r.robust.mass.value, kTrueMass_kg, kNoiseFreeMassRel * kTrueMass_kg);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_FALSE(r.robust.com.value[k]) << k;
}

TEST(Identify, ACleanPoseKeepsThePlainFitsPrecision) {
  // The instruments cost precision (the half-rate pose fits are noisier) and buy nothing
  // where the pose is clean: with the default options a log whose orientation scatters by
  // less than max_orientation_noise_plain_rad is fitted by plain least squares, its sigma
  // that of errors_in_variables off (within 10 %: the issue's; here identical), and the
  // same log with 0.5 deg of pose noise by the instruments.
  constexpr double kSameSigma = 0.10;
  testing::SyntheticOptions o = noisy(41);
  o.spike_fraction = 0.0;
  const models::Trace clean = paper_log(o);
  IdentifyOptions plain = quasi();
  plain.errors_in_variables = false;
  const IdentifySummary d = identify_object(clean, models::paper_scenario(), quasi());
  const IdentifySummary p = identify_object(clean, models::paper_scenario(), plain);
  EXPECT_FALSE(d.instruments);
  EXPECT_LT(d.orientation_noise_rad, IdentifyOptions{}.max_orientation_noise_plain_rad);
  ASSERT_TRUE(d.robust.mass.value && p.robust.mass.value);
  EXPECT_NEAR(d.robust.mass.std, p.robust.mass.std, kSameSigma * p.robust.mass.std);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(d.robust.com.std[k], p.robust.com.std[k], kSameSigma * p.robust.com.std[k]) << k;
  const IdentifySummary n =
      identify_object(testing::degrade_to_hardware_log(clean, orientation_noise_only(0.5, 1)), models::paper_scenario(), quasi());
  EXPECT_TRUE(n.instruments);
  EXPECT_GT(n.orientation_noise_rad, IdentifyOptions{}.max_orientation_noise_plain_rad);
}

TEST(Identify, VerticalHandBiasesAreIndistinguishableFromMass) {
  // A constant vertical force at a grasp point fixed on the object is, to every
  // equation, extra mass at that point: with the biases estimated even a force plate
  // cannot give M. Horizontal biases are determined (the object turns under them).
  testing::SyntheticOptions o = noisy(15);
  o.spike_fraction = 0.0;
  o.floor_force = true;
  o.bias_right_N = {0.8, -0.5, 1.2};
  o.bias_left_N = {-0.4, 0.6, -0.9};
  const auto& sc = models::paper_scenario();
  const models::Trace log = paper_log(o);
  IdentifyOptions opt = quasi();
  opt.estimate_hand_bias = true;
  const IdentifySummary r = identify_object(log, sc, opt);
  EXPECT_FALSE(r.robust.mass.identifiable);
  EXPECT_NE(r.robust.mass.reason.find("indistinguishable from mass"), std::string::npos) << r.robust.mass.reason;
  ASSERT_TRUE(r.robust.bias_right.has_value());
  EXPECT_FALSE(r.robust.bias_right->component_identifiable[2]);
  // With a prior on the mass the rest follows, horizontal biases included.
  opt.mass_prior = MassPrior{kTrueMass_kg, 0.01};
  const IdentifySummary p = identify_object(log, sc, opt);
  ASSERT_TRUE(p.robust.mass.identifiable);
  for (int k = 0; k < 2; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    ASSERT_TRUE(p.robust.bias_right->component_identifiable[kk]) << p.null_space_note;
    EXPECT_NEAR(*p.robust.bias_right->value[kk], o.bias_right_N[k], 4 * p.robust.bias_right->std[kk]) << k;
    EXPECT_NEAR(*p.robust.bias_left->value[kk], o.bias_left_N[k], 4 * p.robust.bias_left->std[kk]) << k;
  }
  // A differential vertical bias (+b right, -b left) is mass moved sideways between the
  // grasp points: c_y stays undetermined; c_x and c_z are determined, and correct.
  // (Under the weak 50 N bias prior c_y may be reported; it must then cover the truth.)
  if (p.robust.com.value[1]) {
    EXPECT_NEAR(*p.robust.com.value[1], kTrueCom_O.y(), 4 * p.robust.com.std[1]);
  }
  ASSERT_TRUE(p.robust.com.component_identifiable[0] && p.robust.com.component_identifiable[2]) << p.null_space_note;
  EXPECT_NEAR(p.robust.com.value[0].value(), kTrueCom_O.x(), kComHorizontal_m);
  EXPECT_NEAR(p.robust.com.value[2].value(), kTrueCom_O.z(), kComVertical_m);
}

TEST(Identify, OrientationNoiseIsErrorsInVariablesAndTheInstrumentsRemoveTheBias) {
  // A log whose only defect is motion-capture orientation noise (1 deg per axis and
  // sample, tests/degrade.h), 200 Hz. The attitude and the rates enter the regressors, so
  // plain least squares is biased beyond its own sigma; the split-sample instruments (the
  // even rows' pose fit against the odd rows') are not. Seeds fixed.
  testing::SyntheticOptions so = noisy(23);
  so.spike_fraction = 0.0;
  so.floor_force = false;
  const models::Trace clean = paper_log(so);
  const models::Trace log = testing::degrade_to_hardware_log(clean, orientation_noise_only(1.0, 23));
  IdentifyOptions plain = quasi();
  plain.errors_in_variables = false;
  plain.max_orientation_noise_plain_rad = 1.0;  // report it anyway, to measure the bias
  plain.max_sigma_mass_share = plain.max_sigma_com_horizontal_m = plain.max_sigma_com_vertical_m = 0.0;
  IdentifyOptions iv = plain;
  iv.errors_in_variables = true;
  iv.max_orientation_noise_plain_rad = IdentifyOptions{}.max_orientation_noise_plain_rad;  // 1 deg is above it
  const IdentifySummary a = identify_object(log, models::paper_scenario(), plain);
  const IdentifySummary b = identify_object(log, models::paper_scenario(), iv);
  ASSERT_TRUE(a.robust.mass.value && b.robust.mass.value);
  EXPECT_TRUE(b.instruments);
  EXPECT_NEAR(b.orientation_noise_rad, M_PI / 180.0, 0.1 * M_PI / 180.0);  // the scatter estimate, within 10 %
  const double z_plain = (*a.robust.mass.value - kTrueMass_kg) / a.robust.mass.std;
  const double z_iv = (*b.robust.mass.value - kTrueMass_kg) / b.robust.mass.std;
  // Attenuation: the plain fit's mass is low (measured -2.2 %, -2.7 sigma), the
  // instruments' is not (measured -0.15 %, -0.2 sigma).
  constexpr double kPlainBiasAtLeast = 0.015, kIvErrorAtMost = 0.005;
  EXPECT_LT(*a.robust.mass.value - kTrueMass_kg, -kPlainBiasAtLeast * kTrueMass_kg) << z_plain;
  EXPECT_LT(std::abs(*b.robust.mass.value - kTrueMass_kg), kIvErrorAtMost * kTrueMass_kg) << z_iv;
  EXPECT_LT(std::abs(z_iv), 2.0) << "instruments: " << *b.robust.mass.value << " +- " << b.robust.mass.std;
  for (int k = 0; k < 3; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    ASSERT_TRUE(b.robust.com.value[kk]);
    EXPECT_LT(std::abs(*b.robust.com.value[kk] - kTrueCom_O[k]), 3.0 * b.robust.com.std[kk]) << k;
  }
}

TEST(Identify, EstimatesTheHandForceNoise) {
  // The lever-whitened moment residuals measure the force sensors' noise itself.
  const IdentifySummary r = identify_object(paper_log(noisy(16)), models::paper_scenario(), quasi());
  EXPECT_NEAR(r.noise_hand_force_N, 0.3, 0.03);
}

TEST(Identify, TooFewUsableSamplesIsNullNotAnInputError) {
  // A log in which the object never leaves its face.
  models::Scenario sc = models::paper_scenario();
  models::Trace tr = paper_log({}, sc);
  tr.source = "flat.csv";
  auto& qw = tr.columns[static_cast<std::size_t>(tr.find("obj_qw"))];
  for (const char* c : {"obj_qx", "obj_qy", "obj_qz", "obj_z"})
    for (auto& x : tr.columns[static_cast<std::size_t>(tr.find(c))]) x = 0.0;
  for (auto& x : qw) x = 1.0;
  // Not an input error: nothing is identifiable, and a failed check says why. (The hands
  // keep the plan's inclined contact points, up to 5 cm off the flat box: the contact check,
  // which refuses such a log, IdentifyCli.AHandPushingOffTheScenariosBox, is off here.)
  IdentifyOptions o = quasi();
  o.contact_check_force_N = 0.0;
  const IdentifySummary r = identify_object(tr, sc, o);
  EXPECT_FALSE(r.robust.mass.identifiable);
  EXPECT_FALSE(r.robust.mass.value.has_value());
  EXPECT_FALSE(r.robust.com.identifiable);
  ASSERT_FALSE(r.checks.empty());
  EXPECT_EQ(r.checks[0].name, "identify: enough usable samples");
  EXPECT_FALSE(r.checks[0].passed);
  EXPECT_NE(r.checks[0].detail.find("only 0 of 2001 samples are usable"), std::string::npos) << r.checks[0].detail;
}

}  // namespace
}  // namespace pivotal::estimation

// ---- through the command line ----
namespace pivotal::estimation {
namespace {

std::string log_text(const testing::SyntheticOptions& o, const models::Scenario& sc = models::paper_scenario()) {
  return models::format_trace(testing::synthetic_trace(sc, models::plan_pivot(sc), o));
}

TEST(IdentifyCli, WritesSummaryWithTheSpecKeys) {
  testing::ScratchDir d;
  const auto log = d.write("log.csv", log_text(noisy(21)));
  const auto r = testing::run_pivotal({"identify", log.string(), "--out", (d.path() / "o").string(), "--no-dynamics"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(d.path() / "o" / "summary.json"));
  for (const char* k : {"command", "version", "scenario", "inputs", "checks", "passed", "wall_s", "mass_kg", "com_m",
                        "first_moment_kgm", "samples_used", "residual_rms"})
    EXPECT_TRUE(s.contains(k)) << k;
  for (const char* k : {"value", "std", "identifiable"}) {
    EXPECT_TRUE(s["mass_kg"].contains(k)) << k;
    EXPECT_TRUE(s["com_m"].contains(k)) << k;
  }
  EXPECT_NEAR(s["mass_kg"]["value"].get<double>(), kTrueMass_kg, kMassRel * kTrueMass_kg);
  ASSERT_EQ(s["first_moment_kgm"].size(), 2u);
  for (const char* k : {"vertex", "value", "std", "identifiable"}) EXPECT_TRUE(s["first_moment_kgm"][0].contains(k)) << k;
  EXPECT_TRUE(std::filesystem::exists(d.path() / "o" / "residuals.csv"));
  EXPECT_TRUE(std::filesystem::exists(d.path() / "o" / "report.html"));
}

TEST(IdentifyCli, UnidentifiableMassIsNullNotANumber) {
  testing::ScratchDir d;
  const models::Scenario sc = one_vertex_scenario();
  const auto log = d.write("log.csv", log_text(noisy(22), sc));
  const auto r = testing::run_pivotal({"identify", log.string(), "--out", (d.path() / "o").string(), "--no-dynamics"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(d.path() / "o" / "summary.json"));
  EXPECT_TRUE(s["mass_kg"]["value"].is_null());
  EXPECT_FALSE(s["mass_kg"]["identifiable"].get<bool>());
  EXPECT_TRUE(s["com_m"]["value"][0].is_null());
  EXPECT_TRUE(s["first_moment_kgm"][0]["identifiable"].get<bool>());
  EXPECT_EQ(s["first_moment_kgm"][0]["vertex"], "near-right");
  // With a prior the mass and the CoM are reported.
  const auto p = testing::run_pivotal({"identify", log.string(), "--mass-prior", "3.4:0.05", "--out", (d.path() / "p").string(), "--no-dynamics"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto sp = nlohmann::json::parse(testing::read_file(d.path() / "p" / "summary.json"));
  EXPECT_TRUE(sp["mass_kg"]["identifiable"].get<bool>());
  EXPECT_FALSE(sp["com_m"]["value"][0].is_null());
}

// The scenario's box 10 cm narrower than the logged one (0.25 m against 0.35): the hands,
// which push on the logged side faces at y = +-0.175 m, are 0.05 m outside it the moment
// they push. Exit 2 at the first row where a hand pushes 10 N (found here from the log's own
// columns), naming the hand, the distance and the scenario's box.
TEST(IdentifyCli, AHandPushingOffTheScenariosBox) {
  testing::ScratchDir d;
  const std::string text = log_text({});
  const auto log = d.write("log.csv", text);
  const models::Trace tr = models::read_trace_file(log);
  std::size_t first = tr.rows();
  for (std::size_t i = 0; i < tr.rows() && first == tr.rows(); ++i)
    for (const char* h : {"rh", "lh"}) {
      const double f = std::sqrt(std::pow(tr.column(std::string(h) + "_fx")[i], 2) + std::pow(tr.column(std::string(h) + "_fy")[i], 2) +
                                 std::pow(tr.column(std::string(h) + "_fz")[i], 2));
      if (f >= 10.0) first = i;
    }
  ASSERT_LT(first, tr.rows());
  const auto sc = d.write("narrow.yaml", "version: 1\nname: narrow\nobject: {size_m: [0.20, 0.25, 1.20]}\n");
  const auto r = testing::run_pivotal({"identify", log.string(), "--scenario", sc.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // The line named: the first row that pushes, or the next (the generator's first row, 25 N
  // against its neighbours' 21.5 N, is one the spike filter takes out).
  const std::string at = log.string() + ":";
  const std::size_t pos = r.err.find(at);
  ASSERT_NE(pos, std::string::npos) << r.err;
  const int line = std::stoi(r.err.substr(pos + at.size()));
  EXPECT_GE(line, static_cast<int>(first) + 2) << r.err;
  EXPECT_LE(line, static_cast<int>(first) + 3) << r.err;
  EXPECT_NE(r.err.find(" hand pushes "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" N at a point 0.05 m from the surface of the scenario's box (0.2 x 0.25 x 1.2 m"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(d.path() / "o" / "summary.json"));
  EXPECT_FALSE(s["passed"].get<bool>());
  // The logged box itself: identified, every check held, the mass that of the log's truth.
  const auto ok = testing::run_pivotal({"identify", log.string(), "--out", (d.path() / "p").string(), "--no-dynamics"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.err.find("from the surface of the scenario's box"), std::string::npos) << ok.err;
  const auto sp = nlohmann::json::parse(testing::read_file(d.path() / "p" / "summary.json"));
  const double M = models::paper_scenario().object.mass_kg;  // the generator's object without options
  constexpr double kNoiseFreeMassRel = 1e-3;  // a noise-free log, the dynamics left out: 6e-5 measured
  EXPECT_NEAR(sp["mass_kg"]["value"].get<double>(), M, kNoiseFreeMassRel * M);
}

// --hand-bias on a clean two-vertex log (the case that gave 3.165 +- 0.019 kg against 3.000,
// 8.5 sigma, as identifiable): a constant vertical bias at a grasp point is mass at that
// point, so without a prior the mass is null with that reason (and the CoM, which needs
// it), exit 0; with --mass-prior the mass is the prior's and the rest follows.
TEST(IdentifyCli, HandBiasWithoutAPriorLeavesTheMassNull) {
  testing::ScratchDir d;
  testing::SyntheticOptions o = noisy(23);
  o.spike_fraction = 0.0;
  const auto log = d.write("log.csv", log_text(o));
  const auto r = testing::run_pivotal({"identify", log.string(), "--hand-bias", "--no-dynamics", "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("mass not identifiable"), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(d.path() / "o" / "summary.json"));
  EXPECT_TRUE(s["mass_kg"]["value"].is_null());
  EXPECT_FALSE(s["mass_kg"]["identifiable"].get<bool>());
  EXPECT_NE(s["mass_kg"]["reason"].get<std::string>().find("indistinguishable from mass at that point: the mass needs a prior (--mass-prior)"),
            std::string::npos)
      << s["mass_kg"]["reason"];
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(s["com_m"]["value"][k].is_null()) << k;
  const auto p = testing::run_pivotal(
      {"identify", log.string(), "--hand-bias", "--no-dynamics", "--mass-prior", std::to_string(kTrueMass_kg) + ":0.01", "--out", (d.path() / "p").string()});
  EXPECT_EQ(p.exit_code, 0) << p.err;
  const auto sp = nlohmann::json::parse(testing::read_file(d.path() / "p" / "summary.json"));
  ASSERT_TRUE(sp["mass_kg"]["identifiable"].get<bool>()) << sp["mass_kg"]["reason"];
  EXPECT_NEAR(sp["mass_kg"]["value"].get<double>(), kTrueMass_kg, 4 * 0.01);
}

// A log without the palm couples: exit 0, one warning on stderr and in summary.json, saying
// what is left out and what logging the couples would bring.
TEST(IdentifyCli, UnloggedPalmCouplesWarnWithTheirCostInSigma) {
  testing::ScratchDir d;
  testing::SyntheticOptions o = noisy(24);
  o.spike_fraction = 0.0;
  o.couple_right_O = o.couple_left_O = Eigen::Vector3d(0.0, -0.15, 0.0);
  o.log_couples = false;
  const auto log = d.write("log.csv", log_text(o));
  const auto r = testing::run_pivotal({"identify", log.string(), "--no-dynamics", "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string says = "pivotal identify: warning: the palm couples (rh_t*, lh_t*) are not logged: a palm's torsion about its "
                           "face's normal";
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("logged, they would bring sigma(M) "), std::string::npos) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(d.path() / "o" / "summary.json"));
  ASSERT_EQ(s["warnings"].size(), 1u);
  EXPECT_FALSE(s["palm_couples"]["logged"].get<bool>());
  EXPECT_GT(s["palm_couples"]["samples_left_out"].get<double>(), 0.0);
  // c_x carries the moment left out: logging the couples would narrow it.
  EXPECT_LT(s["palm_couples"]["sigma_if_logged"]["com_m"][0].get<double>(), s["palm_couples"]["sigma"]["com_m"][0].get<double>());
  EXPECT_NEAR(s["com_m"]["value"][0].get<double>(), kTrueCom_O.x(), 4 * s["com_m"]["std"][0].get<double>());
}

struct BadCli {
  const char* label;
  std::vector<std::string> extra;
  bool flat;  // a log in which the object never leaves its face
  const char* says;
};
void PrintTo(const BadCli& c, std::ostream* os) { *os << c.label; }
class IdentifyBadInput : public ::testing::TestWithParam<BadCli> {};

TEST_P(IdentifyBadInput, ExitTwoOneLine) {
  const BadCli& c = GetParam();
  testing::ScratchDir d;
  std::string text = log_text({});
  if (c.flat) {
    const models::Scenario sc = models::parse_scenario(
        "version: 1\npivot:\n  steps:\n    - {type: rotate, vertex: near-right, angle_deg: 0.0001, duration_s: 1}\n", "f.yaml");
    text = log_text({}, sc);
  }
  const auto log = d.write("log.csv", text);
  std::vector<std::string> args = {"identify", log.string(), "--out", (d.path() / "o").string()};
  args.insert(args.end(), c.extra.begin(), c.extra.end());
  const auto r = testing::run_pivotal(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  EXPECT_EQ(testing::failed_set_problem(d.path() / "o", 2, r.err), "");
}

INSTANTIATE_TEST_SUITE_P(
    Cases, IdentifyBadInput,
    ::testing::Values(BadCli{"prior_without_sigma", {"--mass-prior", "3.0"}, false, "expected KG:SIGMA"},
                      BadCli{"prior_negative_sigma", {"--mass-prior", "3.0:-1"}, false, "expected KG:SIGMA"},
                      BadCli{"prior_not_a_number", {"--mass-prior", "three:0.1"}, false, "expected KG:SIGMA"},
                      BadCli{"quasi_static_negative", {"--quasi-static", "-1"}, false, "expected a positive angular acceleration"},
                      BadCli{"quasi_static_not_a_number", {"--quasi-static", "fast"}, false, "expected a positive angular acceleration"},
                      BadCli{"precision_two_numbers", {"--precision", "0.02:0.006"}, false, "expected MASS_SHARE:H_M:V_M"},
                      BadCli{"precision_four_numbers", {"--precision", "0.02:0.006:0.012:1"}, false, "expected MASS_SHARE:H_M:V_M"},
                      BadCli{"precision_negative", {"--precision", "0.02:-0.006:0.012"}, false, "expected MASS_SHARE:H_M:V_M"}),
    [](const ::testing::TestParamInfo<BadCli>& i) { return std::string(i.param.label); });


// ---- the fast kernels against the direct algorithms they replace ----
namespace speed {

// The direct smoothing differentiator (analysis/src/motion.cpp before the speed work):
// a log map per window sample by atan2, the normal equations by outer products.
Eigen::Vector3d log_map_direct(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  const double w = q.w();
  if (s < 1e-300) return Eigen::Vector3d::Zero();
  return (w < 0 ? -1.0 : 1.0) * (2.0 * std::atan2(s, std::abs(w)) / s) * v;
}

analysis::ObjectMotion motion_direct(const models::Trace& tr, const analysis::MotionOptions& opt) {
  const std::size_t n = tr.rows();
  const auto& t = tr.column("t");
  std::vector<Eigen::Quaterniond> q(n);
  std::vector<Eigen::Vector3d> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = Eigen::Quaterniond(tr.column("obj_qw")[i], tr.column("obj_qx")[i], tr.column("obj_qy")[i],
                              tr.column("obj_qz")[i])
               .normalized();
    p[i] = Eigen::Vector3d(tr.column("obj_x")[i], tr.column("obj_y")[i], tr.column("obj_z")[i]);
  }
  analysis::ObjectMotion m;
  m.R_WO.resize(n);
  m.p_WO.resize(n);
  m.w_W.assign(n, Eigen::Vector3d::Zero());
  m.alpha_W.assign(n, Eigen::Vector3d::Zero());
  m.a_WO.assign(n, Eigen::Vector3d::Zero());
  m.valid.assign(n, false);
  std::vector<double> scatter;
  const double w = opt.half_window_s, wr = opt.rate_half_window_s;
  std::size_t lo = 0, hi = 0, rlo = 0, rhi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (t[lo] < t[i] - w) ++lo;
    while (t[rlo] < t[i] - wr) ++rlo;
    if (hi < i + 1) hi = i + 1;
    if (rhi < i + 1) rhi = i + 1;
    while (hi < n && t[hi] <= t[i] + w) ++hi;
    while (rhi < n && t[rhi] <= t[i] + wr) ++rhi;
    const Eigen::Matrix3d R_i = q[i].toRotationMatrix();
    m.R_WO[i] = R_i;
    m.p_WO[i] = p[i];
    const long side = opt.min_samples_per_side;
    if (!(static_cast<long>(i - lo) >= side && static_cast<long>(hi - i - 1) >= side &&
          static_cast<long>(i - rlo) >= side + 1 && static_cast<long>(rhi - i - 1) >= side + 1))
      continue;
    std::vector<Eigen::Vector3d> phi(rhi - rlo);
    for (std::size_t j = rlo; j < rhi; ++j) phi[j - rlo] = log_map_direct(q[i].conjugate() * q[j]);
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
    for (std::size_t j = lo; j < hi; ++j) {
      const double d = (t[j] - t[i]) / w;
      const Eigen::Vector3d x(1.0, d, d * d);
      N += x * x.transpose();
      Eigen::Matrix<double, 1, 6> y;
      y << phi[j - rlo].transpose(), (p[j] - p[i]).transpose();
      B += x * y;
    }
    const Eigen::Matrix<double, 3, 6> C = N.ldlt().solve(B);
    const Eigen::Vector3d c0 = C.block<1, 3>(0, 0).transpose();
    m.R_WO[i] = R_i * Eigen::AngleAxisd(c0.norm(), c0.normalized()).toRotationMatrix();
    m.p_WO[i] = p[i] + C.block<1, 3>(0, 3).transpose();
    if (hi - lo > 3) {
      double rss = 0.0;
      for (std::size_t j = lo; j < hi; ++j) {
        const double d = (t[j] - t[i]) / w;
        rss += (phi[j - rlo] - C.block<3, 3>(0, 0).transpose() * Eigen::Vector3d(1.0, d, d * d)).squaredNorm();
      }
      scatter.push_back(rss / (3.0 * static_cast<double>(hi - lo - 3)));
    }
    Eigen::Matrix<double, 5, 5> N5 = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 6> B5 = Eigen::Matrix<double, 5, 6>::Zero();
    for (std::size_t j = rlo; j < rhi; ++j) {
      const double d = (t[j] - t[i]) / wr;
      const Eigen::Matrix<double, 5, 1> x(1.0, d, d * d, d * d * d, d * d * d * d);
      N5 += x * x.transpose();
      Eigen::Matrix<double, 1, 6> y;
      y << phi[j - rlo].transpose(), (p[j] - p[i]).transpose();
      B5 += x * y;
    }
    const Eigen::Matrix<double, 5, 6> C5 = N5.ldlt().solve(B5);
    m.w_W[i] = R_i * C5.block<1, 3>(1, 0).transpose() / wr;
    m.alpha_W[i] = R_i * (2.0 * C5.block<1, 3>(2, 0).transpose() / (wr * wr));
    m.a_WO[i] = 2.0 * C5.block<1, 3>(2, 3).transpose() / (wr * wr);
    m.valid[i] = true;
  }
  std::nth_element(scatter.begin(), scatter.begin() + static_cast<long>(scatter.size() / 2), scatter.end());
  m.orientation_noise_rad = std::sqrt(scatter[scatter.size() / 2]);
  return m;
}

// A tumbling pose: rotation rates up to `rate` rad/s about a wandering axis (relative
// rotations in the +-0.4 s window from a few degrees to beyond the series' 28 deg, so
// both branches of the log map run), 2 ms timestamp jitter, 1 % dropped rows, pose noise.
models::Trace tumbling_log(double rate, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  models::Trace tr;
  for (const char* c : {"t", "obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz"}) tr.add_column(c);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const double dt = 0.005;
  for (int i = 0; i < 1500; ++i) {
    const double ti = i * dt;
    const Eigen::Vector3d axis(std::sin(0.7 * ti), std::cos(0.3 * ti), 0.5);
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(rate * std::sin(0.9 * ti) * dt, axis.normalized()));
    q.normalize();
    if (uni(rng) < 0.01) continue;
    Eigen::Quaterniond qn = q * Eigen::Quaterniond(Eigen::AngleAxisd(
                                    1e-3 * noise(rng), Eigen::Vector3d(noise(rng), noise(rng), noise(rng)).normalized()));
    const double sign = uni(rng) < 0.5 ? -1.0 : 1.0;  // the double cover: q and -q are the same pose
    const std::array<double, 8> row = {ti + 2e-3 * (uni(rng) - 0.5) * 2.0, 0.3 * std::sin(ti) + 1e-3 * noise(rng),
                                       0.1 * ti * ti, 0.5 + 1e-3 * noise(rng), sign * qn.w(), sign * qn.x(),
                                       sign * qn.y(), sign * qn.z()};
    tr.append_row(row);
  }
  return tr;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, std::max(a.norm(), b.norm()));
}

TEST(IdentifySpeed, FastMotionFitEqualsTheDirectFitOnJitteredTimestamps) {
  // The fast fit differs from the direct one only in rounding (the log map's series vs
  // atan2, the normal equations' sums as dot products, 1/w as a product): a few ulp per
  // step, amplified by the condition number of the quartic's normal equations, 350 on a
  // full window and 2.5e5 on the one-sided windows at a log's ends (4 samples on one side,
  // 80 on the other): 2.5e5 x 80 terms x 1.1e-16 = 2.2e-9 at worst. A wrong fit is off by
  // far more (the series' first correction, r / 3, is 2e-2 at the end of its range).
  constexpr double kRoundingRel = 2.2e-9;
  for (const double rate : {0.5, 3.0, 12.0}) {
    const models::Trace tr = tumbling_log(rate, 7);
    const analysis::MotionOptions opt;
    const analysis::ObjectMotion fast = analysis::object_motion(tr, opt);
    const analysis::ObjectMotion direct = motion_direct(tr, opt);
    ASSERT_EQ(fast.valid, direct.valid);
    for (std::size_t i = 0; i < tr.rows(); ++i) {
      ASSERT_LT(rel(fast.R_WO[i], direct.R_WO[i]), kRoundingRel) << "rate " << rate << " row " << i;
      ASSERT_LT(rel(fast.p_WO[i], direct.p_WO[i]), kRoundingRel) << "rate " << rate << " row " << i;
      ASSERT_LT(rel(fast.w_W[i], direct.w_W[i]), kRoundingRel) << "rate " << rate << " row " << i;
      ASSERT_LT(rel(fast.alpha_W[i], direct.alpha_W[i]), kRoundingRel) << "rate " << rate << " row " << i;
      ASSERT_LT(rel(fast.a_WO[i], direct.a_WO[i]), kRoundingRel) << "rate " << rate << " row " << i;
    }
    EXPECT_NEAR(fast.orientation_noise_rad, direct.orientation_noise_rad, kRoundingRel * direct.orientation_noise_rad);
  }
}

TEST(IdentifySpeed, SlidingMedianIsTheOrderStatisticOfNthElement) {
  // Exact: the same elements, so equality, not a tolerance. Ties and signed zeros included.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> small(-3, 3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (const std::size_t hw : {1, 2, 5, 9}) {
    std::vector<double> x(400);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = i % 3 == 0 ? small(rng) * 0.5 : (i % 7 == 0 ? -0.0 : g(rng));
    detail::SlidingMedian win(2 * hw + 1);
    for (std::size_t j = 0; j < std::min(x.size(), hw + 1); ++j) win.insert(x[j]);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (i > 0) {
        if (i + hw < x.size()) win.insert(x[i + hw]);
        if (i >= hw + 1) win.erase(x[i - hw - 1]);
      }
      std::vector<double> v(x.begin() + static_cast<long>(i >= hw ? i - hw : 0),
                            x.begin() + static_cast<long>(std::min(x.size(), i + hw + 1)));
      ASSERT_EQ(win.size(), v.size());
      const auto mid = v.begin() + static_cast<long>(v.size() / 2);
      std::nth_element(v.begin(), mid, v.end());
      const double med = *mid;
      for (double& e : v) e = std::abs(e - med);
      std::nth_element(v.begin(), mid, v.end());
      ASSERT_EQ(win.median(), med) << "hw " << hw << " i " << i;
      ASSERT_EQ(win.median_abs_deviation(win.median()), *mid) << "hw " << hw << " i " << i;
    }
  }
}

}  // namespace speed

}  // namespace
}  // namespace pivotal::estimation
