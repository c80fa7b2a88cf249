// The static and the dynamic balancing point: closed forms, the comparison with the paper's printed
// eqs. (4)-(5), and random wrench sets against an independent moment balance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "pivotal/analysis/balance.h"

namespace pivotal::analysis {
namespace {

// Closed forms in doubles: a few ulps of metres-scale quantities.
constexpr double kClosedForm_m = 1e-9;
constexpr double kM_R = 58.0;
constexpr double g = kStandardGravity_mps2;

TEST(Balance, NoHandForceIsTheCoMProjection) {
  const BalancePoint b = static_balancing_point({0.03, -0.02, 0.7}, kM_R, {});
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(b.p_W.x(), 0.03, kClosedForm_m);
  EXPECT_NEAR(b.p_W.y(), -0.02, kClosedForm_m);
  EXPECT_NEAR(b.foot_normal_N, kM_R * g, 1e-9);
}

TEST(Balance, SymmetricGripWithoutVerticalLoadLeavesPsOnTheCoMVertical) {
  const std::array<HandForce, 2> hands = {HandForce{{0.45, -0.175, 0.62}, {0, 25, 0}},
                                          HandForce{{0.45, 0.175, 0.62}, {0, -25, 0}}};
  const BalancePoint b = static_balancing_point({0.01, 0.005, 0.7}, kM_R, hands);
  EXPECT_NEAR(b.p_W.x(), 0.01, kClosedForm_m);
  EXPECT_NEAR(b.p_W.y(), 0.005, kClosedForm_m);
}

TEST(Balance, VerticalLoadAheadMovesPsForwardByTheLeverRule) {
  // The hands hold F up each (the object presses 2F down on the robot) at x_h ahead:
  // lever rule, p_s is the weighted mean of the CoM (weight W) and the hands (2F).
  const double F = 10.0, x_h = 0.45, x_c = 0.0, W = kM_R * g;
  const std::array<HandForce, 2> hands = {HandForce{{x_h, -0.175, 0.62}, {0, 0, F}},
                                          HandForce{{x_h, 0.175, 0.62}, {0, 0, F}}};
  const BalancePoint b = static_balancing_point({x_c, 0, 0.7}, kM_R, hands);
  const double lever = (W * x_c + 2 * F * x_h) / (W + 2 * F);
  EXPECT_NEAR(b.p_W.x(), lever, kClosedForm_m);
  EXPECT_GT(b.p_W.x(), x_c);  // forward
  EXPECT_NEAR(b.foot_normal_N, W + 2 * F, 1e-9);

  // The paper's printed form moves it backward by about as much: the sign of the f^z
  // term is reversed. For this case its x_s solves x_s (W - 2F) = W x_c - 2 F x_h.
  const BalancePoint printed = static_balancing_point_as_printed({x_c, 0, 0.7}, kM_R, hands);
  EXPECT_NEAR(printed.p_W.x(), (W * x_c - 2 * F * x_h) / (W - 2 * F), kClosedForm_m);
  EXPECT_LT(printed.p_W.x(), x_c);
  // 20 N held 0.45 m ahead of a 58 kg robot: 15.3 mm forward, printed 16.4 mm back.
  EXPECT_NEAR(b.p_W.x(), 0.0153, 1e-4);
  EXPECT_NEAR(printed.p_W.x() - b.p_W.x(), -0.0317, 1e-4);
}

TEST(Balance, HorizontalPushAtHeightTipsBackward) {
  // Pushing the object forward (+x) at height z: the reaction pushes the robot back;
  // p_s moves back by z F / W. Both forms agree on this term.
  const double F = 20.0, z = 0.62, W = kM_R * g;
  const std::array<HandForce, 1> hand = {HandForce{{0.45, 0, z}, {F, 0, 0}}};
  EXPECT_NEAR(static_balancing_point({0, 0, 0.7}, kM_R, hand).p_W.x(), -z * F / W, kClosedForm_m);
  EXPECT_NEAR(static_balancing_point_as_printed({0, 0, 0.7}, kM_R, hand).p_W.x(), -z * F / W, kClosedForm_m);
}

TEST(Balance, LiftingTheRobotHasNoBalancingPoint) {
  const std::array<HandForce, 1> hand = {HandForce{{0.4, 0, 0.6}, {0, 0, -kM_R * g - 1.0}}};  // hands pull the robot up
  EXPECT_FALSE(static_balancing_point({0, 0, 0.7}, kM_R, hand).valid);
}

TEST(Balance, RandomWrenchesAgreeWithAnIndependentMomentBalance) {
  // Independent: the total moment about p = (x, y, 0) of every force on the robot
  // (weight at the CoM, -f_i at p_i) has zero horizontal part; with M_0 the moment
  // about the origin and F the total force, M_0 - p x F = 0 horizontally gives
  // y = M_0x / F_z and x = -M_0y / F_z.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d com(0.1 * u(rng), 0.1 * u(rng), 0.6 + 0.2 * u(rng));
    std::vector<HandForce> hands(1 + trial % 3);
    for (auto& h : hands) {
      h.p_W = {0.4 + 0.2 * u(rng), 0.3 * u(rng), 0.5 + 0.4 * u(rng)};
      h.f_W = {40 * u(rng), 40 * u(rng), 40 * u(rng)};
    }
    const Eigen::Vector3d weight(0, 0, -kM_R * g);
    Eigen::Vector3d M0 = com.cross(weight), F = weight;
    for (const auto& h : hands) {
      M0 += h.p_W.cross(-h.f_W);
      F += -h.f_W;
    }
    const Eigen::Vector2d expected(-M0.y() / F.z(), M0.x() / F.z());
    const BalancePoint b = static_balancing_point(com, kM_R, hands);
    ASSERT_TRUE(b.valid);
    EXPECT_NEAR(b.p_W.x(), expected.x(), kClosedForm_m) << trial;
    EXPECT_NEAR(b.p_W.y(), expected.y(), kClosedForm_m) << trial;
    EXPECT_NEAR(b.foot_normal_N, -F.z(), 1e-9);
  }
}

TEST(DynamicBalance, WithoutAccelerationItIsTheStaticPoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d com(0.1 * u(rng), 0.1 * u(rng), 0.7);
    std::vector<HandForce> hands(2);
    for (auto& h : hands) h = {{0.45, 0.2 * u(rng), 0.6}, {30 * u(rng), 30 * u(rng), 30 * u(rng)}};
    const BalancePoint s = static_balancing_point(com, kM_R, hands);
    const BalancePoint d = dynamic_balancing_point(com, Eigen::Vector3d::Zero(), kM_R, hands);
    ASSERT_TRUE(s.valid && d.valid);
    EXPECT_NEAR((s.p_W - d.p_W).norm(), 0.0, kClosedForm_m) << trial;
  }
}

