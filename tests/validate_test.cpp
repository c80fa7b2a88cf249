// `pivotal validate`'s comparisons (analysis/validate.h) against what the code under test
// did not produce: a synthetic log whose motion is the planner's (its final displacement is
// the plan's closed form), copies of it shifted or perturbed by known amounts, and a
// sinusoid shifted by a known, off-grid time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "pivotal/analysis/validate.h"
#include "pivotal/models/error.h"
#include "pivotal/models/planner.h"
#include "pivotal/models/reference.h"
#include "pivotal/models/scenario.h"
#include "degrade.h"
#include "synthetic.h"

namespace pivotal::analysis {
namespace {

// The synthetic log's sample interval (synthetic.h: the planner's 5 ms).
constexpr double kDt_s = 0.005;
// A shift by a whole number of samples is found to within a small part of a sample: the
// parabola through the correlation's peak is symmetric there up to the overlap's edges.
constexpr double kShiftTolerance_s = 0.1 * kDt_s;
// An off-grid shift of a smooth signal: the parabola's interpolation error, a few per cent
// of the grid step.
constexpr double kOffGridShiftTolerance_s = 0.1 * kDt_s;
// The plan's closed-form displacement against the synthetic log's: both are the same
// rigid motion, sampled alike; only rounding separates them.
constexpr double kClosedFormTolerance_m = 1e-9;

const models::Trace& log_with_cop() {
  static const models::Trace t = testing::paper_log({.zmp = true});
  return t;
}

models::Reference trace_reference() {
  models::Reference r;
  r.kind = models::Reference::Kind::Trace;
  r.source = "reference.csv";
  return r;
}

std::vector<std::string> failed_names(const ValidateSummary& v) {
  std::vector<std::string> f;
  for (const auto& c : v.checks)
    if (!c.passed) f.push_back(c.name);
  return f;
}

TEST(Validate, ATraceAgainstItselfPasses) {
  const models::Scenario sc = models::paper_scenario();
  const models::Trace t = log_with_cop();
  const ValidateSummary v = validate_against_trace(t, t, sc, trace_reference());
  EXPECT_TRUE(all_passed(v.checks)) << ::testing::PrintToString(failed_names(v));
  EXPECT_NEAR(v.shift_s, 0.0, kShiftTolerance_s);
  EXPECT_EQ(v.align_signal, "obj_com_dx");
  EXPECT_NEAR(v.correlation, 1.0, 1e-9);
  // The default set, where the log has the signals: the object, the CoM, p_s, the grips.
  std::vector<std::string> compared;
  for (const auto& s : v.signals) compared.push_back(s.tolerance.signal);
  for (const char* s : {"obj_com_dx", "obj_com_dy", "obj_yaw_deg", "com_x", "ps_x", "grip_right_N", "grip_left_N"})
    EXPECT_NE(std::find(compared.begin(), compared.end(), s), compared.end()) << s;
  // The shift found is 0 to rounding, and so is every error (1e-12 of a metre or newton).
  for (const auto& s : v.signals) EXPECT_LT(s.rmse, 1e-12) << s.tolerance.signal;
  EXPECT_TRUE(v.only_in_trace.empty());
  EXPECT_TRUE(v.only_in_reference.empty());
}

models::Trace shifted(const models::Trace& t, double by_s) {
  models::Trace s = t;
  for (double& x : s.columns[static_cast<std::size_t>(s.find("t"))]) x += by_s;
  return s;
}

TEST(Validate, ACopyShiftedInTimePassesAfterAlignmentAndReportsTheShift) {
  constexpr double kShift_s = 0.2;
  const models::Scenario sc = models::paper_scenario();
  const models::Trace t = log_with_cop();
  const ValidateSummary v = validate_against_trace(shifted(t, kShift_s), t, sc, trace_reference());
  EXPECT_TRUE(all_passed(v.checks)) << ::testing::PrintToString(failed_names(v));
  EXPECT_NEAR(v.shift_s, kShift_s, kShiftTolerance_s);
  EXPECT_GT(v.correlation, 0.999);
  // The control: the same copy without the alignment fails (the comparison can fail).
  models::Reference no_align = trace_reference();
  no_align.align = false;
  const ValidateSummary u = validate_against_trace(shifted(t, kShift_s), t, sc, no_align);
  EXPECT_FALSE(all_passed(u.checks));
  EXPECT_EQ(u.shift_s, 0.0);
}

TEST(Validate, ACopyWithOneSignalPerturbedFailsOnExactlyThatSignal) {
  // com_x moved by 1 cm over the middle third: beyond its 2 mm rms and 5 mm largest-error
  // tolerances, while the object's motion is untouched. com_x also enters p_s (eqs. 4-5),
  // so it would fail too: the comparison names the signals, p_s left out (and those the
  // synthetic log has no column for, e.g. the waist).
  const models::Scenario sc = models::paper_scenario();
  const models::Trace t = log_with_cop();
  models::Trace p = t;
  auto& x = p.columns[static_cast<std::size_t>(p.find("com_x"))];
  for (std::size_t i = x.size() / 3; i < 2 * x.size() / 3; ++i) x[i] += 0.01;
  models::Reference ref = trace_reference();
  const SignalSet has = trace_signals(t, sc);
  for (const auto& tol : default_signal_tolerances())
    if (tol.signal != "ps_x" && tol.signal != "ps_y" && has.find(tol.signal)) ref.signals.push_back(tol);
  const ValidateSummary v = validate_against_trace(p, t, sc, ref);
  const auto failed = failed_names(v);
  EXPECT_EQ(failed, (std::vector<std::string>{"com_x: rms error", "com_x: largest error"}));
  for (const auto& s : v.signals) EXPECT_EQ(s.passed, s.tolerance.signal != "com_x") << s.tolerance.signal;
  const auto it = std::find_if(v.signals.begin(), v.signals.end(), [](const auto& s) { return s.tolerance.signal == "com_x"; });
  ASSERT_NE(it, v.signals.end());
  EXPECT_NEAR(it->max_abs, 0.01, 1e-12);
  // rms of a 1 cm step over a third of the samples: 1 cm / sqrt(3).
  EXPECT_NEAR(it->rmse, 0.01 / std::sqrt(3.0), 1e-4);
}

TEST(Validate, SignalsInOnlyOneTraceAreListed) {
  const models::Scenario sc = models::paper_scenario();
  const models::Trace t = log_with_cop();
  models::Trace more = t;
  const std::vector<double> extra(t.rows(), 1.0);
  more.names.push_back("q_EXTRA");
  more.columns.push_back(extra);
  const ValidateSummary v = validate_against_trace(more, t, sc, trace_reference());
  EXPECT_EQ(v.only_in_trace, (std::vector<std::string>{"q_EXTRA"}));
  EXPECT_TRUE(v.only_in_reference.empty());
  const ValidateSummary w = validate_against_trace(t, more, sc, trace_reference());
  EXPECT_EQ(w.only_in_reference, (std::vector<std::string>{"q_EXTRA"}));
  // A signal asked for by name that one trace lacks fails (not compared is not passed).
  models::Reference ref = trace_reference();
  ref.signals = {{"q_EXTRA", 1e-3, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(), "rad", "test"}};
  const ValidateSummary x = validate_against_trace(t, more, sc, ref);
  EXPECT_EQ(failed_names(x), (std::vector<std::string>{"q_EXTRA: compared"}));
}

TEST(Validate, OffGridShiftOfASinusoid) {
  constexpr double kTrueShift_s = 0.1234;
  std::vector<double> ta, a, tb, b;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * kDt_s;
    tb.push_back(t), b.push_back(std::sin(2 * std::numbers::pi * 0.3 * t) + 0.3 * std::sin(2 * std::numbers::pi * 0.71 * t));
    ta.push_back(t);
    const double s = t - kTrueShift_s;  // trace(t) = reference(t - shift)
    a.push_back(std::sin(2 * std::numbers::pi * 0.3 * s) + 0.3 * std::sin(2 * std::numbers::pi * 0.71 * s));
  }
  double r = 0.0;
  EXPECT_NEAR(estimate_time_shift(ta, a, tb, b, 0.5, kDt_s, &r), kTrueShift_s, kOffGridShiftTolerance_s);
  EXPECT_GT(r, 0.999);
  EXPECT_NEAR(estimate_time_shift(tb, b, ta, a, 0.5, kDt_s, &r), -kTrueShift_s, kOffGridShiftTolerance_s);
}

const char* const kFigures = R"(version: 1
kind: figures
name: test
figures:
  - name: displacement as planned
    signal: obj_com_dx
    statistic: final
    expected: @DX@
    tolerance: 0.001
    unit: m
    why: the log follows the plan
  - name: displacement of another box
    signal: obj_com_dx
    statistic: final
    expected: 0.2
    tolerance: 0.001
    unit: m
    why: deliberately out of tolerance
  - name: heading comes back
    signal: obj_yaw_deg
    statistic: final
    window_s: [0, end]
    expected: 0
    tolerance: 0.01
    unit: deg
    why: the sequence turns -15 then +15 deg
  - name: x reduces first
    signal: obj_com_dx
    statistic: min
    window_s: [0, 1.0]
    at_most: 0
    unit: m
    why: Fig. 8
)";

