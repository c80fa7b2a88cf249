// pivotal::cvode::Integrator against closed forms and published reference values.
#include "pivotal/cvode/integrator.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using pivotal::cvode::Integrator;
using pivotal::cvode::Options;
using pivotal::cvode::Stats;

Options tight() {
  Options o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-12;
  return o;
}

// BDF controls the local error per step to about rtol; the global error over a run of a
// few hundred steps on a decaying (contractive) problem stays within a hundred times
// that. Applied to the tight() options: 100 × 1e-8.
constexpr double kGlobalErrorTight = 1e-6;

TEST(Cvode, ExponentialDecayMatchesTheClosedForm) {
  constexpr double k = 2.0;  // 1/s
  Integrator integrator(1, [&](double, const double* y, double* ydot) {
    ydot[0] = -k * y[0];
    return 0;
  }, tight());
  const double y0 = 3.0;
  integrator.reset(0.0, &y0);
  for (const double t : {0.01, 0.1, 0.5, 1.0, 2.0, 3.0}) {
    double y = 0.0;
    ASSERT_TRUE(integrator.advance(t, &y)) << integrator.message();
    EXPECT_DOUBLE_EQ(integrator.time(), t);
    const double exact = y0 * std::exp(-k * t);
    EXPECT_NEAR(y, exact, kGlobalErrorTight * std::abs(exact) + 1e-12) << "t = " << t;
  }
  EXPECT_TRUE(integrator.message().empty()) << integrator.message();
}

TEST(Cvode, PerComponentAbsoluteTolerancesApplyToTheirComponents) {
  // Pure absolute control (rtol 0) on y0' = -y0 (slow) and y1' = -50 y1 (fast transient).
  // A loose tolerance on the fast component lets the step grow sooner: fewer steps than
  // with both tight, and each component within a hundred times its own tolerance.
  constexpr double kLoose = 1e-3, kTight = 1e-9, kGlobalFactor = 100.0;
  const auto run = [&](double atol_fast, std::array<double, 2>& y) {
    Options o;
    o.relative_tolerance = 0.0;
    o.absolute_tolerances = {kTight, atol_fast};
    Integrator integrator(2, [](double, const double* x, double* xdot) {
      xdot[0] = -x[0];
      xdot[1] = -50.0 * x[1];
      return 0;
    }, o);
    const std::array<double, 2> y0 = {1.0, 1.0};
    integrator.reset(0.0, y0.data());
    EXPECT_TRUE(integrator.advance(1.0, y.data())) << integrator.message();
    return integrator.stats().steps;
  };
  std::array<double, 2> loose{}, tight{};
  const long steps_loose = run(kLoose, loose), steps_tight = run(kTight, tight);
  EXPECT_LT(steps_loose, steps_tight);
  EXPECT_LT(std::abs(loose[0] - std::exp(-1.0)), kGlobalFactor * kTight);
  EXPECT_LT(std::abs(loose[1] - std::exp(-50.0)), kGlobalFactor * kLoose);
  EXPECT_LT(std::abs(tight[1] - std::exp(-50.0)), kGlobalFactor * kTight);
}

TEST(Cvode, DefaultOptionsMeetTheirLooserTolerance) {
  // Defaults: rtol 1e-4, atol 1e-6; allow a hundred times rtol as above.
  constexpr double kGlobalErrorDefault = 1e-2;
  Integrator integrator(1, [](double, const double* y, double* ydot) {
    ydot[0] = -y[0];
    return 0;
  });
  const double y0 = 1.0;
  integrator.reset(0.0, &y0);
  double y = 0.0;
  ASSERT_TRUE(integrator.advance(2.0, &y)) << integrator.message();
  EXPECT_NEAR(y, std::exp(-2.0), kGlobalErrorDefault * std::exp(-2.0));
}

