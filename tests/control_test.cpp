// pivotal::control without the simulator: the force filter against the mean of an
// arithmetic series, and the pivot task's close-then-hold grip in the closed loop against
// a fake plant whose closing depth has a closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "pivotal/control/balance.h"
#include "pivotal/control/controller.h"
#include "pivotal/control/force_filter.h"
#include "pivotal/control/impedance_grip.h"
#include "pivotal/control/pivot_task.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/error.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace_schema.h"
#include "support.h"

namespace pivotal::control {
namespace {

// Sums of a few dozen O(1) doubles.
constexpr double kRoundOff = 1e-12;

// Eq. (1) under a force held constant: v(t) = (u / a)(1 - e^{-at}),
// x(t) = (u / a)(t - (1 - e^{-at}) / a), u = (f_d - f) / m, a = c / m. The discrete step
// is exact for a held force, so after n periods it equals the closed form at n T.
TEST(ImpedanceGrip, AHeldForceFollowsTheClosedForm) {
  ImpedanceGripOptions o;  // the paper's scenario: m 10 kg, c 300 N s/m, f_d 25 N, 5 ms
  ImpedanceGrip grip(o);
  constexpr double kHeld_N = 10.0;
  const double u = (o.force_N - kHeld_N) / o.mass_kg, a = o.damping_Ns_per_m / o.mass_kg;
  for (int n = 1; n <= 400; ++n) {
    grip.step(kHeld_N);
    const double t = n * o.period_s;
    const double v = u / a * (1 - std::exp(-a * t)), x = u / a * (t - (1 - std::exp(-a * t)) / a);
    ASSERT_NEAR(grip.velocity_mps(), v, kRoundOff * 400) << n;
    ASSERT_NEAR(grip.offset_m(), x, kRoundOff * 400) << n;
  }
  // Terminal velocity (f_d - f) / c: 50 mm/s after 2 s (60 time constants).
  EXPECT_NEAR(grip.velocity_mps(), (o.force_N - kHeld_N) / o.damping_Ns_per_m, 1e-12);
}

TEST(ImpedanceGrip, WithoutDampingItIsConstantAcceleration) {
  ImpedanceGripOptions o;
  o.damping_Ns_per_m = 0.0;
  ImpedanceGrip grip(o);
  for (int n = 0; n < 100; ++n) grip.step(0.0);
  const double t = 100 * o.period_s, u = o.force_N / o.mass_kg;
  EXPECT_NEAR(grip.offset_m(), 0.5 * u * t * t, kRoundOff);
  EXPECT_NEAR(grip.velocity_mps(), u * t, kRoundOff);
}

TEST(ImpedanceGrip, AgainstACompliantFaceSettlesAtTheDesiredForce) {
  // A fake face 5 mm away, 2 kN/m: f = k max(0, x - gap), read each period (no filter).
  // With no spring in eq. (1) the loop settles where f = f_d: x = gap + f_d / k.
  constexpr double kGap_m = 0.005, kStiffness_Npm = 2000.0;
  ImpedanceGripOptions o;
  ImpedanceGrip grip(o);
  double f = 0.0, f_max = 0.0;
  for (int n = 0; n < 2000; ++n) {  // 10 s
    grip.step(f);
    f = kStiffness_Npm * std::max(0.0, grip.offset_m() - kGap_m);
    f_max = std::max(f_max, f);
  }
  EXPECT_NEAR(f, o.force_N, 1e-6);
  EXPECT_NEAR(grip.offset_m(), kGap_m + o.force_N / kStiffness_Npm, 1e-9);
  // Damping ratio c / (2 sqrt(k m)) = 1.06, over-damped: the force approaches f_d from
  // below, never past it (the hand arrives at the terminal f_d / c = 83 mm/s).
  EXPECT_LE(f_max, o.force_N * (1.0 + 1e-9));
}

TEST(ImpedanceGrip, RefusesInvalidOptions) {
  ImpedanceGripOptions o;
  o.mass_kg = 0.0;
  EXPECT_THROW(ImpedanceGrip{o}, InputError);
  o = {};
  o.period_s = -1.0;
  EXPECT_FALSE(o.validate().empty());
}

TEST(ForceFilter, IsTheMeanOfTheLastNSamples) {
  constexpr int kN = 20;
  ForceFilter f(kN);
  EXPECT_EQ(f.mean(), Eigen::Vector3d::Zero());
  // Samples k = 1, 2, ... of (k, -2k, 0.5): after m < N samples the mean is (m + 1) / 2;
  // after m >= N, the mean of m - N + 1 ... m, which is m - (N - 1) / 2.
  for (int m = 1; m <= 3 * kN; ++m) {
    f.push(Eigen::Vector3d(m, -2.0 * m, 0.5));
    const double expected = m < kN ? (m + 1) / 2.0 : m - (kN - 1) / 2.0;
    EXPECT_NEAR(f.mean().x(), expected, kRoundOff * m) << m;
    EXPECT_NEAR(f.mean().y(), -2.0 * expected, 2 * kRoundOff * m) << m;
    EXPECT_NEAR(f.mean().z(), 0.5, kRoundOff) << m;
    EXPECT_EQ(f.size(), static_cast<std::size_t>(std::min(m, kN)));
  }
}

// A robot reduced to two prismatic "joints": each palm's depth into its face along the
// direction it pushes (negative: outside). Its kinematics reads the depth off the IK's
// palm targets, against the plan's contact points at the start.
class PalmDepthKinematics : public WholeBodyKinematics {
 public:
  explicit PalmDepthKinematics(const models::Plan& plan) : plan_(plan) {}
  double solve(const IkTargets& t, int) override {
    depth_m_ = {(t.p_WRH - plan_.p_WRH.front()).dot(t.n_RH_W), (t.p_WLH - plan_.p_WLH.front()).dot(t.n_LH_W)};
    return 0.0;
  }
  std::vector<double> joint_angles() const override { return {depth_m_[kRight], depth_m_[kLeft]}; }
  Eigen::Isometry3d base() const override { return Eigen::Isometry3d::Identity(); }
  Eigen::Vector3d com_W() const override { return {0.0, 0.0, 0.7}; }
  double mass_kg() const override { return 58.0; }

