// The scenario loader: the built-in paper scenario against the paper's own figures,
// the overlay of a user's file on it, and every kind of bad input SPEC.md lists,
// each checked for the file, line and key it names.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "pivotal/models/error.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/scenario.h"
#include "support.h"

namespace pivotal::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Values are read from decimal text: they must match the paper's to the last bit of a
// double's decimal conversion; 1e-12 is ample and far below any meaningful difference.
constexpr double kExact = 1e-12;

TEST(Scenario, PaperMatchesThePapersFigures) {
  const Scenario& s = paper_scenario();
  EXPECT_EQ(s.name, "paper");
  // Box 0.2 x 0.35 x 1.2 m (width 0.35, depth 0.2, height 1.2), 3 kg.
  EXPECT_NEAR(s.object.size_m[0], 0.20, kExact);
  EXPECT_NEAR(s.object.size_m[1], 0.35, kExact);
  EXPECT_NEAR(s.object.size_m[2], 1.20, kExact);
  EXPECT_NEAR(s.object.mass_kg, 3.0, kExact);
  // Grasp at 0.62 m, impedance m = 10 kg, c = 300 N s/m, f_xd = 25 N.
  EXPECT_NEAR(s.grasp.height_m, 0.62, kExact);
  EXPECT_NEAR(s.grasp.impedance.mass_kg, 10.0, kExact);
  EXPECT_NEAR(s.grasp.impedance.damping_Ns_per_m, 300.0, kExact);
  EXPECT_NEAR(s.grasp.impedance.force_N, 25.0, kExact);
  // 5 ms sampling, 20-sample average, D = 50 mm, HRP-2 58 kg and 1.54 m.
  EXPECT_NEAR(s.control.period_s, 0.005, kExact);
  EXPECT_EQ(s.control.force_filter_samples, 20);
  EXPECT_NEAR(s.pivot.step_threshold_m, 0.05, kExact);
  // The robot's figures come from its URDF: its link masses sum to 58 kg within 0.05 kg
  // (models/robots/README.md); the soles are those of HRP-2 (0.2172 x 0.138 m, 0.19 m apart).
  EXPECT_NEAR(s.robot.mass_kg, 58.0, 0.05);
  EXPECT_NEAR(s.robot.height_m, 1.54, kExact);
  EXPECT_NEAR(s.robot.sole_m.x(), 0.2172, 1e-9);
  EXPECT_NEAR(s.robot.sole_m.y(), 0.138, 1e-9);
  EXPECT_NEAR(s.robot.stance_width_m, 0.19, 1e-9);
  // Table 2.
  ASSERT_EQ(s.pivot.steps.size(), 6u);
  const StepType types[6] = {StepType::Incline, StepType::Rotate,  StepType::InclineBack,
                             StepType::Incline, StepType::Rotate,  StepType::InclineBack};
  const double angles[6] = {5, -15, -5, -5, 15, 5};
  const double durations[6] = {1, 3, 1, 1, 3, 1};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(s.pivot.steps[i].type, types[i]) << i;
    EXPECT_NEAR(s.pivot.steps[i].angle_rad, angles[i] * kDeg, kExact) << i;
    EXPECT_NEAR(s.pivot.steps[i].duration_s, durations[i], kExact) << i;
    EXPECT_EQ(s.pivot.steps[i].vertex, i < 3 ? Vertex::NearRight : Vertex::NearLeft) << i;
  }
  EXPECT_EQ(s.pivot.steps[0].axis_W, Eigen::Vector3d(3, -1, 0));
  EXPECT_EQ(s.pivot.steps[3].axis_W, Eigen::Vector3d(3, 1, 0));
  // "The angle between x and a1 and a2 is 18.4 deg and -18.4 deg."
  EXPECT_NEAR(std::atan2(-1.0, 3.0) / kDeg, -18.43, 0.01);
}

TEST(Scenario, ShippedFileIsTheBuiltIn) {
  const Scenario f = load_scenario(testing::source_path("models/scenarios/paper.yaml"));
  const Scenario& p = paper_scenario();
  EXPECT_EQ(f.name, p.name);
  EXPECT_EQ(f.object.size_m, p.object.size_m);
  EXPECT_EQ(f.pivot.steps.size(), p.pivot.steps.size());
  EXPECT_EQ(f.grasp.height_m, p.grasp.height_m);
}