std::string with_dx(double dx) {
  std::string s = kFigures;
  s.replace(s.find("@DX@"), 4, std::to_string(dx));
  return s;
}

TEST(Validate, AFigureOutOfToleranceFailsOnExactlyThatFigure) {
  const models::Scenario sc = models::paper_scenario();
  const models::Plan plan = models::plan_pivot(sc);
  const models::Reference ref = models::parse_reference(with_dx(plan.displacement_m.x()), "figures.yaml", ".");
  const ValidateSummary v = validate_against_figures(log_with_cop(), sc, ref);
  ASSERT_EQ(v.figures.size(), 4u);
  EXPECT_EQ(failed_names(v), (std::vector<std::string>{"displacement of another box"}));
  // The derived displacement is the plan's: a value at an instant is read as the median
  // over 0.2 s (one noisy sample is no value), at the log's start (the origin of "from
  // where it started") and at its end; the synthetic log moves at both, so it is the plan's
  // CoM x between the middles of those windows, within the motion over one sample at each
  // end (the median of an even count averages two).
  const auto window_median = [&](bool at_end, double* one_sample) {
    std::vector<double> w;
    for (std::size_t k = 0; k < plan.t_s.size(); ++k)
      if (at_end ? plan.t_s[k] >= plan.t_s.back() - 0.2 - 1e-12 : plan.t_s[k] <= plan.t_s.front() + 0.2 + 1e-12)
        w.push_back(plan.p_WOcm[k].x());
    std::sort(w.begin(), w.end());
    *one_sample = (w.back() - w.front()) / static_cast<double>(w.size() - 1);
    return w[w.size() / 2];
  };
  double step_end = 0, step_start = 0;
  const double expected_dx = window_median(true, &step_end) - window_median(false, &step_start);
  EXPECT_NEAR(v.figures[0].value, expected_dx, step_end + step_start + kClosedFormTolerance_m);
  EXPECT_LT(v.figures[3].value, 0.0);
}