 private:
  const models::Plan& plan_;
  std::array<double, 2> depth_m_{};
};

// Ideal servos (a palm is where it was commanded one period later) and faces that are
// springs: a palm d deep into its face pushes on it with k max(d, 0) along its normal.
// The wrist sensors read that force; it is the controller's only view of the contact.
class SpringFacePlant : public Plant {
 public:
  SpringFacePlant(double stiffness_N_per_m, const models::Plan& plan) : k_(stiffness_N_per_m), plan_(plan) {}
  double time_s() const override { return t_s_; }
  Sensors sense() override {
    Sensors s;
    s.t_s = t_s_;
    s.q_rad = {depth_m_[kRight], depth_m_[kLeft]};
    const Eigen::Vector3d y = plan_.R_WO.front().col(1);
    s.f_H_W_N[kRight] = k_ * std::max(depth_m_[kRight], 0.0) * y;   // the right palm pushes +y_O
    s.f_H_W_N[kLeft] = -k_ * std::max(depth_m_[kLeft], 0.0) * y;   // the left one -y_O
    return s;
  }
  void actuate(const JointCommands& c) override { commanded_ = c.q_rad; }
  void advance_to(double t_s) override {
    t_s_ = t_s;
    if (commanded_.size() == 2) depth_m_ = {commanded_[0], commanded_[1]};
  }
  void record(const std::vector<Signal>& outputs) override {
    log.push_back({t_s_, depth_m_[kRight], depth_m_[kLeft], output_value(outputs, models::kPhaseColumn)});
  }

  struct Row {
    double t_s, depth_right_m, depth_left_m, phase;
  };
  std::vector<Row> log;

 private:
  double k_;
  const models::Plan& plan_;
  double t_s_ = 0.0;
  std::array<double, 2> depth_m_{-0.03, -0.03};
  std::vector<double> commanded_;
};

TEST(PivotTask, ClosesUntilTheFilteredGripForceThenHoldsThatDepth) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  PivotTaskOptions o;
  o.period_s = 0.005;
  o.force_filter_samples = 20;
  o.grip_force_N = 25.0;
  o.settle_s = 1.0;
  o.impedance_hand = {false, false};  // both hands held in position once closed
  constexpr double kStiffness_N_per_m = 1e4;
  PalmDepthKinematics kin(plan);
  PivotTask task(plan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), kin, o);
  SpringFacePlant plant(kStiffness_N_per_m, plan);
  ClosedLoopOptions lo;
  lo.period_s = o.period_s;
  lo.end_s = task.sequence_start_s() - o.period_s;  // the sequence moves the faces: stop before it
  const ClosedLoopResult r = run_closed_loop(plant, task, lo);
  ASSERT_FALSE(r.failed);