TEST(Scenario, KeysLeftOutTakeThePapersValues) {
  const Scenario s = parse_scenario("version: 1\nobject: {mass_kg: 7.5}\npivot: {cycles: 3}\n", "mine.yaml");
  EXPECT_EQ(s.object.mass_kg, 7.5);
  EXPECT_EQ(s.pivot.cycles, 3);
  EXPECT_EQ(s.object.size_m, paper_scenario().object.size_m);
  EXPECT_EQ(s.pivot.steps.size(), 6u);
  EXPECT_EQ(s.name, "mine");  // no name given: the file's stem, not "paper"
}

TEST(Scenario, StepsReplaceTheWholeList) {
  const Scenario s = parse_scenario(
      "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: far-left, axis: [1, 2, 0], angle_deg: 3, "
      "duration_s: 2}\n",
      "x.yaml");
  ASSERT_EQ(s.pivot.steps.size(), 1u);
  EXPECT_EQ(s.pivot.steps[0].vertex, Vertex::FarLeft);
  EXPECT_EQ(s.pivot.steps[0].line, 4);
}

TEST(Scenario, NumbersKeepTheirSign) {
  // YAML's leading-dot spellings: -.5 is minus one half (not to be confused with -.inf).
  const Scenario s = parse_scenario("version: 1\nobject: {pose: {x_m: -.5, y_m: +.25, yaw_deg: -1.5e1}}\n", "s.yaml");
  EXPECT_EQ(s.object.pose.x_m, -0.5);
  EXPECT_EQ(s.object.pose.y_m, 0.25);
  EXPECT_NEAR(s.object.pose.yaw_rad, -15.0 * kDeg, kExact);
  EXPECT_THROW(parse_scenario("version: 1\nobject: {mass_kg: -.inf}\n", "s.yaml"), InputError);
}

TEST(Scenario, YawIsDegreesInTheFileRadiansInside) {
  const Scenario s = parse_scenario("version: 1\nobject: {pose: {yaw_deg: 90}}\n", "y.yaml");
  EXPECT_NEAR(s.object.pose.yaw_rad, std::numbers::pi / 2, kExact);
}

// A name nested in 3000 lists: yaml-cpp stops at 500 and said "bad file".
const std::string kDeepYaml = "version: 1\nname: " + std::string(3000, '[') + std::string(3000, ']') + "\n";