// A log as a robot records it (tests/degrade.h: 100 Hz with timestamp jitter and lost rows,
// 1 mm / 0.5 deg motion-capture noise, 0.5 N wrist noise with a 1.5 N bias, force spikes
// up to 1e6 N on 2 % of the rows): the figures read it as the clean log within its noise,
// not its single samples (a spike made the least grip -3.9e5 N, one noisy first or last
// pose moved the displacement by 10 mm, before levels and running medians).
TEST(Validate, FiguresReadANoisySpikyLogAsTheCleanOne) {
  // The clean log's figures against the degraded one's: the displacement within the
  // noise of two 0.2 s medians of 5 mm samples (~1 mm each, x3), the least grip within
  // the 0.5 N noise and 1.5 N bias plus their spread over a running median (3 N).
  constexpr double kDisplacementNoise_m = 3e-3;
  constexpr double kGripNoise_N = 3.0;
  const models::Scenario sc = models::paper_scenario();
  const models::Reference ref = models::parse_reference(
      "version: 1\nkind: figures\nfigures:\n"
      "  - {name: dx, signal: obj_com_dx, statistic: final, at_most: 1, why: w}\n"
      "  - {name: grip, signal: grip_right_N, statistic: min, window_s: [0.5, 9.5], at_least: -1.0e9, why: w}\n",
      "f.yaml", ".");
  testing::DegradeOptions o;
  o.spikes.enabled = true;
  const ValidateSummary clean = validate_against_figures(log_with_cop(), sc, ref);
  const ValidateSummary noisy = validate_against_figures(testing::degrade_to_hardware_log(log_with_cop(), o), sc, ref);
  ASSERT_EQ(noisy.figures.size(), 2u);
  EXPECT_NEAR(noisy.figures[0].value, clean.figures[0].value, kDisplacementNoise_m);
  EXPECT_NEAR(noisy.figures[1].value, clean.figures[1].value, kGripNoise_N);
}