  // Closed form. The palm closes by v T per tick; once inside, its depths are linear in
  // time, so the mean of the last N readings lags the newest by (N - 1) / 2 steps, and the
  // newest reading is the depth commanded one tick before. The hand stops when
  // k (d - (N - 1) / 2 v T) >= F: d = F / k + (N - 1) / 2 v T, up to one step of the grid.
  const double step_m = o.close_speed_mps * o.period_s;
  const double expected_m = o.grip_force_N / kStiffness_N_per_m + (o.force_filter_samples - 1) / 2.0 * step_m;
  const auto& last = plant.log.back();
  for (double d : {last.depth_right_m, last.depth_left_m}) {
    EXPECT_GE(d, expected_m - kRoundOff);
    EXPECT_LE(d, expected_m + step_m + kRoundOff);
  }
  // Held: from the settle phase on, the depth does not change.
  const auto& ph = task.phase_start_s();
  ASSERT_FALSE(std::isnan(ph[static_cast<std::size_t>(Phase::Settle)]));
  for (const auto& row : plant.log)
    if (row.t_s > ph[static_cast<std::size_t>(Phase::Settle)] + o.period_s) {
      EXPECT_EQ(row.depth_right_m, last.depth_right_m) << row.t_s;
      EXPECT_EQ(row.depth_left_m, last.depth_left_m) << row.t_s;
    }
  // The phases in order, at the times the task defines: approach from 0, closing once the
  // approach ends (the tick whose period ends after approach_s), settled when the closed
  // form's depth was reached: (expected - (-approach_end)) / (v T) ticks of closing.
  EXPECT_EQ(ph[static_cast<std::size_t>(Phase::Approach)], 0.0);
  EXPECT_NEAR(ph[static_cast<std::size_t>(Phase::Close)], o.approach_s, kRoundOff);
  const double closing_ticks = (expected_m + o.approach_end_m) / step_m;
  EXPECT_NEAR(ph[static_cast<std::size_t>(Phase::Settle)], o.approach_s + closing_ticks * o.period_s, 2 * o.period_s);
  EXPECT_TRUE(std::isnan(ph[static_cast<std::size_t>(Phase::Sequence)]));
  // The trace's phase column agrees with the machine.
  EXPECT_EQ(plant.log.front().phase, static_cast<double>(Phase::Approach));
  EXPECT_EQ(last.phase, static_cast<double>(Phase::Settle));
}

TEST(PivotTask, RunsThroughSequenceAndHold) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  PivotTaskOptions o;
  PalmDepthKinematics kin(plan);
  PivotTask task(plan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), kin, o);
  SpringFacePlant plant(1e4, plan);
  ClosedLoopOptions lo;
  lo.period_s = o.period_s;
  lo.end_s = task.end_s();
  ASSERT_FALSE(run_closed_loop(plant, task, lo).failed);
  const auto& ph = task.phase_start_s();
  // The sequence starts at approach + close budget + settle, and lasts the plan.
  EXPECT_NEAR(ph[static_cast<std::size_t>(Phase::Sequence)], o.approach_s + o.close_s + o.settle_s, o.period_s + kRoundOff);
  EXPECT_NEAR(ph[static_cast<std::size_t>(Phase::Hold)], task.sequence_start_s() + plan.duration_s, o.period_s + kRoundOff);
  EXPECT_EQ(plant.log.back().phase, static_cast<double>(Phase::Hold));
}