// y' = A y with A = R diag(l1, l2) R^T, R the rotation by 45 degrees: eigenvalues -1 and
// -1e4 mixed in both components. y(t) = R diag(exp(l1 t), exp(l2 t)) R^T y0.
TEST(Cvode, StiffLinearSystemMatchesTheMatrixExponential) {
  constexpr double l1 = -1.0;
  constexpr double l2 = -1e4;
  constexpr double a = 0.5 * (l1 + l2);
  constexpr double b = 0.5 * (l1 - l2);
  Integrator integrator(2, [&](double, const double* y, double* ydot) {
    ydot[0] = a * y[0] + b * y[1];
    ydot[1] = b * y[0] + a * y[1];
    return 0;
  }, tight());
  const std::array<double, 2> y0{1.0, 0.0};
  integrator.reset(0.0, y0.data());
  for (const double t : {1e-4, 1e-3, 0.1, 1.0, 5.0}) {
    std::array<double, 2> y{};
    ASSERT_TRUE(integrator.advance(t, y.data())) << integrator.message();
    const double e1 = std::exp(l1 * t);
    const double e2 = std::exp(l2 * t);
    const double exact0 = 0.5 * ((e1 + e2) * y0[0] + (e1 - e2) * y0[1]);
    const double exact1 = 0.5 * ((e1 - e2) * y0[0] + (e1 + e2) * y0[1]);
    // The components are O(1) at first, so the bound is absolute against a scale of 1.
    EXPECT_NEAR(y[0], exact0, kGlobalErrorTight) << "t = " << t;
    EXPECT_NEAR(y[1], exact1, kGlobalErrorTight) << "t = " << t;
  }
  // An explicit method is stable only for h < 2 / 1e4 s: at least 25 000 steps to t = 5 s.
  // BDF's step follows the slow mode once the fast one has died out.
  constexpr long kExplicitStepsNeeded = 25000;
  EXPECT_LT(integrator.stats().steps, kExplicitStepsNeeded / 10) << "the stiffness was not handled implicitly";
}