struct BadCase {
  const char* label;
  const char* yaml;
  int line;
  const char* says;  // a phrase the message must contain
};
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, NamesFileLineAndWhatWasExpected) {
  const BadCase& c = GetParam();
  try {
    parse_scenario(c.yaml, "bad.yaml");
    FAIL() << "accepted: " << c.label;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:" + std::to_string(c.line), 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    SpecCases, BadScenario,
    ::testing::Values(
        BadCase{"unknown top-level key", "version: 1\ncolour: red\n", 2, "'colour': unknown key"},
        BadCase{"unknown nested key", "version: 1\nobject:\n  mass_kg: 3\n  colour: red\n", 4,
                "'object.colour': unknown key"},
        BadCase{"unknown key in a step",
                "version: 1\npivot:\n  steps:\n    - {type: rotate, vertex: near-left, angle_deg: 3, duration_s: 1, "
                "speed: 2}\n",
                4, "'pivot.steps[1].speed': unknown key"},
        BadCase{"wrong type: text for a number", "version: 1\nobject: {mass_kg: heavy}\n", 2,
                "'object.mass_kg': expected a number, found 'heavy'"},
        BadCase{"wrong type: list for a number", "version: 1\nfloor:\n  friction: [1, 2]\n", 3,
                "expected a number, found a list"},
        BadCase{"wrong type: number for a list", "version: 1\nobject:\n  size_m: 3\n", 3,
                "expected a list of 3 numbers"},
        BadCase{"wrong length", "version: 1\nobject:\n  size_m: [1, 2]\n", 3, "found a list of 2"},
        BadCase{"wrong type: mapping for a section", "version: 1\nfloor: 0.8\n", 2, "expected a mapping"},
        BadCase{"wrong type: boolean", "version: 1\ncontrol: {balance: maybe}\n", 2, "expected true or false"},
        BadCase{"wrong type: integer", "version: 1\npivot: {cycles: 1.5}\n", 2, "expected a whole number"},
        BadCase{"axis of zero length",
                "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-right, axis: [0, 0, 0], angle_deg: 5, "
                "duration_s: 1}\n",
                4, "axis of zero length"},
        BadCase{"non-positive size", "version: 1\nobject:\n  size_m: [0.2, 0.0, 1.2]\n", 3,
                "expected a positive depth, width and height"},
        BadCase{"negative size", "version: 1\nobject:\n  size_m: [0.2, -0.35, 1.2]\n", 3, "expected a positive"},
        BadCase{"non-positive object mass", "version: 1\nobject:\n  mass_kg: 0\n", 3,
                "'object.mass_kg': expected 0.01 to 1000 kg (an object a humanoid pivots), found 0"},
        BadCase{"negative robot mass", "version: 1\nrobot:\n  mass_kg: -58\n", 3, "expected a positive mass"},
        BadCase{"not finite", "version: 1\nobject:\n  mass_kg: .nan\n", 3, "expected a finite number"},
        BadCase{"infinite", "version: 1\nfloor: {friction: .inf}\n", 2, "expected a finite number"},
        BadCase{"missing version", "name: x\n", 1, "'version': missing"},
        BadCase{"wrong version", "version: 2\n", 1, "unsupported version"},
        BadCase{"not YAML", "version: 1\nobject: {mass_kg: 3\n", 3, "not valid YAML"},
        BadCase{"not a mapping", "- 1\n- 2\n", 1, "expected a scenario mapping"},
        BadCase{"duplicate key", "version: 1\nobject:\n  mass_kg: 3\n  mass_kg: 4\n", 4, "appears twice"},
        BadCase{"unknown vertex",
                "version: 1\npivot:\n  steps:\n    - {type: rotate, vertex: middle, angle_deg: 5, duration_s: 1}\n", 4,
                "unknown vertex 'middle'"},
        BadCase{"unknown step type",
                "version: 1\npivot:\n  steps:\n    - {type: spin, vertex: near-left, angle_deg: 5, duration_s: 1}\n", 4,
                "unknown step type 'spin'"},
        BadCase{"incline without axis",
                "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-left, angle_deg: 5, duration_s: 1}\n",
                4, "an incline needs its axis"},
        BadCase{"incline_back with an axis",
                "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-left, axis: [3, 1, 0], angle_deg: -5, "
                "duration_s: 1}\n    - {type: incline_back, vertex: near-left, axis: [1, 0, 0], angle_deg: 5, "
                "duration_s: 1}\n",
                5, "incline_back takes its axis from the last incline"},
        BadCase{"incline_back first",
                "version: 1\npivot:\n  steps:\n    - {type: incline_back, vertex: near-left, angle_deg: 5, "
                "duration_s: 1}\n",
                4, "incline_back with no incline before it"},
        BadCase{"step missing its duration",
                "version: 1\npivot:\n  steps:\n    - {type: rotate, vertex: near-left, angle_deg: 5}\n", 4,
                "'pivot.steps[1].duration_s': missing"},
        BadCase{"zero duration",
                "version: 1\npivot:\n  steps:\n    - {type: rotate, vertex: near-left, angle_deg: 5, duration_s: 0}\n",
                4, "expected a positive duration"},
        BadCase{"empty steps", "version: 1\npivot:\n  steps: []\n", 3, "expected a non-empty list of steps"},
        BadCase{"cycles zero", "version: 1\npivot: {cycles: 0}\n", 2, "expected a whole number from 1"},
        BadCase{"shape not a box", "version: 1\nobject: {shape: drum}\n", 2, "unsupported shape 'drum'"},
        BadCase{"impedance hand", "version: 1\ngrasp:\n  impedance: {hand: both}\n", 3, "expected right or left"},
        BadCase{"com outside the box", "version: 1\nobject:\n  com_m: [0.0, 0.3, 0.6]\n", 3,
                "lies outside the box"},
        BadCase{"grasp above the box", "version: 1\nobject:\n  size_m: [0.2, 0.35, 0.5]\n  com_m: [0, 0, 0.25]\n",
                2 + 1, "grasp height 0.62 m is above the object's height 0.5 m"},
        BadCase{"robot model missing", "version: 1\nrobot: {model: nowhere.urdf}\n", 2,
                "expected the built-in model 'hrp2-like' or the path of an existing .urdf file"},
        BadCase{"accuracy not below 1", "version: 1\nsimulation: {accuracy: 2}\n", 2, "below 1"},
        // Issue 14: numbers that size the work, bounded at load (they ran for years, or
        // overflowed the planner into a 7-sample plan with exit 0).
        BadCase{"period too short", "version: 1\ncontrol: {period_s: 1.0e-9}\n", 2,
                "expected a control period from 0.0001 to 0.1 s, found 1e-09"},
        BadCase{"period absurdly short", "version: 1\ncontrol: {period_s: 1.0e-300}\n", 2,
                "expected a control period from 0.0001 to 0.1 s"},
        BadCase{"period absurdly long", "version: 1\ncontrol: {period_s: 1.0e+300}\n", 2,
                "expected a control period from 0.0001 to 0.1 s"},
        BadCase{"settle for years", "version: 1\nsimulation: {settle_s: 1.0e+9}\n", 2,
                "expected at most 60 s of settling, found 1e+09"},
        BadCase{"sequence too long", "version: 1\npivot: {cycles: 1000}\n", 2,
                "the sequence lasts 10000 s (the cycles times the steps' durations; expected at most 600 s, or --max-sim-s to allow more)"},
        // Issue 14, failure 3: absurd but finite numbers, refused with the range they
        // must be in and why (they were accepted and gave nonsense).
        BadCase{"size absurdly small", "version: 1\nobject: {size_m: [1.0e-300, 0.35, 1.2]}\n", 2,
                "expected each side 0.01 to 5 m (an object a humanoid pivots), found [1e-300, 0.35, 1.2]"},
        BadCase{"size absurdly large", "version: 1\nobject: {size_m: [0.2, 1.0e+300, 1.2]}\n", 2,
                "expected each side 0.01 to 5 m"},
        BadCase{"mass denormal", "version: 1\nobject: {mass_kg: 1.0e-320}\n", 2,
                "'object.mass_kg': expected 0.01 to 1000 kg (an object a humanoid pivots), found 9.99989e-321"},
        BadCase{"object far away", "version: 1\nobject: {pose: {x_m: 1.0e+308}}\n", 2,
                "'object.pose.x_m': expected -100 to 100 m (the scene's extent), found 1e+308"},
        BadCase{"floor friction absurd", "version: 1\nfloor: {friction: 1.0e+9}\n", 2,
                "'floor.friction': expected 0 to 3  (a friction coefficient), found 1e+09"},
        BadCase{"nested too deep", kDeepYaml.c_str(), 2, "nested 500 levels deep, past yaml-cpp's limit (expected a few levels of mappings and lists)"},
        BadCase{"grip force absurd", "version: 1\ngrasp: {impedance: {force_N: 1.0e+7}}\n", 2,
                "'grasp.impedance.force_N': expected at most 2000 N (a humanoid's grip), found 1e+07"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return testing::test_name(i.param.label); });

// An axis's length is free: one whose squared norm overflows ([3e200, -1e200, 0]
// normalised to zero) is the direction it names.
TEST(Scenario, AnAxisOfHugeComponentsIsItsDirection) {
  const Scenario s = parse_scenario(
      "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-right, axis: [3.0e+200, -1.0e+200, 0], "
      "angle_deg: 5, duration_s: 1}\n",
      "a.yaml");
  const Plan plan = plan_pivot(s);
  ASSERT_FALSE(plan.steps.empty());
  const Eigen::Vector3d expected = Eigen::Vector3d(3, -1, 0).normalized();
  EXPECT_NEAR((plan.steps.front().axis_W - expected).norm(), 0.0, kExact);
}

// Issue 14: a check whose value is not finite is no verdict, whichever its relation.
TEST(Check, AnInfiniteOrUndefinedValueFails) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto rel : {Check::Relation::AtLeast, Check::Relation::AtMost})
    for (const double v : {inf, -inf, nan}) EXPECT_FALSE(make_check("c", v, rel, 0.0, "m").passed) << v;
  EXPECT_TRUE(make_check("c", 1.0, Check::Relation::AtLeast, 0.0, "m").passed);
}