// An interrupt (ClosedLoopOptions::stop, SIGINT in the program) ends the loop at the tick
// it is asked at: that tick recorded, no further one, not a failure.
TEST(PivotTask, AStopRequestEndsTheLoopAtThatTick) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  PivotTaskOptions o;
  PalmDepthKinematics kin(plan);
  PivotTask task(plan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), kin, o);
  SpringFacePlant plant(1e4, plan);
  ClosedLoopOptions lo;
  lo.period_s = o.period_s;
  lo.end_s = task.end_s();
  constexpr long kStopAfter = 7;
  long asked = 0;
  lo.stop = [&] { return ++asked == kStopAfter; };
  const ClosedLoopResult r = run_closed_loop(plant, task, lo);
  EXPECT_FALSE(r.failed);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.ticks, kStopAfter);
  EXPECT_EQ(plant.log.size(), static_cast<std::size_t>(kStopAfter + 1));  // t = 0 and each tick
  EXPECT_NEAR(plant.log.back().t_s, kStopAfter * o.period_s, 1e-12);
}

TEST(PivotTask, RefusesInvalidOptions) {
  const models::Plan plan = models::plan_pivot(models::paper_scenario());
  PalmDepthKinematics kin(plan);
  PivotTaskOptions o;
  o.force_filter_samples = 0;
  EXPECT_EQ(o.validate(), "the force filter needs at least one sample");
  EXPECT_THROW(PivotTask(plan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), kin, o), std::invalid_argument);
}

struct GripRun {
  std::vector<double> right_force_N;  // k max(depth, 0) per tick, settle phase only
  double left_depth_first_m = 0.0, left_depth_last_m = 0.0;
};

// The pivot task with the paper's grip (right hand eq. 1, left in position) closing on
// spring faces of stiffness k, through a long settle phase.
GripRun settle_on_springs(double k_N_per_m, double settle_s) {
  const models::Plan plan = models::plan_pivot(models::paper_scenario());
  PivotTaskOptions o;  // the paper's: m 10 kg, c 300 N s/m, f_d 25 N, N = 20, T = 5 ms
  o.settle_s = settle_s;
  o.balance = false;
  PalmDepthKinematics kin(plan);
  PivotTask task(plan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), kin, o);
  SpringFacePlant plant(k_N_per_m, plan);
  ClosedLoopOptions lo;
  lo.period_s = o.period_s;
  lo.end_s = task.sequence_start_s() - o.period_s;
  EXPECT_FALSE(run_closed_loop(plant, task, lo).failed);
  GripRun r;
  bool first = true;
  for (const auto& row : plant.log)
    if (row.phase == static_cast<double>(Phase::Settle)) {
      r.right_force_N.push_back(k_N_per_m * std::max(row.depth_right_m, 0.0));
      if (first) r.left_depth_first_m = row.depth_left_m, first = false;
      r.left_depth_last_m = row.depth_left_m;
    }
  return r;
}

TEST(PivotTask, TheImpedanceLoopSettlesBelowTheStiffnessItsFilterAllowsAndNotAbove) {
  ImpedanceGripOptions g;  // the paper's
  const double k_limit = grip_loop_stiffness_limit(g, 20);
  // The header's figure: 8.4 kN/m with the 20-sample filter; without it, 123 kN/m.
  EXPECT_NEAR(k_limit, 8.4e3, 0.1e3);
  EXPECT_NEAR(grip_loop_stiffness_limit(g, 1), 123e3, 1e3);
  // Below the limit the right hand settles at f_d (eq. 1 has no spring: the force error is
  // integrated away, exactly) while the left one holds its closing depth.
  constexpr double kSettled_N = 0.01;  // after 3 s at a decay of ~0.97 per period at most
  const GripRun soft = settle_on_springs(0.5 * k_limit, 3.0);
  ASSERT_FALSE(soft.right_force_N.empty());
  EXPECT_NEAR(soft.right_force_N.back(), g.force_N, kSettled_N);
  EXPECT_EQ(soft.left_depth_first_m, soft.left_depth_last_m);
  // Above it the force does not settle: over the last second it still swings by more
  // than a fifth of f_d (the face lets go of the palm when it backs off: a limit cycle).
  const GripRun stiff = settle_on_springs(2.0 * k_limit, 3.0);
  const auto tail = std::vector<double>(stiff.right_force_N.end() - 200, stiff.right_force_N.end());
  const auto [lo, hi] = std::minmax_element(tail.begin(), tail.end());
  EXPECT_GT(*hi - *lo, 0.2 * g.force_N);
}