// Robertson's chemical kinetics (Hairer & Wanner, Solving ODEs II, IV.1 and IV.10),
// y(0) = (1, 0, 0), integrated to t = 40.
TEST(Cvode, RobertsonMatchesThePublishedReference) {
  // The reference y(40) of Hairer & Wanner's stiff test set (also the value of the SciPy
  // Radau and CVODE example runs at tight tolerances), to 10 digits.
  constexpr std::array<double, 3> kReference{0.7158270687, 9.185534765e-6, 0.2841637457};
  // The brief's requirement; tight() gives 1e-8 locally, so this has margin for the
  // reference's own 10 digits and the global error.
  constexpr double kRelativeTolerance = 1e-4;
  Options o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-14;  // scalar: far below y2 ~ 1e-5, or y2 is not resolved
  Integrator integrator(3, [](double, const double* y, double* ydot) {
    ydot[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    ydot[2] = 3e7 * y[1] * y[1];
    ydot[1] = -ydot[0] - ydot[2];
    return 0;
  }, o);
  const std::array<double, 3> y0{1.0, 0.0, 0.0};
  integrator.reset(0.0, y0.data());
  std::array<double, 3> y{};
  ASSERT_TRUE(integrator.advance(40.0, y.data())) << integrator.message();
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(y[i], kReference[i], kRelativeTolerance * kReference[i]) << "component " << i;
  // Mass is conserved by the equations (the rows of f sum to 0) and by any linear multistep method.
  constexpr double kMassConservation = 1e-12;
  EXPECT_NEAR(y[0] + y[1] + y[2], 1.0, kMassConservation);
  const Stats s = integrator.stats();
  EXPECT_GT(s.jacobian_evaluations, 0);
  // The difference-quotient Jacobian costs n = 3 extra evaluations per Jacobian.
  EXPECT_GE(s.rhs_evaluations, s.steps + 3 * s.jacobian_evaluations);
}

// y' = -k (y - u) with the input u switching from 1 to -2 at t = 1 s: reset() at the switch,
// y = u + (y(t_s) - u) exp(-k (t - t_s)) on each piece.
TEST(Cvode, ResetAfterADiscontinuityMatchesThePiecewiseClosedForm) {
  constexpr double k = 3.0;
  double u = 1.0;
  Integrator integrator(1, [&](double, const double* y, double* ydot) {
    ydot[0] = -k * (y[0] - u);
    return 0;
  }, tight());
  double y = 0.0;
  integrator.reset(0.0, &y);
  ASSERT_TRUE(integrator.advance(1.0, &y)) << integrator.message();
  const double y_switch = 1.0 - std::exp(-k);
  EXPECT_NEAR(y, y_switch, kGlobalErrorTight);
  const long steps_first = integrator.stats().steps;

  u = -2.0;
  integrator.reset(1.0, &y);
  EXPECT_DOUBLE_EQ(integrator.time(), 1.0);
  EXPECT_EQ(integrator.stats().steps, steps_first) << "reset() must keep the counters";
  ASSERT_TRUE(integrator.advance(2.5, &y)) << integrator.message();
  const double exact = u + (y_switch - u) * std::exp(-k * 1.5);
  EXPECT_NEAR(y, exact, kGlobalErrorTight * 3.0);  // scale: |u| up to 2, and two pieces
  EXPECT_GT(integrator.stats().steps, steps_first) << "the counters must be cumulative";
}

TEST(Cvode, NegativeRhsReturnStopsWithAMessage) {
  Integrator integrator(1, [](double t, const double* y, double* ydot) {
    if (t > 0.5) return -1;
    ydot[0] = -y[0];
    return 0;
  });
  const double y0 = 1.0;
  integrator.reset(0.0, &y0);
  double y = 0.0;
  EXPECT_FALSE(integrator.advance(1.0, &y));
  EXPECT_NE(integrator.message().find("CV_RHSFUNC_FAIL"), std::string::npos) << integrator.message();
  EXPECT_NE(integrator.message().find("right-hand side routine failed"), std::string::npos) << integrator.message();
  // The state written is the last one reached, at or before the failure.
  EXPECT_LE(integrator.time(), 0.5 + 1e-12);
  EXPECT_GT(integrator.time(), 0.0);
  EXPECT_NEAR(y, std::exp(-integrator.time()), 1e-2);
}

TEST(Cvode, ExceptionInRhsStopsWithItsMessage) {
  Integrator integrator(1, [](double t, const double* y, double* ydot) {
    if (t > 0.25) throw std::runtime_error("model exploded");
    ydot[0] = -y[0];
    return 0;
  });
  const double y0 = 1.0;
  integrator.reset(0.0, &y0);
  double y = 0.0;
  EXPECT_FALSE(integrator.advance(1.0, &y));
  EXPECT_NE(integrator.message().find("CV_RHSFUNC_FAIL"), std::string::npos) << integrator.message();
  EXPECT_NE(integrator.message().find("model exploded"), std::string::npos) << integrator.message();

  // A reset() recovers the integrator.
  integrator.reset(0.0, &y0);
  EXPECT_TRUE(integrator.advance(0.2, &y)) << integrator.message();
  EXPECT_TRUE(integrator.message().empty());
}

TEST(Cvode, RecoverableRhsErrorIsRetriedWithASmallerStep) {
  int failures_left = 3;
  Integrator integrator(1, [&](double t, const double* y, double* ydot) {
    if (t > 0.5 && failures_left > 0) {
      --failures_left;
      return 1;
    }
    ydot[0] = -y[0];
    return 0;
  }, tight());
  const double y0 = 1.0;
  integrator.reset(0.0, &y0);
  double y = 0.0;
  ASSERT_TRUE(integrator.advance(1.0, &y)) << integrator.message();
  EXPECT_EQ(failures_left, 0);
  EXPECT_NEAR(y, std::exp(-1.0), kGlobalErrorTight);
}

TEST(Cvode, TooManyStepsFailsAtTheTimeReached) {
  Options o = tight();
  o.max_steps = 10;
  Integrator integrator(1, [](double, const double* y, double* ydot) {
    ydot[0] = -y[0];
    return 0;
  }, o);
  const double y0 = 1.0;
  integrator.reset(0.0, &y0);
  double y = 0.0;
  EXPECT_FALSE(integrator.advance(10.0, &y));
  EXPECT_NE(integrator.message().find("CV_TOO_MUCH_WORK"), std::string::npos) << integrator.message();
  EXPECT_GT(integrator.time(), 0.0);
  EXPECT_LT(integrator.time(), 10.0);
  EXPECT_EQ(integrator.stats().steps, 10);
  // Ten tight first steps are all short: the global error is still about rtol.
  EXPECT_NEAR(y, std::exp(-integrator.time()), kGlobalErrorTight);
}

TEST(Cvode, MaxStepLimitsTheStepSize) {
  Options o;
  o.max_step_s = 0.01;
  Integrator integrator(1, [](double, const double*, double* ydot) {
    ydot[0] = 1.0;  // so smooth that without the limit CVODE takes a handful of steps
    return 0;
  }, o);
  const double y0 = 0.0;
  integrator.reset(0.0, &y0);
  double y = 0.0;
  ASSERT_TRUE(integrator.advance(1.0, &y)) << integrator.message();
  EXPECT_GE(integrator.stats().steps, 100);
  EXPECT_NEAR(y, 1.0, 1e-9);  // y' = 1 is integrated exactly by every BDF order
}

TEST(Cvode, StatsGrowWithEachAdvance) {
  Integrator integrator(2, [](double, const double* y, double* ydot) {
    ydot[0] = y[1];
    ydot[1] = -y[0];
    return 0;
  });
  const std::array<double, 2> y0{1.0, 0.0};
  integrator.reset(0.0, y0.data());
  EXPECT_EQ(integrator.stats().steps, 0);
  Stats before = integrator.stats();
  std::array<double, 2> y{};
  for (int i = 1; i <= 3; ++i) {
    ASSERT_TRUE(integrator.advance(2.0 * i, y.data())) << integrator.message();
    const Stats after = integrator.stats();
    EXPECT_GT(after.steps, before.steps);
    EXPECT_GT(after.rhs_evaluations, before.rhs_evaluations);
    EXPECT_GE(after.nonlinear_iterations, after.steps);  // at least one Newton iteration per step
    EXPECT_GE(after.jacobian_evaluations, before.jacobian_evaluations);
    EXPECT_GE(after.error_test_failures, before.error_test_failures);
    EXPECT_GE(after.convergence_failures, before.convergence_failures);
    before = after;
  }
  EXPECT_GT(before.jacobian_evaluations, 0);
  EXPECT_EQ(integrator.size(), 2u);
}

TEST(Cvode, NothingIsPrintedAndWarningsLandInTheMessage) {
  bool fail = false;
  Integrator integrator(1, [&](double, const double* y, double* ydot) {
    ydot[0] = -y[0];
    return fail ? -1 : 0;
  });
  // At t = 1e20 (doubles 16384 apart) the first steps are below the spacing of doubles:
  // CVODE warns "t + h = t" ten times, then that it will stop warning.
  const double y0 = 1.0;
  integrator.reset(1e20, &y0);
  double y = 0.0;
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const bool warned = integrator.advance(1e20 + 1e5, &y);
  const std::string warning = integrator.message();
  fail = true;
  integrator.reset(0.0, &y0);
  const bool failed = !integrator.advance(1.0, &y);
  const std::string error = integrator.message();
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(warned) << warning;
  EXPECT_NE(warning.find("CV_WARNING: CVode: Internal t = 1e+20 and h = "), std::string::npos) << warning;
  EXPECT_NE(warning.find("are such that t + h = t on the next step"), std::string::npos) << warning;
  EXPECT_NE(warning.find("warnings in all)"), std::string::npos) << warning;
  EXPECT_TRUE(failed);
  EXPECT_NE(error.find("CV_RHSFUNC_FAIL"), std::string::npos) << error;
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(Cvode, AdvanceToTheCurrentTimeReturnsTheState) {
  Integrator integrator(1, [](double, const double* y, double* ydot) {
    ydot[0] = -y[0];
    return 0;
  });
  const double y0 = 4.0;
  integrator.reset(1.0, &y0);
  double y = 0.0;
  EXPECT_TRUE(integrator.advance(1.0, &y)) << integrator.message();
  EXPECT_EQ(y, 4.0);
}

TEST(Cvode, AdvanceBeforeResetFails) {
  Integrator integrator(1, [](double, const double*, double* ydot) {
    ydot[0] = 0.0;
    return 0;
  });
  double y = 0.0;
  EXPECT_FALSE(integrator.advance(1.0, &y));
  EXPECT_NE(integrator.message().find("before reset()"), std::string::npos) << integrator.message();
}

TEST(Cvode, InvalidArgumentsSayWhatIsWrong) {
  const Integrator::Rhs rhs = [](double, const double*, double* ydot) {
    ydot[0] = 0.0;
    return 0;
  };
  const auto message_of = [&](std::size_t n, const Integrator::Rhs& f, const Options& o) -> std::string {
    try {
      Integrator integrator(n, f, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(nothing thrown)";
  };
  EXPECT_NE(message_of(0, rhs, {}).find("n = 0"), std::string::npos);
  EXPECT_NE(message_of(1, nullptr, {}).find("right-hand side is empty"), std::string::npos);
  Options o;
  o.relative_tolerance = -1.0;
  EXPECT_NE(message_of(1, rhs, o).find("relative_tolerance must be >= 0, got -1"), std::string::npos);
  o = {};
  o.absolute_tolerances = {1e-6, 1e-6};
  EXPECT_NE(message_of(1, rhs, o).find("one value per component (1), got 2"), std::string::npos);
  o.absolute_tolerances = {-1e-6};
  EXPECT_NE(message_of(1, rhs, o).find("absolute_tolerances must be >= 0"), std::string::npos);
  o = {};
  o.max_order = 6;
  EXPECT_NE(message_of(1, rhs, o).find("max_order must be in 1..5 (BDF), got 6"), std::string::npos);
  o = {};
  o.max_steps = 0;
  EXPECT_NE(message_of(1, rhs, o).find("max_steps must be > 0, got 0"), std::string::npos);
  o = {};
  o.max_step_s = -0.1;
  EXPECT_NE(message_of(1, rhs, o).find("max_step_s must be >= 0"), std::string::npos);
}

}  // namespace