// The separating-axis test against a second algorithm: points sampled in one box, tested
// for lying in the other. Where a sample lies in both, the boxes overlap; where the test
// says they are apart, no sample may lie in both.
TEST(OrientedBoxes, OverlapAgreesWithSampledPoints) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto random_box = [&] {
    OrientedBox b;
    b.centre_W = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.6;
    b.R_WB = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    b.half_m = Eigen::Vector3d(0.05 + 0.3 * std::abs(u(rng)), 0.05 + 0.3 * std::abs(u(rng)), 0.05 + 0.3 * std::abs(u(rng)));
    return b;
  };
  const auto inside = [](const OrientedBox& b, const Eigen::Vector3d& p) {
    return ((b.R_WB.transpose() * (p - b.centre_W)).cwiseAbs() - b.half_m).maxCoeff() < 0.0;
  };
  int overlapping = 0, apart = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const OrientedBox a = random_box(), b = random_box();
    bool shared = false;
    for (int k = 0; k < 4000 && !shared; ++k) {
      const Eigen::Vector3d p = a.centre_W + a.R_WB * Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(a.half_m);
      shared = inside(b, p);
    }
    const bool sat = boxes_overlap(a, b);
    EXPECT_EQ(sat, boxes_overlap(b, a)) << trial;  // symmetric
    if (shared) {
      EXPECT_TRUE(sat) << trial;
    }
    (sat ? overlapping : apart)++;
  }
  // Both outcomes are exercised.
  EXPECT_GT(overlapping, 50);
  EXPECT_GT(apart, 50);
  // Edge against edge: two unit cubes, one turned 45 degrees about z, the other about y,
  // their centres d apart along x. Only an edge pair separates them (c1's z edge x c2's y
  // edge = x, on which each reaches sqrt(2)/2): apart for d > sqrt(2), while every face
  // axis still overlaps (on c1's diagonal face normal: 0.5 + 0.854 > 0.707 d for d < 1.9).
  OrientedBox c1, c2;
  c1.half_m = c2.half_m = Eigen::Vector3d::Constant(0.5);
  c1.R_WB = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c2.R_WB = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  c2.centre_W = Eigen::Vector3d(1.45, 0, 0);
  EXPECT_FALSE(boxes_overlap(c1, c2));
  c2.centre_W = Eigen::Vector3d(1.38, 0, 0);
  EXPECT_TRUE(boxes_overlap(c1, c2));
}