// The balance law against the lever rule: with the hand forces steady and the CoM
// following its reference (one period late, and off it by a constant, as the IK's
// trade-off leaves it), the CoM settles where the balancing point is at the centre:
//   x* = ( c (M g + sum f^z) + sum z f^x - sum x_i f^z ) / (M g), and likewise in y.
TEST(BalanceLaw, SettlesWhereTheLeverRulePutsTheBalancingPointAtTheCentre) {
  BalanceOptions o;
  const double M = o.robot_mass_kg, g = kStandardGravity_mps2;
  const std::array<HandReading, 2> hands{HandReading{{0.45, -0.2, 0.62}, {-3.0, 25.0, 12.0}},
                                         HandReading{{0.45, 0.2, 0.62}, {-4.0, -23.0, 15.0}}};
  const Eigen::Vector2d c(0.01, -0.005);
  Eigen::Vector2d expected;
  double fz = 0;
  for (const auto& h : hands) fz += h.f_W.z();
  for (int k = 0; k < 2; ++k) {
    double num = c[k] * (M * g + fz);
    for (const auto& h : hands) num += h.p_W.z() * h.f_W[k] - h.p_W[k] * h.f_W.z();
    expected[k] = num / (M * g);
  }
  constexpr double kFixedPoint_m = 1e-9;  // 60 integral times: e^-60 of the start
  const int ticks = static_cast<int>(60.0 * o.integral_s / o.period_s);
  for (const Eigen::Vector2d& bias : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.02, -0.01)}) {
    BalanceLaw law(o);
    Eigen::Vector2d com = c + bias;
    for (int i = 0; i < ticks; ++i) com = law.step(Eigen::Vector3d(com.x(), com.y(), 0.7), hands, c) + bias;
    EXPECT_NEAR(com.x(), expected.x(), kFixedPoint_m) << bias.transpose();
    EXPECT_NEAR(com.y(), expected.y(), kFixedPoint_m) << bias.transpose();
    EXPECT_NEAR(law.balancing_point().x(), c.x(), kFixedPoint_m);
    EXPECT_NEAR(law.balancing_point().y(), c.y(), kFixedPoint_m);
  }
}

TEST(BalanceLaw, KeepsItsReferenceWithinTheLargestOffsetWhateverTheForces) {
  BalanceOptions o;
  BalanceLaw law(o);
  // A 300 N push forward at the hands' height (a sensor fault): the lever rule would put
  // the CoM 3 m back.
  const std::array<HandReading, 2> hands{HandReading{{0.45, -0.2, 0.62}, {300.0, 0, 0}}, HandReading{{0.45, 0.2, 0.62}, {0, 0, 0}}};
  Eigen::Vector2d com(0, 0);
  for (int i = 0; i < 2000; ++i) com = law.step(Eigen::Vector3d(com.x(), com.y(), 0.7), hands, Eigen::Vector2d::Zero());
  EXPECT_NEAR(com.x(), o.max_offset_m, kRoundOff);
  // The fault clears: the reference comes back at once (no wound-up integral), as fast as
  // the feed-forward forgets the 3 m: under 1 cm after 8 of its time constants (3 e^-8 m).
  const std::array<HandReading, 2> none{};
  for (int i = 0; i < static_cast<int>(8.0 * o.feedforward_s / o.period_s); ++i) com = law.step(Eigen::Vector3d(com.x(), com.y(), 0.7), none, Eigen::Vector2d::Zero());
  EXPECT_LT(std::abs(com.x()), 0.01);
  o.integral_s = 0.0;
  EXPECT_EQ(o.validate(), "expected positive balance time constants (s)");
  EXPECT_THROW(BalanceLaw{o}, InputError);
}

