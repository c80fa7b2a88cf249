// pivotal::control without the simulator: the force filter against the mean of an
// arithmetic series, and the pivot task's close-then-hold grip in the closed loop against
// a fake plant whose closing depth has a closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "pivotal/control/controller.h"
#include "pivotal/control/force_filter.h"
#include "pivotal/control/impedance_grip.h"
#include "pivotal/control/pivot_task.h"
#include "pivotal/models/error.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"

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
  void record(const std::vector<double>& signals) override { log.push_back({t_s_, depth_m_[kRight], depth_m_[kLeft], signals.back()}); }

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

TEST(PivotTask, RefusesInvalidOptions) {
  const models::Plan plan = models::plan_pivot(models::paper_scenario());
  PalmDepthKinematics kin(plan);
  PivotTaskOptions o;
  o.force_filter_samples = 0;
  EXPECT_EQ(o.validate(), "the force filter needs at least one sample");
  EXPECT_THROW(PivotTask(plan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), kin, o), std::invalid_argument);
}

}  // namespace
}  // namespace pivotal::control