TEST(DynamicBalance, WithoutHandsItIsTheCartTableZmp) {
  // Kajita's cart-table: x_zmp = x - z a_x / (g + a_z).
  const Eigen::Vector3d com(0.02, -0.01, 0.7), a(0.8, -0.3, 0.5);
  const BalancePoint d = dynamic_balancing_point(com, a, kM_R, {});
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.p_W.x(), com.x() - com.z() * a.x() / (g + a.z()), kClosedForm_m);
  EXPECT_NEAR(d.p_W.y(), com.y() - com.z() * a.y() / (g + a.z()), kClosedForm_m);
  EXPECT_NEAR(d.foot_normal_N, kM_R * (g + a.z()), 1e-9);
}

TEST(DynamicBalance, RandomWrenchesAndAccelerationsAgreeWithAnIndependentMomentBalance) {
  // Independent: with the d'Alembert force -M a at the CoM, the forces on the robot are in
  // equilibrium; the horizontal moment about the point vanishes (as in the static test).
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d com(0.1 * u(rng), 0.1 * u(rng), 0.6 + 0.2 * u(rng)), a(2 * u(rng), 2 * u(rng), 2 * u(rng));
    std::vector<HandForce> hands(1 + trial % 3);
    for (auto& h : hands) {
      h.p_W = {0.4 + 0.2 * u(rng), 0.3 * u(rng), 0.5 + 0.4 * u(rng)};
      h.f_W = {40 * u(rng), 40 * u(rng), 40 * u(rng)};
    }
    const Eigen::Vector3d load = Eigen::Vector3d(0, 0, -kM_R * g) - kM_R * a;
    Eigen::Vector3d M0 = com.cross(load), F = load;
    for (const auto& h : hands) {
      M0 += h.p_W.cross(-h.f_W);
      F += -h.f_W;
    }
    const BalancePoint d = dynamic_balancing_point(com, a, kM_R, hands);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.p_W.x(), -M0.y() / F.z(), kClosedForm_m) << trial;
    EXPECT_NEAR(d.p_W.y(), M0.x() / F.z(), kClosedForm_m) << trial;
    EXPECT_NEAR(d.foot_normal_N, -F.z(), 1e-9);
  }
}

TEST(DynamicBalance, TheRateOfAngularMomentumIsTheDAlembertCoupleOfTheMomentBalance) {
  // Independent: the inertial couple -L' joins the d'Alembert force -M a; the horizontal
  // moment about the point still vanishes.
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d com(0.1 * u(rng), 0.1 * u(rng), 0.6 + 0.2 * u(rng)), a(2 * u(rng), 2 * u(rng), 2 * u(rng)),
        Ldot(5 * u(rng), 5 * u(rng), 5 * u(rng));
    std::vector<HandForce> hands(trial % 3);
    for (auto& h : hands) {
      h.p_W = {0.4 + 0.2 * u(rng), 0.3 * u(rng), 0.5 + 0.4 * u(rng)};
      h.f_W = {40 * u(rng), 40 * u(rng), 40 * u(rng)};
    }
    const Eigen::Vector3d load = Eigen::Vector3d(0, 0, -kM_R * g) - kM_R * a;
    Eigen::Vector3d M0 = com.cross(load) - Ldot, F = load;
    for (const auto& h : hands) {
      M0 += h.p_W.cross(-h.f_W);
      F += -h.f_W;
    }
    const BalancePoint d = dynamic_balancing_point(com, a, Ldot, kM_R, hands);
    ASSERT_TRUE(d.valid);
    EXPECT_NEAR(d.p_W.x(), -M0.y() / F.z(), kClosedForm_m) << trial;
    EXPECT_NEAR(d.p_W.y(), M0.x() / F.z(), kClosedForm_m) << trial;
  }
  // Without hands or acceleration: a pitching trunk (L'_y > 0) moves the point back by
  // L'_y / (M g).
  const BalancePoint p = dynamic_balancing_point(Eigen::Vector3d(0, 0, 0.7), Eigen::Vector3d::Zero(),
                                                 Eigen::Vector3d(0.3, 2.0, 0.0), kM_R, {});
  EXPECT_NEAR(p.p_W.x(), -2.0 / (kM_R * g), kClosedForm_m);
  EXPECT_NEAR(p.p_W.y(), 0.3 / (kM_R * g), kClosedForm_m);
}

}  // namespace
}  // namespace pivotal::analysis