TEST(BalanceLaw, APlannedShiftThatPredictsTheForcesMovesTheCoMAtOnceAndAZeroOneIsThePapersLaw) {
  // The robot holds the CoM where the law asks (an ideal IK). At t = 0 the hands start
  // pushing: D, the forces' shift of the balancing point, steps from 0 to D1. Without a
  // plan the reference follows through the feed-forward's low-pass (1 - e^(-t / 1 s) of
  // the way after t, less the integral's part); told D_p = D1 it is at c - D1 from the
  // first period, and p_s at the centre throughout. D_p = 0 is the law without a plan, bit
  // for bit.
  BalanceOptions o;
  const std::array<HandReading, 2> none{};
  const std::array<HandReading, 2> push{HandReading{{0.45, -0.2, 0.62}, {-10.0, 20.0, 6.0}}, HandReading{{0.45, 0.2, 0.62}, {-8.0, -26.0, 4.0}}};
  const Eigen::Vector2d c(0.0, 0.0);
  BalanceLaw probe(o);
  const Eigen::Vector2d D1 = probe.balancing_point_of(Eigen::Vector3d(0.0, 0.0, 0.7), push);  // D at a CoM over c (0)
  ASSERT_GT(D1.norm(), 0.01);
  BalanceLaw plain(o), zero(o), told(o);
  Eigen::Vector2d x_plain = c, x_zero = c, x_told = c;
  x_plain = plain.step(Eigen::Vector3d(0, 0, 0.7), none, c);
  x_zero = zero.step(Eigen::Vector3d(0, 0, 0.7), none, c, Eigen::Vector2d::Zero());
  x_told = told.step(Eigen::Vector3d(0, 0, 0.7), none, c, Eigen::Vector2d::Zero());
  const int half_s = static_cast<int>(0.5 / o.period_s);
  double worst_told = 0.0;
  for (int i = 0; i < half_s; ++i) {
    x_plain = plain.step(Eigen::Vector3d(x_plain.x(), x_plain.y(), 0.7), push, c);
    x_zero = zero.step(Eigen::Vector3d(x_zero.x(), x_zero.y(), 0.7), push, c, Eigen::Vector2d::Zero());
    ASSERT_EQ(x_zero, x_plain) << i;
    // The model exact: D_p is the forces' shift at the CoM where it stands.
    const Eigen::Vector3d at(x_told.x(), x_told.y(), 0.7);
    x_told = told.step(at, push, c, probe.balancing_point_of(at, push) - at.head<2>());
    if (i > 0) worst_told = std::max(worst_told, (told.balancing_point() - c).norm());  // the push's own tick: the CoM still over c
  }
  // Not zero: the forces act at last period's CoM, and D moves with the CoM through the
  // hands' vertical forces by F_z / (M g + F_z) of its step (the lever rule's denominator),
  // on the first step the most.
  const double fz = push[0].f_W.z() + push[1].f_W.z();
  const double share = fz / (o.robot_mass_kg * kStandardGravity_mps2 + fz);
  EXPECT_LT(worst_told, 1.01 * share * D1.norm());
  // And the CoM is where the lever rule puts p_s at the centre (the fixed point of the law
  // above), but for the integral's kick on the push's own tick, T / integral_s of D1.
  Eigen::Vector2d lever;
  for (int k = 0; k < 2; ++k) {
    double num = c[k] * (o.robot_mass_kg * kStandardGravity_mps2 + fz);
    for (const auto& h : push) num += h.p_W.z() * h.f_W[k] - h.p_W[k] * h.f_W.z();
    lever[k] = num / (o.robot_mass_kg * kStandardGravity_mps2);
  }
  EXPECT_LT((x_told - lever).norm(), 1.01 * o.period_s / o.integral_s * D1.norm());
  // Without the plan, half a second after the push p_s is off the centre by e^(-0.5) = 0.61
  // of D1 through the low-pass, less the integral's at most 0.5 s x D1 / 2 s = 0.25 of it
  // (the lever rule's share aside): over 0.35 of D1.
  EXPECT_GT((plain.balancing_point() - c).norm(), (std::exp(-0.5) - 0.25 - share) * D1.norm());
}

// An ideal whole-body IK: it puts every target where it is asked; the CoM is the CoM target.
class IdealKinematics : public WholeBodyKinematics {
 public:
  double solve(const IkTargets& t, int) override {
    last = t;
    com_ = Eigen::Vector3d(t.p_WCom_xy.x(), t.p_WCom_xy.y(), 0.7);
    return 0.0;
  }
  std::vector<double> joint_angles() const override { return {}; }
  Eigen::Isometry3d base() const override { return Eigen::Isometry3d::Identity(); }
  Eigen::Vector3d com_W() const override { return com_; }
  double mass_kg() const override { return 58.0; }
  IkTargets last;

 private:
  Eigen::Vector3d com_ = Eigen::Vector3d(0.0, 0.0, 0.7);
};

