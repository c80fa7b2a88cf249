// The pivot task's laws (control/pivot_laws.h), each alone against its closed form or a
// fake plant: the phase machine's table, the grip hand against a spring face, the lift
// guard's and the step admittance's integrators, the hands' static share against its
// moment balance and a spring plant, the IK CoM integral against an IK that
// reaches only part of its target, the step sequencer's timing and geometry. PivotTask
// composes them; the whole task's traces are pinned elsewhere (paper_regression, the
// family).
#include <gtest/gtest.h>

#include <cmath>

#include "pivotal/control/pivot_laws.h"
#include "pivotal/models/planner.h"

namespace pivotal::control {
namespace {

// Arithmetic of a few operations per step: what a closed form and the law's update may
// differ by after a few thousand steps.
constexpr double kRounding = 1e-12;

TEST(PhaseMachine, EachPhaseFromItsTimesAndEvents) {
  const double approach = 1.0, start = 3.5, end = 15.5;
  EXPECT_EQ(next_phase(0.5, -1, approach, end, start, false), Phase::Approach);
  EXPECT_EQ(next_phase(1.0, -1, approach, end, start, true), Phase::Approach);  // its end belongs to it
  EXPECT_EQ(next_phase(1.5, -1, approach, end, start, false), Phase::Close);
  EXPECT_EQ(next_phase(1.5, -1, approach, end, start, true), Phase::Settle);
  EXPECT_EQ(next_phase(3.5, -1, approach, end, start, true), Phase::Settle);
  EXPECT_EQ(next_phase(3.6, -1, approach, end, start, false), Phase::Sequence);  // a time, not an event
  EXPECT_EQ(next_phase(9.0, 0, approach, end, start, true), Phase::Step);
  EXPECT_EQ(next_phase(16.0, -1, approach, end, start, true), Phase::Hold);
  EXPECT_EQ(std::string(to_string(Phase::Step)), "step");
}

GripHandOptions hand_options(bool impedance) {
  GripHandOptions o;
  o.impedance = impedance;
  o.grip_force_N = 25.0;
  return o;
}

TEST(GripHand, ApproachesOnTheQuinticThenClosesAtItsSpeedUntilItFeelsTheGrip) {
  GripHand hand(hand_options(false));
  const GripHandOptions o = hand_options(false);
  EXPECT_DOUBLE_EQ(hand.depth_m(), -o.pre_grasp_m);
  // Half way through the approach the quintic is at half: the depth half way between.
  EXPECT_NEAR(hand.step(0.5 * o.approach_s, 0, 0), -0.5 * (o.pre_grasp_m + o.approach_end_m), kRounding);
  EXPECT_NEAR(hand.step(o.approach_s, 0, 0), -o.approach_end_m, kRounding);
  // A spring face at depth 0, 5 kN/m: the hand moves in at close_speed_mps and stops at
  // the first depth where the face pushes back with the grip force.
  constexpr double k = 5000.0;
  double t = o.approach_s;
  int ticks = 0;
  while (!hand.closed() && ticks < 100000) {
    t += o.period_s;
    const double f = k * std::max(hand.depth_m(), 0.0);
    hand.step(t, f, f);
    ++ticks;
  }
  ASSERT_TRUE(hand.closed());
  const double step = o.close_speed_mps * o.period_s;
  EXPECT_GE(k * hand.depth_m(), o.grip_force_N);
  EXPECT_LT(k * (hand.depth_m() - step), o.grip_force_N);
  // In position the hand holds that depth whatever the force.
  const double held = hand.depth_m();
  for (int i = 0; i < 100; ++i) hand.step(t += o.period_s, 100.0, 100.0);
  EXPECT_EQ(hand.depth_m(), held);
}

TEST(GripHand, AHandThatFeelsNoFaceStopsAtItsLargestSqueeze) {
  const GripHandOptions o = hand_options(true);
  GripHand hand(o);
  double t = o.approach_s;
  for (int i = 0; i < 100000 && !hand.closed(); ++i) hand.step(t += o.period_s, 0.0, 0.0);
  ASSERT_TRUE(hand.closed());
  EXPECT_GE(hand.depth_m(), o.max_squeeze_m);
  EXPECT_LT(hand.depth_m() - o.close_speed_mps * o.period_s, o.max_squeeze_m);
}

TEST(GripHand, APositionHandShortOfTheGripAtItsLargestSqueezeClosesOnUntilTheSequence) {
  // A spring face of k = 3000 N/m and a 60 N grip: the closing stops at max_squeeze_m
  // (10 mm, 30 N), short of it; then depth' = g (grip - f): the error decays by
  // (1 - g k T) a period until settle_until_s, and the depth is held after.
  GripHandOptions o = hand_options(false);
  o.grip_force_N = 60.0;
  o.settle_admittance_m_per_Ns = 1.0e-3;
  o.settle_until_s = 5.0;
  constexpr double k = 3000.0;
  GripHand hand(o);
  double t = o.approach_s;
  hand.step(t, 0.0, 0.0);  // the approach's end: 5 mm outside
  while (!hand.closed()) {
    t += o.period_s;
    hand.step(t, k * std::max(hand.depth_m(), 0.0), 0.0);
  }
  const double f0 = k * hand.depth_m();
  ASSERT_LT(f0, o.grip_force_N);  // closed by its depth
  int n = 0;
  while (t + o.period_s <= o.settle_until_s) {
    t += o.period_s;
    hand.step(t, k * hand.depth_m(), 0.0);
    ++n;
  }
  const double predicted = o.grip_force_N - (o.grip_force_N - f0) * std::pow(1.0 - o.settle_admittance_m_per_Ns * k * o.period_s, n);
  EXPECT_NEAR(k * hand.depth_m(), predicted, 1e-9);
  EXPECT_NEAR(k * hand.depth_m(), o.grip_force_N, 0.05);  // 30 N e^(-3 /s x 2.5 s) = 0.017 N left
  const double held = hand.depth_m();
  for (int i = 0; i < 100; ++i) hand.step(t += o.period_s, 0.0, 0.0);  // the sequence: held
  EXPECT_EQ(hand.depth_m(), held);
  // A hand that closed at the grip force is not moved, whatever it feels before the sequence.
  o.grip_force_N = 20.0;
  GripHand firm(o);
  t = o.approach_s;
  firm.step(t, 0.0, 0.0);
  while (!firm.closed()) {
    t += o.period_s;
    firm.step(t, k * std::max(firm.depth_m(), 0.0), 0.0);
  }
  const double closed_at = firm.depth_m();
  for (int i = 0; i < 100; ++i) firm.step(t += o.period_s, 5.0, 0.0);
  EXPECT_EQ(firm.depth_m(), closed_at);
  // Nor is one that felt no face (under settle_min_force_N at its largest squeeze: the box
  // smaller or elsewhere): it stays where it stopped.
  GripHand lost(o);
  t = o.approach_s;
  lost.step(t, 0.0, 0.0);
  while (!lost.closed()) lost.step(t += o.period_s, 0.5 * o.settle_min_force_N, 0.0);
  const double stopped = lost.depth_m();
  for (int i = 0; i < 100; ++i) lost.step(t += o.period_s, 0.5 * o.settle_min_force_N, 0.0);
  EXPECT_EQ(lost.depth_m(), stopped);
}

TEST(GripHand, TheImpedanceHandSettlesAtTheGripForceOnASpringFace) {
  // Eq. (1) has no spring: on a face of stiffness k (below the loop's limit, unfiltered
  // here) it settles where k x = f_d, whatever depth it closed at.
  GripHandOptions o = hand_options(true);
  o.grip_force_N = 40.0;
  GripHand hand(o);
  constexpr double k = 3000.0;
  double t = 0.0;
  for (int i = 0; i < 4000; ++i) {
    t += o.period_s;
    const double f = k * std::max(hand.depth_m(), 0.0);
    hand.step(t, f, f);
  }
  ASSERT_TRUE(hand.closed());
  constexpr double kSettled_N = 1e-6;  // 20 s: many times the loop's 0.1 s time constant
  EXPECT_NEAR(k * hand.depth_m(), o.grip_force_N, kSettled_N);
}

TEST(GripHand, WhileClosingItFollowsItsVerticalForceAndKeepsTheHeightOnceItHolds) {
  // dz' = -k f_z while the hand closes (after the approach, before it holds); then kept.
  GripHandOptions o = hand_options(false);
  o.close_admittance_m_per_Ns = 1.0e-3;
  GripHand hand(o);
  hand.step(0.5 * o.approach_s, 0.0, 0.0, 3.0);  // approaching: not yet
  EXPECT_EQ(hand.dz_m(), 0.0);
  double t = o.approach_s;
  for (int i = 0; i < 10; ++i) hand.step(t += o.period_s, 0.0, 0.0, 3.0);  // 3 N up on the face
  EXPECT_NEAR(hand.dz_m(), -o.close_admittance_m_per_Ns * 3.0 * o.period_s * 10, kRounding);
  hand.step(t += o.period_s, o.grip_force_N, o.grip_force_N, 3.0);  // the tick it closes
  ASSERT_TRUE(hand.closed());
  const double kept = hand.dz_m();
  for (int i = 0; i < 100; ++i) hand.step(t += o.period_s, 30.0, 30.0, -20.0);
  EXPECT_EQ(hand.dz_m(), kept);
  // Off (0): no offset whatever the force.
  GripHand off(hand_options(false));
  for (int i = 0; i < 100; ++i) off.step(o.approach_s + i * o.period_s, 0.0, 0.0, 50.0);
  EXPECT_EQ(off.dz_m(), 0.0);
}

TEST(LiftGuard, LowersAtItsGainPerNewtonOfExcessAndReturnsGeometrically) {
  const LiftGuardOptions o{0.005, 50.0, 0.5, 1.0e-3, 2.0, 0.03};
  LiftGuard g(o);
  // 10 N over the hands' share (25 N of 50) for 100 ticks: dz = -gain 10 T 100.
  for (int i = 0; i < 100; ++i) g.step(35.0);
  EXPECT_NEAR(g.dz_m(), -o.gain_m_per_Ns * 10.0 * o.period_s * 100, kRounding);
  // Below the share: dz (1 - T / return_s)^n.
  const double dz0 = g.dz_m();
  for (int i = 0; i < 200; ++i) g.step(20.0);
  EXPECT_NEAR(g.dz_m(), dz0 * std::pow(1.0 - o.period_s / o.return_s, 200), kRounding);
  // Never below -max_m, never above 0.
  for (int i = 0; i < 100000; ++i) g.step(1000.0);
  EXPECT_EQ(g.dz_m(), -o.max_m);
  for (int i = 0; i < 100000; ++i) g.step(0.0);
  EXPECT_LE(g.dz_m(), 0.0);
  EXPECT_GT(g.dz_m(), -1e-12);
}

TEST(StepAdmittance, EachHandFollowsItsForceChangeWhileSteppingAndReturnsAfter) {
  const StepAdmittanceOptions o{0.005, 1.0e-3, 2.0, 0.03};
  StepAdmittance a(o);
  a.begin({5.0, -3.0});
  for (int i = 0; i < 50; ++i) a.step(true, {9.0, -3.0});  // the right hand 4 N up, the left unchanged
  EXPECT_NEAR(a.dz_m()[0], -o.gain_m_per_Ns * 4.0 * o.period_s * 50, kRounding);
  EXPECT_EQ(a.dz_m()[1], 0.0);
  const double dz0 = a.dz_m()[0];
  for (int i = 0; i < 100; ++i) a.step(false, {100.0, 100.0});  // not stepping: the force no longer counts
  EXPECT_NEAR(a.dz_m()[0], dz0 * std::pow(1.0 - o.period_s / o.return_s, 100), kRounding);
  a.begin({0.0, 0.0});
  for (int i = 0; i < 100000; ++i) a.step(true, {-1000.0, 1000.0});
  EXPECT_EQ(a.dz_m()[0], o.max_m);
  EXPECT_EQ(a.dz_m()[1], -o.max_m);
}

TEST(StaticHandLift, TheHandsNetForceHoldsTheWeightsMomentAboutTheVertex) {
  // The hands' midpoint at d = 0.1 m out from the vertex and h = 0.5 m up, the CoM at
  // (0.12, 0.05, 0.3) m: the moment to hold is m = (W c_y, -W c_x, 0) (the weight's is
  // -m), and the least-norm force at r = (d, 0, h) has F_z = (m x r)_z / |r|^2 =
  // -m_y d / (d^2 + h^2) = W c_x d / (d^2 + h^2), shared evenly.
  constexpr double W = 30.0, d = 0.1, h = 0.5;
  const Eigen::Vector3d r_R(d, -0.2, h), r_L(d, 0.2, h), r_g(0.12, 0.05, 0.3);
  const std::array<double, 2> f = static_hand_lift_N(r_R, r_L, r_g, W);
  const double F_z = W * r_g.x() * d / (d * d + h * h);
  EXPECT_NEAR(f[0], 0.5 * F_z, kRounding);
  EXPECT_NEAR(f[1], 0.5 * F_z, kRounding);
  // A second way: the least-norm force's moment about the vertex is m less its part along r
  // (what a single force at r cannot give), and the force is square to r.
  const Eigen::Vector3d m = -r_g.cross(Eigen::Vector3d(0.0, 0.0, -W)), r = 0.5 * (r_R + r_L);
  const Eigen::Vector3d F = m.cross(r) / r.squaredNorm();
  EXPECT_NEAR((r.cross(F) - (m - m.dot(r) / r.squaredNorm() * r)).norm(), 0.0, kRounding);
  EXPECT_NEAR(F.dot(r), 0.0, kRounding);
  EXPECT_NEAR(F.z(), f[0] + f[1], kRounding);
  // The CoM straight over the hands' line (c_x = 0): nothing to lift.
  const std::array<double, 2> none = static_hand_lift_N(r_R, r_L, Eigen::Vector3d(0.0, 0.05, 0.3), W);
  EXPECT_NEAR(none[0], 0.0, kRounding);
}

TEST(HandShare, OnTheVertexEachHandSettlesAtItsShareOnASpringAndOnAFaceItGivesWayAlongIt) {
  // A spring plant: the hand's vertical force rises by k per metre it is raised, and its
  // force along the face's tangent t by k per metre it moves along t. On the vertex the
  // vertical error decays by (1 - gain k dt) a period; on a face the tangential one does,
  // and the other part of the offset is held.
  const HandShareOptions o{0.005, 2.0e-3, 5.0e-4, 0.03, 0.008};
  constexpr double k = 1.0e4;  // N/m: pivot_task.h's loop figure
  HandShare s(o);
  const Eigen::Vector3d t(0.6, 0.8, 0.0);
  const std::array<double, 2> f0{12.0, -2.0}, want{1.5, 1.5};
  const auto forces = [&](const HandShare& law) {
    std::array<Eigen::Vector3d, 2> f;
    for (std::size_t h = 0; h < 2; ++h) {
      const Eigen::Vector3d& d = law.offset_m()[h];
      f[h] = Eigen::Vector3d(0.0, 0.0, f0[h] + k * d.z()) + (5.0 + k * d.dot(t)) * t;  // 5 N along t at no offset
    }
    return f;
  };
  constexpr int n = 20;  // short of settling: a wrong gain shows at the 1e-3 level
  for (int i = 0; i < n; ++i) s.step(true, true, want, t, forces(s));
  const double decay = std::pow(1.0 - o.vertical_gain_m_per_Ns * k * o.period_s, n);
  for (std::size_t h = 0; h < 2; ++h) {
    EXPECT_NEAR(forces(s)[h].z(), want[h] + (f0[h] - want[h]) * decay, 1e-9) << h;
    EXPECT_EQ(s.offset_m()[h].head<2>(), Eigen::Vector2d::Zero()) << h;  // along the face: held
  }
  const std::array<Eigen::Vector3d, 2> before = s.offset_m();
  for (int i = 0; i < n; ++i) s.step(true, false, want, t, forces(s));
  const double decay_t = std::pow(1.0 - o.tangential_gain_m_per_Ns * k * o.period_s, n);
  for (std::size_t h = 0; h < 2; ++h) {
    EXPECT_NEAR(forces(s)[h].dot(t), 5.0 * decay_t, 1e-9) << h;
    EXPECT_EQ(s.offset_m()[h].z(), before[h].z()) << h;  // vertical: held
    const Eigen::Vector3d& d = s.offset_m()[h];
    EXPECT_NEAR(Eigen::Vector3d(d.x(), d.y(), 0.0).cross(t).norm(), 0.0, kRounding) << h;  // only along t
  }
  // The face's tangent as the task passes it: the object's x axis, tilted with the object
  // and of any length; the law moves along its horizontal direction only.
  HandShare tilted(o);
  const Eigen::Vector3d t_tilted(1.2, 1.6, 0.6), u(0.6, 0.8, 0.0);
  for (int i = 0; i < n; ++i) tilted.step(true, false, want, t_tilted, {Eigen::Vector3d(0, 0, 3.0) + 5.0 * u, 5.0 * u});
  const double moved = -o.tangential_gain_m_per_Ns * 5.0 * o.period_s * n;
  for (std::size_t h = 0; h < 2; ++h) {
    EXPECT_NEAR((tilted.offset_m()[h] - moved * u).norm(), 0.0, kRounding) << h;  // horizontal, along u, by the gain
  }
  // Not active: everything held, whatever the forces.
  const std::array<Eigen::Vector3d, 2> held = s.offset_m();
  s.step(false, true, {100.0, 100.0}, t, {Eigen::Vector3d::Constant(50.0), Eigen::Vector3d::Constant(-50.0)});
  EXPECT_EQ(s.offset_m()[0], held[0]);
  EXPECT_EQ(s.offset_m()[1], held[1]);
  // Capped: the vertical part at +-max_vertical_m, the horizontal part's length at max_m.
  HandShare c(o);
  for (int i = 0; i < 100000; ++i) c.step(true, true, {0.0, 0.0}, t, {Eigen::Vector3d(0, 0, -100.0), Eigen::Vector3d(0, 0, 100.0)});
  EXPECT_EQ(c.offset_m()[0].z(), o.max_vertical_m);
  EXPECT_EQ(c.offset_m()[1].z(), -o.max_vertical_m);
  for (int i = 0; i < 100000; ++i) c.step(true, false, {0.0, 0.0}, t, {100.0 * t, -100.0 * t});
  EXPECT_NEAR(c.offset_m()[0].head<2>().norm(), o.max_m, kRounding);
  // A zero gain holds its part (both hands on eq. (1): the vertical part off).
  HandShare off({0.005, 0.0, 5.0e-4, 0.03, 0.008});
  for (int i = 0; i < 100; ++i) off.step(true, true, {0.0, 0.0}, t, {Eigen::Vector3d(0, 0, 10.0), Eigen::Vector3d(0, 0, -10.0)});
  EXPECT_EQ(off.offset_m()[0], Eigen::Vector3d::Zero());
}

TEST(IkComIntegral, AgainstAnIkThatReachesPartOfItsTargetTheCoMGoesWhereWanted) {
  // The fake IK puts its CoM at a fraction r of its target: the integral settles at the
  // bias that makes r (wanted + b) = wanted, b = wanted (1 - r) / r.
  constexpr double r = 0.6;
  IkComIntegral integral(0.005, 0.1);
  const Eigen::Vector2d wanted(0.03, -0.02);
  Eigen::Vector2d ik_com = Eigen::Vector2d::Zero();
  for (int i = 0; i < 20000; ++i) ik_com = r * integral.target(wanted, ik_com, 0.05);
  constexpr double kConverged_m = 1e-9;
  EXPECT_NEAR((ik_com - wanted).norm(), 0.0, kConverged_m);
  EXPECT_NEAR((integral.bias() - wanted * (1 - r) / r).norm(), 0.0, kConverged_m);
  // An IK that cannot move at all: the bias stops at its cap on each axis.
  IkComIntegral capped(0.005, 0.1);
  for (int i = 0; i < 20000; ++i) capped.target(wanted, Eigen::Vector2d::Zero(), 0.05);
  EXPECT_EQ(capped.bias(), Eigen::Vector2d(0.1, -0.1));
}

TEST(StepSequencer, TheStepsTimingAndTheSolesAndCoMWhereFig11PutsThem) {
  const StepSequencerOptions o{0.005, 1.4, 1.0, 0.03, 20.0};
  const double Ts = o.shift_s, Tm = std::sqrt(2.0) * Ts, Tw = o.swing_s;
  EXPECT_NEAR(StepSequencer::pause_s(o), 2 * Ts + Tm + 2 * Tw, kRounding);
  models::PlanTimeline tl;
  tl.sequence_start_s = 3.5;
  tl.pauses = {{4.0, StepSequencer::pause_s(o)}};
  const Eigen::Vector2d d(0.05, 0.0);
  StepSequencer seq(o, tl, {d});
  const Eigen::Vector3d R0(0.0, -0.1, 0.0), L0(0.0, 0.1, 0.0);
  const auto steps = seq.foot_steps(R0, L0);
  ASSERT_EQ(steps.size(), 2u);
  const double a = tl.pause_start_s(0);
  EXPECT_EQ(steps[0].foot, "left");
  EXPECT_NEAR(steps[0].t_start_s, a + Ts, kRounding);
  EXPECT_NEAR((steps[0].to_W - (L0 + Eigen::Vector3d(d.x(), d.y(), 0))).norm(), 0.0, kRounding);
  EXPECT_EQ(steps[1].foot, "right");
  EXPECT_NEAR(steps[1].t_start_s, a + Ts + Tm + Tw, kRounding);
  // Through the pause: mid-swing of the left foot at its clearance, the right foot still;
  // at the end both moved by d and the CoM's reference on its way to their middle plus the
  // offset it stood at.
  Eigen::Isometry3d XR = Eigen::Isometry3d::Identity(), XL = Eigen::Isometry3d::Identity();
  XR.translation() = R0;
  XL.translation() = L0;
  const Eigen::Vector2d com(0.01, 0.0), centre(0.0, 0.0);
  seq.begin(0, {XR, XL}, com, centre);
  Eigen::Vector2d p = com;
  for (double t = a + o.period_s; t <= a + Ts + 0.5 * Tw + 1e-9; t += o.period_s) p = seq.step(t, XR, XL);
  EXPECT_NEAR(XL.translation().z(), o.height_m, 1e-6);  // 16 s^2 (1 - s)^2 = 1 at s = 1/2 (to the tick's rounding of s)
  EXPECT_EQ(XR.translation(), R0);
  for (double t = a + Ts + 0.5 * Tw; t <= a + StepSequencer::pause_s(o) + 3.0; t += o.period_s) p = seq.step(t, XR, XL);
  EXPECT_NEAR((XR.translation() - (R0 + Eigen::Vector3d(0.05, 0, 0))).norm(), 0.0, kRounding);
  EXPECT_NEAR((XL.translation() - (L0 + Eigen::Vector3d(0.05, 0, 0))).norm(), 0.0, kRounding);
  // 3 s after the last waypoint the reference (time constant 1 / k = 50 ms) is on it.
  const Eigen::Vector2d w3 = 0.5 * (XR.translation() + XL.translation()).head<2>() + (com - centre);
  EXPECT_NEAR((p - w3).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace pivotal::control
