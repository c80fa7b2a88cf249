// The planner against an independent rigid-body computation written here: rotation
// matrices built by hand (Rodrigues' formula on plain arrays, no Eigen geometry and
// none of the planner's code), composed step by step about each pivot vertex.
#include <gtest/gtest.h>

#include <optional>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "pivotal/analysis/plan_checks.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"
#include "support.h"

namespace pivotal::models {
namespace {

constexpr double kPi = std::numbers::pi;
// Acceptance: the displacement agrees to 1e-6 m with the independent computation.
constexpr double kDisplacementTolerance_m = 1e-6;
constexpr double kYawTolerance_deg = 1e-6;

// ---- an independent rigid-body model of the box ----
using V3 = std::array<double, 3>;
using M3 = std::array<std::array<double, 3>, 3>;

M3 mul(const M3& a, const M3& b) {
  M3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
V3 mul(const M3& a, const V3& v) {
  V3 r{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[i] += a[i][k] * v[k];
  return r;
}
V3 add(V3 a, const V3& b) { for (int i = 0; i < 3; ++i) a[i] += b[i]; return a; }
V3 sub(V3 a, const V3& b) { for (int i = 0; i < 3; ++i) a[i] -= b[i]; return a; }
V3 unit(V3 a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& x : a) x /= n;
  return a;
}
// Rodrigues: R = cos(q) I + sin(q) [u]x + (1 - cos(q)) u u^T.
M3 rot(V3 u, double q) {
  u = unit(u);
  const double c = std::cos(q), s = std::sin(q), k = 1 - c;
  return {{{c + k * u[0] * u[0], k * u[0] * u[1] - s * u[2], k * u[0] * u[2] + s * u[1]},
           {k * u[1] * u[0] + s * u[2], c + k * u[1] * u[1], k * u[1] * u[2] - s * u[0]},
           {k * u[2] * u[0] - s * u[1], k * u[2] * u[1] + s * u[0], c + k * u[2] * u[2]}}};
}

struct TestStep {
  std::string type, vertex;
  V3 axis;
  double angle_deg, duration_s;
};

struct TestSequence {
  std::string label;
  V3 size{0.2, 0.35, 1.2};
  V3 com{0, 0, 0.6};
  double x = 0.45, y = 0, yaw_deg = 0;
  int cycles = 1;
  std::vector<TestStep> steps;
};
void PrintTo(const TestSequence& c, std::ostream* os) { *os << c.label; }

V3 vertex_O(const TestSequence& s, const std::string& name) {
  const double hx = s.size[0] / 2, hy = s.size[1] / 2;
  return {name.rfind("near", 0) == 0 ? -hx : hx, name.find("right") != std::string::npos ? -hy : hy, 0};
}

struct Truth {
  double dx, dy, yaw_deg;
};

Truth independent(const TestSequence& s) {
  M3 R = rot({0, 0, 1}, s.yaw_deg * kPi / 180);
  V3 p{s.x, s.y, 0};
  const V3 c0 = add(p, mul(R, s.com));
  V3 incline_axis{1, 0, 0};
  double turned_deg = 0;  // rotate angles since the last incline (all about the vertical)
  for (int c = 0; c < s.cycles; ++c)
    for (const auto& st : s.steps) {
      const V3 pv = add(p, mul(R, vertex_O(s, st.vertex)));
      V3 axis = st.axis;
      if (st.type == "incline") {
        incline_axis = st.axis;
        turned_deg = 0;
      } else if (st.type == "incline_back") {
        axis = mul(rot({0, 0, 1}, turned_deg * kPi / 180), incline_axis);
      } else {
        turned_deg += st.angle_deg;
      }
      const M3 Q = rot(axis, st.angle_deg * kPi / 180);
      R = mul(Q, R);
      p = add(pv, mul(Q, sub(p, pv)));
    }
  const V3 c1 = add(p, mul(R, s.com));
  return {c1[0] - c0[0], c1[1] - c0[1], std::atan2(R[1][0], R[0][0]) * 180 / kPi};
}

std::string yaml(const TestSequence& s) {
  auto num = [](double v) { char b[40]; std::snprintf(b, sizeof b, "%.17g", v); return std::string(b); };
  auto vec = [&](const V3& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; };
  std::string y = "version: 1\nname: " + s.label + "\nobject:\n  size_m: " + vec(s.size) + "\n  com_m: " + vec(s.com) +
                  "\n  pose: {x_m: " + num(s.x) + ", y_m: " + num(s.y) + ", yaw_deg: " + num(s.yaw_deg) +
                  "}\ngrasp: {height_m: " + num(s.size[2] / 2) + "}\npivot:\n  cycles: " + std::to_string(s.cycles) +
                  "\n  steps:\n";
  for (const auto& st : s.steps) {
    y += "    - {type: " + st.type + ", vertex: " + st.vertex + ", angle_deg: " + num(st.angle_deg) +
         ", duration_s: " + num(st.duration_s);
    if (st.type != "incline_back") y += ", axis: " + vec(st.axis);
    y += "}\n";
  }
  return y;
}

std::vector<TestStep> table2() {
  return {{"incline", "near-right", {3, -1, 0}, 5, 1},  {"rotate", "near-right", {0, 0, 1}, -15, 3},
          {"incline_back", "near-right", {}, -5, 1},    {"incline", "near-left", {3, 1, 0}, -5, 1},
          {"rotate", "near-left", {0, 0, 1}, 15, 3},    {"incline_back", "near-left", {}, 5, 1}};
}

std::vector<TestSequence> sequences() {
  std::vector<TestSequence> v;
  TestSequence paper;
  paper.label = "paper";
  paper.steps = table2();
  v.push_back(paper);

  TestSequence other_box = paper;
  other_box.label = "other-box";
  other_box.size = {0.3, 0.5, 0.9};
  other_box.com = {0.02, -0.03, 0.4};
  v.push_back(other_box);

  TestSequence far;
  far.label = "far-vertices";
  far.steps = {{"incline", "far-right", {3, 1, 0}, 5, 1},  {"rotate", "far-right", {0, 0, 1}, 20, 2},
               {"incline_back", "far-right", {}, -5, 1},   {"incline", "far-left", {3, -1, 0}, -5, 1},
               {"rotate", "far-left", {0, 0, 1}, -10, 2},  {"incline_back", "far-left", {}, 5, 1}};
  v.push_back(far);

  TestSequence angles;
  angles.label = "other-angles-axes";
  angles.steps = {{"incline", "near-right", {2, -1, 0}, 8, 1.5},  {"rotate", "near-right", {0, 0, 1}, -25, 2.5},
                  {"rotate", "near-right", {0, 0, 1}, 5, 1},      {"incline_back", "near-right", {}, -8, 1.5},
                  {"incline", "near-left", {4, 1, 0}, -6, 0.7},   {"rotate", "near-left", {0, 0, 1}, 10, 3.3},
                  {"incline_back", "near-left", {}, 6, 0.9}};
  v.push_back(angles);

  TestSequence cycles = paper;
  cycles.label = "three-cycles";
  cycles.cycles = 3;
  v.push_back(cycles);

  TestSequence yawed = paper;
  yawed.label = "yawed-start";
  yawed.x = 0.5;
  yawed.y = 0.2;
  yawed.yaw_deg = 30;
  v.push_back(yawed);
  return v;
}

class Sequences : public ::testing::TestWithParam<TestSequence> {};

TEST_P(Sequences, DisplacementMatchesIndependentRigidBodyComputation) {
  const TestSequence& s = GetParam();
  const Scenario sc = parse_scenario(yaml(s), s.label + ".yaml");
  const Plan plan = plan_pivot(sc);
  const Truth truth = independent(s);
  EXPECT_NEAR(plan.displacement_m.x(), truth.dx, kDisplacementTolerance_m);
  EXPECT_NEAR(plan.displacement_m.y(), truth.dy, kDisplacementTolerance_m);
  EXPECT_NEAR(plan.final_yaw_rad * 180 / kPi, truth.yaw_deg, kYawTolerance_deg);
  for (const auto& c : analysis::plan_checks(plan)) EXPECT_TRUE(c.passed) << c.name << " = " << c.value;
  // Sanity of the truth itself: the paper's sequence nets two yaws of the CoM about
  // the near vertices; by hand, dx = 0.0906 m and dy = -0.0119 m.
  if (s.label == "paper") {
    EXPECT_NEAR(truth.dx, 0.0906, 1e-4);
    EXPECT_NEAR(truth.dy, -0.0119, 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(Independent, Sequences, ::testing::ValuesIn(sequences()),
                         [](const ::testing::TestParamInfo<TestSequence>& i) { return testing::test_name(i.param.label); });

TEST(Planner, Fig8Shape) {
  // The paper's Fig. 8: "Since the object is first inclined around the axis a before
  // rotating around the axis z, the displacement x reduces first and then increases."
  const Plan plan = plan_pivot(paper_scenario());
  const PlannedStep& first = plan.steps.front();
  ASSERT_EQ(first.step.type, StepType::Incline);
  const double x0 = plan.p_WOcm.front().x();
  for (std::size_t i = first.first_sample + 1; i <= first.last_sample; ++i)
    EXPECT_LT(plan.p_WOcm[i].x(), plan.p_WOcm[i - 1].x()) << "sample " << i;
  EXPECT_LT(plan.p_WOcm[first.last_sample].x(), x0);
  EXPECT_GT(plan.p_WOcm.back().x(), x0);
}

TEST(Planner, SamplesAtTheControlPeriodAndEndsExactly) {
  const Scenario& sc = paper_scenario();
  const Plan plan = plan_pivot(sc);
  EXPECT_EQ(plan.duration_s, 10.0);
  EXPECT_EQ(plan.t_s.size(), static_cast<std::size_t>(10.0 / sc.control.period_s) + 1);
  for (std::size_t i = 1; i < plan.t_s.size(); ++i)
    EXPECT_NEAR(plan.t_s[i] - plan.t_s[i - 1], sc.control.period_s, 1e-12);
  for (const auto& st : plan.steps) EXPECT_EQ(plan.t_s[st.last_sample], st.t_end_s);
}

TEST(Planner, ProfileIsC2) {
  // s(0)=0, s(1)=1; s', s'' vanish at both ends (checked by finite differences, step h,
  // truncation error O(h) for the one-sided second difference: 1e-3 tolerance at h=1e-4).
  constexpr double h = 1e-4, kFd = 1e-3;
  EXPECT_EQ(step_profile(0.0), 0.0);
  EXPECT_EQ(step_profile(1.0), 1.0);
  EXPECT_NEAR((step_profile(h) - step_profile(0)) / h, 0.0, kFd);
  EXPECT_NEAR((step_profile(1) - step_profile(1 - h)) / h, 0.0, kFd);
  EXPECT_NEAR((step_profile(2 * h) - 2 * step_profile(h) + step_profile(0)) / (h * h), 0.0, kFd * 10);
  EXPECT_NEAR((step_profile(1) - 2 * step_profile(1 - h) + step_profile(1 - 2 * h)) / (h * h), 0.0, kFd * 10);
  EXPECT_NEAR(step_profile(0.5), 0.5, 1e-15);  // symmetric about the middle
}

TEST(Planner, HandsMoveRigidlyWithTheObject) {
  const Scenario& sc = paper_scenario();
  const Plan plan = plan_pivot(sc);
  for (std::size_t i = 0; i < plan.t_s.size(); i += 97) {
    EXPECT_NEAR((plan.p_WRH[i] - plan.p_WLH[i]).norm(), sc.object.size_m[1], 1e-12);
    EXPECT_NEAR((plan.p_WRH[i] - plan.p_WOcm[i]).norm(), (hand_point_O(sc, Hand::Right) - sc.object.p_OOcm_O).norm(),
                1e-12);
  }
  EXPECT_NEAR(plan.p_WRH.front().z(), 0.62, 1e-12);
  EXPECT_NEAR(plan.p_WRH.front().y(), -0.175, 1e-12);  // right hand on the -y face
}

// ---- feasibility: a well-formed sequence that cannot be carried out fails a check ----
std::optional<Check> failed(const Plan& plan, const std::string& phrase) {
  for (const auto& c : analysis::plan_checks(plan))
    if (!c.passed && c.name.find(phrase) != std::string::npos) return c;
  return std::nullopt;
}

TEST(Planner, InclineTheWrongWayPushesVerticesIntoTheFloor) {
  const Scenario sc = parse_scenario(
      "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: -5, "
      "duration_s: 1}\n    - {type: incline_back, vertex: near-right, angle_deg: 5, duration_s: 1}\n",
      "wrong.yaml");
  const Plan plan = plan_pivot(sc);
  const std::optional<Check> c = failed(plan, "step 1 (cycle 1, #1) incline near-right: no corner below the floor");
  ASSERT_TRUE(c);
  EXPECT_LT(c->value, -0.01);  // 5 degrees over 0.35 m pushes a vertex about 3 cm down
  EXPECT_TRUE(failed(plan, "step 1 (cycle 1, #1) incline near-right: object left on the named vertex alone"));
}

TEST(Planner, InclineAboutAnEdgeDoesNotLeaveTheVertexAlone) {
  // About the near edge (the y axis through near-right): near-left stays on the floor.
  const Scenario sc = parse_scenario(
      "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-right, axis: [0, 1, 0], angle_deg: -5, "
      "duration_s: 1}\n    - {type: incline_back, vertex: near-right, angle_deg: 5, duration_s: 1}\n",
      "edge.yaml");
  const Plan plan = plan_pivot(sc);
  const std::optional<Check> c = failed(plan, "object left on the named vertex alone");
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->value, 0.0, 1e-12);
  EXPECT_FALSE(failed(plan, "no corner below the floor"));
}

TEST(Planner, RotatingAboutAVertexInTheAirFails) {
  const Scenario sc = parse_scenario(
      "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: 5, "
      "duration_s: 1}\n    - {type: rotate, vertex: far-left, angle_deg: 10, duration_s: 1}\n"
      "    - {type: incline_back, vertex: near-right, angle_deg: -5, duration_s: 1}\n",
      "air.yaml");
  const Plan plan = plan_pivot(sc);
  const std::optional<Check> c = failed(plan, "step 2 (cycle 1, #2) rotate far-left: pivot vertex on the floor");
  ASSERT_TRUE(c);
  EXPECT_GT(c->value, 0.01);
}

TEST(Planner, SequenceThatEndsInclinedFails) {
  const Scenario sc = parse_scenario(
      "version: 1\npivot:\n  steps:\n    - {type: incline, vertex: near-right, axis: [3, -1, 0], angle_deg: 5, "
      "duration_s: 1}\n",
      "tilted.yaml");
  const Plan plan = plan_pivot(sc);
  EXPECT_TRUE(failed(plan, "final pose: object rests on its bottom face"));
}

TEST(Planner, RobotStepsOnceTheObjectHasMovedD) {
  // Each triple of the paper's sequence moves the CoM by a yaw of 15 degrees about a
  // near vertex: |(0.0419, -0.0318)| = 0.0526 m, then |(0.0487, 0.0199)| = 0.0526 m
  // (by hand); with D = 0.05 m the robot steps after both triples.
  Scenario sc = paper_scenario();
  Plan plan = plan_pivot(sc);
  ASSERT_EQ(plan.robot_steps.size(), 2u);
  EXPECT_EQ(plan.robot_steps[0].after_step, 3);
  EXPECT_EQ(plan.robot_steps[1].after_step, 6);
  EXPECT_NEAR(plan.robot_steps[0].object_moved_m.norm(), 0.0526, 1e-4);
  // With D = 0.06 m the first triple is not enough; the distance accumulates until
  // the end of the second: |(0.0906, -0.0119)| = 0.0914 m.
  sc.pivot.step_threshold_m = 0.06;
  plan = plan_pivot(sc);
  ASSERT_EQ(plan.robot_steps.size(), 1u);
  EXPECT_EQ(plan.robot_steps[0].after_step, 6);
  EXPECT_NEAR(plan.robot_steps[0].object_moved_m.norm(), 0.0914, 1e-4);
}

// The plan's clock in a run's, against hand-computed times: the sequence at 3.5 s, a 2 s
// pause at plan time 5 and a 1 s pause at plan time 10 (the plan's end).
TEST(PlanTimeline, StopsThePlansClockForEachPause) {
  constexpr double kExact = 1e-12;
  const PlanTimeline tl{3.5, {{5.0, 2.0}, {10.0, 1.0}}};
  EXPECT_NEAR(tl.run_time(0.0, true), 3.5, kExact);
  EXPECT_NEAR(tl.run_time(5.0, false), 8.5, kExact);   // a step ending at 5 ends before the pause
  EXPECT_NEAR(tl.run_time(5.0, true), 10.5, kExact);   // one starting at 5 starts after it
  EXPECT_NEAR(tl.run_time(7.0, false), 12.5, kExact);
  EXPECT_NEAR(tl.run_time(10.0, false), 15.5, kExact);
  EXPECT_NEAR(tl.run_time(10.0, true), 16.5, kExact);
  EXPECT_NEAR(tl.plan_time(2.0), -1.5, kExact);        // before the sequence
  EXPECT_NEAR(tl.plan_time(8.0), 4.5, kExact);
  EXPECT_NEAR(tl.plan_time(9.7), 5.0, kExact);         // inside the first pause: frozen
  EXPECT_NEAR(tl.plan_time(12.5), 7.0, kExact);
  EXPECT_NEAR(tl.plan_time(16.0), 10.0, kExact);       // inside the last
  EXPECT_NEAR(tl.plan_time(17.0), 10.5, kExact);
  EXPECT_EQ(tl.pause_at(8.5), -1);                     // pauses are (start, end]
  EXPECT_EQ(tl.pause_at(8.6), 0);
  EXPECT_EQ(tl.pause_at(10.5), 0);
  EXPECT_EQ(tl.pause_at(10.6), -1);
  EXPECT_EQ(tl.pause_at(16.0), 1);
  EXPECT_NEAR(tl.pause_start_s(1), 15.5, kExact);
  EXPECT_NEAR(tl.total_pause_s(), 3.0, kExact);
  // Round trip wherever the clock runs.
  for (double tau : {0.3, 4.9, 5.1, 9.9})
    EXPECT_NEAR(tl.plan_time(tl.run_time(tau, true)), tau, kExact) << tau;
}

}  // namespace
}  // namespace pivotal::models