// A plant that feels nothing: the task's schedule and targets alone.
class NumbPlant : public Plant {
 public:
  explicit NumbPlant(IdealKinematics& kin) : kin_(kin) {}
  double time_s() const override { return t_s_; }
  Sensors sense() override {
    Sensors s;
    s.t_s = t_s_;
    return s;
  }
  void actuate(const JointCommands&) override {}
  void advance_to(double t_s) override { t_s_ = t_s; }
  void record(const std::vector<Signal>& outputs) override {
    log.push_back({t_s_, kin_.last, output_value(outputs, models::kPhaseColumn)});
  }
  struct Row {
    double t_s;
    IkTargets targets;
    double phase;
  };
  std::vector<Row> log;

 private:
  IdealKinematics& kin_;
  double t_s_ = 0.0;
};

// Stepping (the paper's Fig. 11) against its closed form: at each of the plan's robot steps
// the plan's clock stops for 2 Ts + sqrt(2) Ts + 2 Tw; the CoM goes over the right sole, the
// left sole moves D along the object's motion (lifted by the step height at mid-swing), the
// CoM goes over it, the right sole follows, the CoM returns to the soles' middle; the hands'
// targets stand still meanwhile.
TEST(PivotTask, StepsByDAtThePlansRobotStepsWithTheCoMOverTheStanceSole) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  ASSERT_EQ(plan.robot_steps.size(), 2u);  // after steps 3 and 6 (planner_test)
  PivotTaskOptions o;
  o.balance = false;                  // the CoM target is the soles' middle between steps
  o.impedance_hand = {false, false};  // a numb plant: eq. (1) would push on without end
  o.stepping = true;
  o.step_length_m = 0.05;
  constexpr double kSole_y = 0.095;
  constexpr double kRmcSettled_m = 1e-3;  // k = 20/s: e^{-20 t} of 0.1 m after 0.5 s is 5e-6 m; the quintic's lag below 1 mm
  Eigen::Isometry3d L = Eigen::Isometry3d::Identity(), R = Eigen::Isometry3d::Identity();
  L.translation() = Eigen::Vector3d(0.0, kSole_y, 0.0);
  R.translation() = Eigen::Vector3d(0.0, -kSole_y, 0.0);
  IdealKinematics kin;
  PivotTask task(plan, L, R, kin, o);
  NumbPlant plant(kin);
  ClosedLoopOptions lo;
  lo.period_s = o.period_s;
  lo.end_s = task.end_s();
  ASSERT_FALSE(run_closed_loop(plant, task, lo).failed);

  const double Ts = o.step_shift_s, Tm = std::sqrt(2.0) * Ts, Tw = o.step_swing_s, pause = 2 * Ts + Tm + 2 * Tw;
  const double seq0 = task.sequence_start_s();
  const auto& tl = task.timeline();
  ASSERT_EQ(tl.pauses.size(), 2u);
  EXPECT_NEAR(tl.pauses[0].plan_t_s, 5.0, kRoundOff);
  EXPECT_NEAR(tl.pauses[0].duration_s, pause, kRoundOff);
  EXPECT_NEAR(task.end_s(), seq0 + plan.duration_s + 2 * pause + o.hold_after_s, kRoundOff);
  const auto& ph = task.phase_start_s();
  EXPECT_NEAR(ph[static_cast<std::size_t>(Phase::Step)], seq0 + 5.0, o.period_s + kRoundOff);
  EXPECT_NEAR(ph[static_cast<std::size_t>(Phase::Hold)], seq0 + plan.duration_s + 2 * pause, o.period_s + kRoundOff);
  ASSERT_EQ(task.foot_steps().size(), 4u);

  const auto row_at = [&](double t) -> const NumbPlant::Row& {
    for (const auto& r : plant.log)
      if (r.t_s >= t - 1e-9) return r;
    return plant.log.back();
  };
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < 2; ++k) {
    const Eigen::Vector2d d = o.step_length_m * plan.robot_steps[k].object_moved_m.normalized();
    const double a = tl.pause_start_s(k);
    const Eigen::Vector3d L0 = row_at(a).targets.X_WLS.translation(), R0 = row_at(a).targets.X_WRS.translation();
    // The CoM over the right sole while the left swings; the left sole lifted at mid-swing.
    const auto& mid_left = row_at(a + Ts + 0.5 * Tw);
    EXPECT_NEAR((mid_left.targets.p_WCom_xy - R0.head<2>()).norm(), 0.0, kRmcSettled_m) << k;
    EXPECT_NEAR(mid_left.targets.X_WLS.translation().z() - L0.z(), o.step_height_m, 1e-3) << k;
    EXPECT_EQ(mid_left.phase, static_cast<double>(Phase::Step));
    // The left sole has landed D on, and the CoM is over it while the right swings.
    const auto& mid_right = row_at(a + Ts + Tm + 1.5 * Tw);
    const Eigen::Vector3d L1 = mid_right.targets.X_WLS.translation();
    EXPECT_NEAR((L1 - L0).head<2>().x(), d.x(), kRoundOff) << k;
    EXPECT_NEAR((L1 - L0).head<2>().y(), d.y(), kRoundOff) << k;
    EXPECT_NEAR(L1.z(), L0.z(), kRoundOff);
    EXPECT_NEAR((mid_right.targets.p_WCom_xy - L1.head<2>()).norm(), 0.0, kRmcSettled_m) << k;
    // Both soles D on once the pause ends; the CoM back between them.
    const auto& after = row_at(a + pause);
    const Eigen::Vector3d R1 = after.targets.X_WRS.translation();
    EXPECT_NEAR((R1 - R0).head<2>().x(), d.x(), kRoundOff) << k;
    EXPECT_NEAR((R1 - R0).head<2>().y(), d.y(), kRoundOff) << k;
    EXPECT_NEAR((after.targets.p_WCom_xy - 0.5 * (R1 + L1).head<2>()).norm(), 0.0, kRmcSettled_m) << k;
    // The hands' targets stand still through the pause (the plan's clock stopped, nothing felt).
    for (double u : {0.1, 0.5 * pause, pause - 0.1}) {
      EXPECT_LT((row_at(a + u).targets.p_WRH - row_at(a).targets.p_WRH).norm(), kRoundOff) << k << " " << u;
      EXPECT_LT((row_at(a + u).targets.p_WLH - row_at(a).targets.p_WLH).norm(), kRoundOff) << k << " " << u;
    }
    total += d;
  }
  const IkTargets& end = plant.log.back().targets;
  EXPECT_NEAR((end.X_WLS.translation().head<2>() - Eigen::Vector2d(0.0, kSole_y) - total).norm(), 0.0, kRoundOff);
  EXPECT_NEAR((end.X_WRS.translation().head<2>() - Eigen::Vector2d(0.0, -kSole_y) - total).norm(), 0.0, kRoundOff);
}

}  // namespace
}  // namespace pivotal::control