TEST(Scenario, MissingFileIsInputError) {
  try {
    load_scenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
}

}  // namespace
}  // namespace pivotal::models


namespace pivotal::models {
namespace {

// simulation.plant (models::PlantKind): the high-gain plant takes dopri5 (its reduced
// equations) unless the file names another integrator, and refuses cvode, which does not
// integrate prescribed motion, at the line that asks for it; the torque-servo plant
// refuses dopri5, which does not integrate dynamic joints.
TEST(Scenario, HighGainPlantPicksItsIntegratorAndRefusesCvode) {
  EXPECT_EQ(parse_scenario("version: 1\n", "s.yaml").simulation.plant, PlantKind::TorqueServo);
  EXPECT_EQ(parse_scenario("version: 1\n", "s.yaml").simulation.integrator, IntegratorKind::Cvode);
  const Scenario hg = parse_scenario("version: 1\nsimulation: {plant: high-gain}\n", "s.yaml");
  EXPECT_EQ(hg.simulation.plant, PlantKind::HighGain);
  EXPECT_EQ(hg.simulation.integrator, IntegratorKind::DormandPrince);
  EXPECT_EQ(parse_scenario("version: 1\nsimulation: {plant: high-gain, integrator: rk3}\n", "s.yaml").simulation.integrator,
            IntegratorKind::RungeKutta3);
  // Refused at the line that asks, naming what is wrong.
  const auto refused = [](const std::string& yaml, int line, const std::string& names) {
    try {
      parse_scenario(yaml, "s.yaml");
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << yaml;
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  };
  refused("version: 1\nsimulation:\n  plant: high-gain\n  integrator: cvode\n", 4, "cvode");
  EXPECT_THROW(parse_scenario("version: 1\nsimulation: {plant: position}\n", "s.yaml"), InputError);
  refused("version: 1\nsimulation:\n  integrator: dopri5\n", 3, "high-gain");
}

}  // namespace
}  // namespace pivotal::models