TEST(Validate, AFigureWhoseEventIsNotInTheLogIsNotEvaluatedAndFails) {
  const models::Scenario sc = models::paper_scenario();
  const models::Reference ref = models::parse_reference(
      "version: 1\nkind: figures\nfigures:\n  - {name: settled grip, signal: grip_right_N, statistic: mean, "
      "window_s: [sequence_start-0.5, sequence_start], expected: 25, tolerance: 2.5, unit: N, why: Fig. 9}\n",
      "f.yaml", ".");
  const ValidateSummary v = validate_against_figures(log_with_cop(), sc, ref);
  ASSERT_EQ(v.figures.size(), 1u);
  EXPECT_FALSE(v.figures[0].passed);
  EXPECT_TRUE(std::isnan(v.figures[0].value));
  EXPECT_NE(v.figures[0].why_not.find("no phase column"), std::string::npos) << v.figures[0].why_not;
}

TEST(Validate, BadReferenceFilesNameTheLineAndWhatWasExpected) {
  const auto message = [](const std::string& text) {
    try {
      models::parse_reference(text, "r.yaml", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("version: 1\nkind: figures\nfigures:\n  - {name: a, signal: x, statistic: median, expected: 1, "
                    "tolerance: 1, why: w}\n")
                .find("r.yaml:4"),
            std::string::npos);
  EXPECT_NE(message("version: 1\nkind: figures\nfigures:\n  - {name: a, signal: x, statistic: final, expected: 1, why: w}\n")
                .find("expected and tolerance go together"),
            std::string::npos);
  EXPECT_NE(message("version: 1\nkind: figures\nfigures:\n  - {name: a, signal: x, statistic: final, at_most: 1}\n")
                .find("why"),
            std::string::npos);
  EXPECT_NE(message("version: 1\nkind: movie\n").find("expected trace or figures"), std::string::npos);
  EXPECT_NE(message("version: 1\nkind: figures\nfigures:\n  - {id: a, name: a, signal: x, statistic: final, at_most: 1, why: w}\n"
                    "  - {id: a, name: b, signal: x, statistic: final, at_most: 1, why: w}\n")
                .find("r.yaml:5:5: 'figures[1].id': 'a' is the id of figures[0] already"),
            std::string::npos)
      << message("version: 1\nkind: figures\nfigures:\n  - {id: a, name: a, signal: x, statistic: final, at_most: 1, why: w}\n"
                 "  - {id: a, name: b, signal: x, statistic: final, at_most: 1, why: w}\n");
  EXPECT_NE(message("version: 1\nkind: figures\nfigures:\n  - {id: Fig-8, name: a, signal: x, statistic: final, at_most: 1, why: w}\n")
                .find("expected lower-case letters, digits and '_', found 'Fig-8'"),
            std::string::npos);
  EXPECT_NE(message("version: 1\nkind: figures\nfigures:\n  - {name: a, signal: x, statistic: final, window_s: [soon, end], "
                    "at_most: 1, why: w}\n")
                .find("expected a time in seconds or an event"),
            std::string::npos);
}

TEST(Validate, ThePaperFiguresFileLoads) {
  const models::Reference r = models::load_reference("paper-figures");
  EXPECT_EQ(r.kind, models::Reference::Kind::Figures);
  EXPECT_GE(r.figures.size(), 8u);
  for (const auto& f : r.figures) EXPECT_FALSE(f.why.empty()) << f.name;
  // The figures the reports quote, from this file alone; the waist's shift is backwards
  // (away from the box), as Fig. 10 shows it.
  EXPECT_EQ(models::paper_figure("displacement_x_simulated"), 0.073);
  EXPECT_EQ(models::paper_figure("displacement_x_hardware"), 0.06);
  EXPECT_EQ(models::paper_figure("waist_shift_x"), -0.015);
}

}  // namespace
}  // namespace pivotal::analysis