namespace pivotal::control {
namespace {

// docs/trace-columns.md is the schema's own table: the trace schema's groups, the pivot
// task's declared outputs and the built-in robot's joints. PIVOTAL_WRITE_DOCS=1 rewrites it.
TEST(TraceSchema, TheDocsTableIsGeneratedFromTheSchemaAndThePivotTasksOutputs) {
  const models::Plan plan = models::plan_pivot(models::paper_scenario());
  IdealKinematics kin;
  const PivotTask task(plan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), kin, PivotTaskOptions{});
  std::vector<models::ColumnDoc> outputs;
  for (const Signal& s : task.outputs())
    outputs.push_back({std::string(s.name), std::string(s.unit), std::string(s.frame), std::string(s.meaning)});
  std::vector<std::string> joints;
  const models::RobotModel& robot = models::builtin_robot();
  for (int i : robot.actuated()) joints.push_back(robot.links[static_cast<std::size_t>(i)].joint);
  const std::string table = models::trace_schema_markdown(outputs, joints);
  const std::string path = testing::source_path("docs/trace-columns.md");
  if (std::getenv("PIVOTAL_WRITE_DOCS") != nullptr) {
    std::ofstream(path) << table;
  }
  EXPECT_EQ(testing::read_file(path), table) << path << " is out of step with the schema: PIVOTAL_WRITE_DOCS=1 on this test rewrites it";
  // Each output once, the phase among them under the schema's name.
  std::set<std::string> names;
  for (const auto& o : outputs) EXPECT_TRUE(names.insert(o.name).second) << o.name;
  EXPECT_TRUE(names.count(models::kPhaseColumn));
}

}  // namespace
}  // namespace pivotal::control
