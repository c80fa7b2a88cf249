// Margins over whole traces: closed forms on synthetic logs, the checks' verdicts and
// their first-failure times, the measured CoP, and bad input through `pivotal margins`.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>

#include <nlohmann/json.hpp>
#include <cmath>
#include <map>
#include <random>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/error.h"
#include "support.h"
#include "synthetic.h"

namespace pivotal::analysis {
namespace {

constexpr double kTol_m = 1e-9;

const Check& check(const MarginsSummary& m, const std::string& phrase) {
  for (const auto& c : m.checks)
    if (c.name.find(phrase) != std::string::npos) return c;
  throw std::logic_error("no check " + phrase);
}

// The check that judges a logged CoP against the dynamic balancing point.
constexpr const char* kDisagreementCheck = "balance: dynamic balancing point agrees with the measured centre of pressure";

TEST(Margins, BalancedPaperTraceKeepsPsAtTheSoleMidpoint) {
  // The generator's balance control puts p_s at the soles' midpoint; the hull of two
  // L x W soles with centres s apart is L x (s + W), so the margin there is
  // min(L/2, (s + W)/2) throughout (L/2 = 0.1086 m for the built-in robot).
  const models::Scenario& sc = models::paper_scenario();
  const double half_length = sc.robot.sole_m.x() / 2;
  const MarginsSummary m = compute_margins(testing::synthetic_trace(sc, models::plan_pivot(sc), {.zmp = true}), sc);
  EXPECT_EQ(m.samples, 2001u);
  EXPECT_EQ(m.samples_outside, 0u);
  EXPECT_NEAR(m.margin.value, std::min(half_length, (sc.robot.stance_width_m + sc.robot.sole_m.y()) / 2), kTol_m);
  for (std::size_t i = 0; i < m.samples; i += 100) EXPECT_NEAR(m.series.p_s[i].norm(), 0.0, kTol_m);
  EXPECT_LT(m.max_ps_minus_cop_m, kTol_m);
  // Every check holds but one: the generator's hand forces jump where the object's floor
  // contact changes (its least-norm split of the grip), and its CoM, put where they balance
  // statically, jumps with them, by accelerations no robot's CoM has; its CoP is the static
  // point. The disagreement check sees that the log's CoP does not follow its CoM's motion.
  for (const auto& c : m.checks)
    EXPECT_EQ(c.passed, c.name != kDisagreementCheck) << c.name << ": " << c.detail;
  EXPECT_GT(m.p99_pdyn_minus_cop_m, MarginsOptions{}.max_balancing_point_cop_disagreement_m);
  // The printed eqs. (4)-(5) put p_s elsewhere when the hands carry vertical load.
  EXPECT_GT(m.max_printed_ps_difference_m, 1e-3);
  // While the hands hold the box on its vertex, the widened hull includes that vertex.
  EXPECT_TRUE(m.widened_margin.valid());
}

// The dynamic balancing point takes every term at one bandwidth: its CoM acceleration comes
// from a +-50 ms quadratic, so the hand forces enter through the same fit. A 40 Hz ripple of
// +-5 N on both hands' vertical forces (a box chattering on its corners; the arms' inertia
// takes it up, and the CoP never shows it) moves the static point by ~4 mm rms; it must move
// the dynamic one by under a fifth of that (the 21-sample quadratic passes ~10 % at 40 Hz),
// while a slow change of the forces passes unchanged (the fit is exact on a quadratic).
TEST(Margins, TheDynamicPointIgnoresForceRippleFasterThanItsAccelerationWindow) {
  constexpr double kRipple_N = 5.0, kRipple_Hz = 40.0;
  constexpr double kPassedShare = 0.2;
  const models::Scenario& sc = models::paper_scenario();
  const models::Trace clean = testing::synthetic_trace(sc, models::plan_pivot(sc), {.zmp = true});
  models::Trace rippled = clean;
  const auto& t = clean.column("t");
  for (const char* c : {"rh_fz", "lh_fz"}) {
    auto& v = rippled.columns[static_cast<std::size_t>(rippled.find(c))];
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += kRipple_N * std::sin(2 * M_PI * kRipple_Hz * t[i]);
  }
  const MarginsSummary a = compute_margins(clean, sc), b = compute_margins(rippled, sc);
  double ss_static = 0, ss_dyn = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!a.series.p_dyn[i].allFinite() || !b.series.p_dyn[i].allFinite()) continue;
    ss_static += (b.series.p_s[i] - a.series.p_s[i]).squaredNorm();
    ss_dyn += (b.series.p_dyn[i] - a.series.p_dyn[i]).squaredNorm();
    ++k;
  }
  ASSERT_GT(k, t.size() / 2);
  const double rms_static = std::sqrt(ss_static / static_cast<double>(k)), rms_dyn = std::sqrt(ss_dyn / static_cast<double>(k));
  EXPECT_GT(rms_static, 0.002) << "the ripple reaches the static point";
  EXPECT_LT(rms_dyn, kPassedShare * rms_static) << rms_dyn << " vs " << rms_static;
}

TEST(Margins, CoMOverASoleEdgeWithNoHandForceHasMarginZero) {
  // Through the whole pipeline: zero hand forces, the CoM over the toe edge of the soles
  // (x = L/2); then over the outer edge of the left sole in single support.
  const models::Scenario& sc = models::paper_scenario();
  models::Trace tr = testing::synthetic_trace(sc, models::plan_pivot(sc), {});
  const auto set = [&](const char* name, double v) {
    for (auto& x : tr.columns[static_cast<std::size_t>(tr.find(name))]) x = v;
  };
  for (const char* f : {"rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz"}) set(f, 0.0);
  set("com_x", sc.robot.sole_m.x() / 2);
  set("com_y", 0.0);
  EXPECT_NEAR(compute_margins(tr, sc).margin.value, 0.0, kTol_m);
  set("rf_contact", 0.0);
  set("com_x", 0.0);
  set("com_y", sc.robot.stance_width_m / 2 + sc.robot.sole_m.y() / 2);
  const MarginsSummary m = compute_margins(tr, sc);
  EXPECT_NEAR(m.margin.value, 0.0, kTol_m);
  EXPECT_EQ(m.series.support[0], Support::Left);
}

TEST(Margins, HandForcesLostForAWhileWhileTheBoxLeansFailTheWindowCheck) {
  // Issue 27: the equilibrium's median passed a log whose hand forces are zero for 2 s while
  // the box leans on its vertex (the median sample still balances). The window check fails
  // that stretch and names it; the whole log, with its forces, passes both.
  const models::Scenario& sc = models::paper_scenario();
  const models::Trace full = testing::synthetic_trace(sc, models::plan_pivot(sc), {});
  const auto window_check = [](const MarginsSummary& m) {
    for (const Check& c : m.checks)
      if (c.name == "object equilibrium: no window the logged forces cannot hold") return std::optional<Check>(c);
    return std::optional<Check>();
  };
  const MarginsSummary ok = compute_margins(full, sc);
  ASSERT_TRUE(window_check(ok));
  EXPECT_TRUE(window_check(ok)->passed) << window_check(ok)->detail;
  // The first 2 s of the box leaning over 2 deg (the check's least tilt).
  models::Trace cut = full;
  const auto& t = full.column("t");
  const auto tilt = [&](std::size_t i) {
    const double qx = full.column("obj_qx")[i], qy = full.column("obj_qy")[i];
    return std::acos(std::clamp(1.0 - 2.0 * (qx * qx + qy * qy), -1.0, 1.0));
  };
  double t0 = NAN;
  for (std::size_t i = 0; i < full.rows() && std::isnan(t0); ++i)
    if (tilt(i) > 2.0 * M_PI / 180.0) t0 = t[i];
  ASSERT_FALSE(std::isnan(t0));
  for (const char* f : {"rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy", "lh_fz"}) {
    auto& col = cut.columns[static_cast<std::size_t>(cut.find(f))];
    for (std::size_t i = 0; i < cut.rows(); ++i)
      if (t[i] >= t0 && t[i] < t0 + 2.0) col[i] = 0.0;
  }
  const MarginsSummary m = compute_margins(cut, sc);
  const auto w = window_check(m);
  ASSERT_TRUE(w);
  EXPECT_FALSE(w->passed) << w->detail;
  EXPECT_EQ(w->value, 1.0);
  EXPECT_GE(m.worst_window_t0_s, t0 - 1e-9);
  EXPECT_LE(m.worst_window_t1_s, t0 + 2.0 + 1e-9);
}

TEST(Margins, PsOutsideTheSolesFailsAndNamesTheFirstTime) {
  const models::Scenario& sc = models::paper_scenario();
  models::Trace tr = testing::synthetic_trace(sc, models::plan_pivot(sc), {});
  // Move the CoM 3 cm past the toes (x = L/2) from t = 2 s on.
  auto& cx = tr.columns[static_cast<std::size_t>(tr.find("com_x"))];
  const auto& t = tr.column("t");
  for (std::size_t i = 0; i < tr.rows(); ++i)
    if (t[i] >= 2.0) cx[i] += sc.robot.sole_m.x() / 2 + 0.03;
  const MarginsSummary m = compute_margins(tr, sc);
  const Check& c = check(m, "balance");
  EXPECT_FALSE(c.passed);
  ASSERT_TRUE(m.margin.first_negative_t_s.has_value());
  EXPECT_NEAR(*m.margin.first_negative_t_s, 2.0, 1e-9);
  EXPECT_NE(c.detail.find("first below zero at t = 2 s"), std::string::npos) << c.detail;
  EXPECT_NEAR(m.margin.value, -0.03, 1e-3);
}

TEST(Margins, NoSoleInContactIsAFailedCheckNotACrash) {
  const models::Scenario& sc = models::paper_scenario();
  models::Trace tr = testing::synthetic_trace(sc, models::plan_pivot(sc), {});
  tr.source = "log.csv";
  for (const char* c : {"lf_contact", "rf_contact"}) tr.columns[static_cast<std::size_t>(tr.find(c))][700] = 0.0;
  const MarginsSummary m = compute_margins(tr, sc);
  EXPECT_EQ(m.samples_without_support, 1u);
  const Check& c = check(m, "support: a sole");
  EXPECT_FALSE(c.passed);
  EXPECT_NE(c.detail.find("line 702"), std::string::npos) << c.detail;  // row 700 is line 702
}

TEST(Margins, GripTooWeakToHoldTheLoadSlips) {
  // With a 2 N grip and mu = 1 the hands cannot carry the tangential load of the pivot:
  // to hold the box they would have to pull on their faces (f_n down to -1.5 N with
  // 2.3 N along them). Below the 5 N at which a grip is judged at the cone, such a force
  // is still outside it by far more than the tolerance: a slip, not noise.
  const models::Scenario& sc = models::paper_scenario();
  const MarginsSummary m = compute_margins(testing::synthetic_trace(sc, models::plan_pivot(sc), {.grip_N = 2.0}), sc);
  const Check& c = check(m, "grip friction: right");
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.unit, "s");
  ASSERT_FALSE(m.grip_right_cone.intervals.empty());
  EXPECT_EQ(m.grip_right_cone.outside_samples, m.grip_right_cone.at_cone_samples);
  EXPECT_EQ(c.detail.rfind("outside the friction cone for ", 0), 0u) << c.detail;
  // With the paper's 25 N it holds.
  const MarginsSummary ok = compute_margins(testing::synthetic_trace(sc, models::plan_pivot(sc), {}), sc);
  EXPECT_TRUE(check(ok, "grip friction: right").passed) << check(ok, "grip friction: right").detail;
  EXPECT_EQ(check(ok, "grip friction: right").value, 0.0);
  EXPECT_EQ(check(ok, "grip friction: right").detail.rfind("inside the friction cone (sticking)", 0), 0u);
}

TEST(Margins, WristNoiseOnAHoldingGripIsNoSlip) {
  // The synthetic pivot with 0.5 N of Gaussian noise on every force component (hands and
  // a force plate), four seeds: the grip holds and the floor sticks, as without noise.
  const models::Scenario& sc = models::paper_scenario();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const MarginsSummary m = compute_margins(
        testing::synthetic_trace(sc, models::plan_pivot(sc), {.force_noise_N = 0.5, .floor_force = true, .seed = seed}), sc);
    for (const auto& c : m.checks) EXPECT_TRUE(c.passed) << "seed " << seed << ": " << c.name << ": " << c.detail;
  }
}

// ---- friction_verdict on series with a known answer ----

// A contact sampled at 200 Hz for 1 s with f_n = 10 N and mu = 1, sticking 5 N inside
// its cone, then changed by the test.
struct Contact {
  std::vector<double> t, margin, normal, force;
  Contact() {
    for (int i = 0; i <= 200; ++i) {
      t.push_back(0.005 * static_cast<double>(i));
      margin.push_back(5.0);
      normal.push_back(10.0);
      force.push_back(std::hypot(10.0, 5.0));
    }
  }
  void set(std::size_t from, std::size_t to, double m, double fn, double f) {
    for (std::size_t i = from; i <= to; ++i) margin[i] = m, normal[i] = fn, force[i] = f;
  }
  FrictionVerdict verdict(double min_normal_N = 5.0) const { return friction_verdict(t, margin, normal, force, 1.0, min_normal_N, {}); }
};

// Interval ends are sample times: exact up to the rounding of 0.005 i.
constexpr double kTime_s = 1e-12;

TEST(FrictionVerdict, ASlideAtTheConeIsOneIntervalWithItsDuration) {
  Contact c;
  c.set(100, 129, -8.9e-16, 10.0, std::hypot(10.0, 10.0));  // the simulator's sliding contact, 30 samples
  const FrictionVerdict v = c.verdict();
  ASSERT_EQ(v.intervals.size(), 1u);
  EXPECT_EQ(v.intervals[0].first, 100u);
  EXPECT_EQ(v.intervals[0].last, 129u);
  EXPECT_NEAR(v.intervals[0].t_first_s, 0.5, kTime_s);
  EXPECT_NEAR(v.at_cone_s, 0.145, kTime_s);
  EXPECT_EQ(v.at_cone_samples, 30u);
  EXPECT_EQ(v.outside_samples, 0u);
  EXPECT_EQ(v.judged_samples, 201u);
}

TEST(FrictionVerdict, ANoiseCrossingShorterThanTheMinimumDurationIsNoSlip) {
  Contact c;
  c.set(50, 53, -0.002, 10.0, 10.0);  // 4 samples, 15 ms < 20 ms
  c.set(150, 150, -0.6, 10.0, 10.0);  // one sample
  const FrictionVerdict v = c.verdict();
  EXPECT_TRUE(v.intervals.empty());
  EXPECT_EQ(v.at_cone_s, 0.0);
  EXPECT_EQ(v.judged_margin.value, -0.6);  // the least margin is still reported
  c.set(50, 54, -0.002, 10.0, 10.0);        // 5 samples: 20 ms counts
  EXPECT_EQ(c.verdict().intervals.size(), 1u);
}

TEST(FrictionVerdict, TheToleranceIsAbsoluteOrAShareOfTheCone) {
  const FrictionOptions o;
  Contact c;
  c.set(20, 60, 0.9 * o.at_cone_tolerance_N, 10.0, 14.0);  // within 1 N of the cone at 10 N: at it
  c.set(100, 140, 1.1 * o.at_cone_tolerance_N, 10.0, 14.0);  // 1.1 N inside at 10 N: sticking
  c.set(160, 200, 1.5, 100.0, 140.0);                        // 1.5 N inside at 100 N: within 2 % of mu f_n
  const FrictionVerdict v = c.verdict();
  ASSERT_EQ(v.intervals.size(), 2u);
  EXPECT_EQ(v.intervals[0].first, 20u);
  EXPECT_EQ(v.intervals[0].last, 60u);
  EXPECT_EQ(v.intervals[1].first, 160u);
  EXPECT_EQ(v.intervals[1].last, 200u);
}

TEST(FrictionVerdict, TooLittleNormalForceIsNotJudgedButAForceOutsideTheConeIs) {
  Contact c;
  // Hands approaching the box: no force yet, the margin at rounding (-2.8e-16 N), or
  // 0.002 N of noise: not judged.
  c.set(0, 200, -2.8e-16, 0.002, 0.003);
  FrictionVerdict v = c.verdict();
  EXPECT_EQ(v.judged_samples, 0u);
  EXPECT_TRUE(v.intervals.empty());
  // A hand pulling on its face with 2.3 N along it (|f| = 2.8 N): outside the cone at
  // any normal force.
  c.set(40, 80, -3.85, -1.5, 2.8);
  v = c.verdict();
  ASSERT_EQ(v.intervals.size(), 1u);
  EXPECT_EQ(v.outside_samples, 41u);
  EXPECT_EQ(v.at_cone_samples, 41u);
  // The same below the measurable force (|f| < 2 N): noise in direction, not judged.
  c.set(40, 80, -1.9, -0.5, 1.5);
  EXPECT_TRUE(c.verdict().intervals.empty());
}

TEST(FrictionVerdict, NoMarginBreaksARun) {
  Contact c;
  c.set(10, 30, 0.0, 10.0, 14.0);
  c.set(20, 20, std::nan(""), 10.0, 14.0);  // the contact lost for a sample (e.g. airborne)
  const FrictionVerdict v = c.verdict();
  ASSERT_EQ(v.intervals.size(), 2u);
  EXPECT_EQ(v.intervals[0].last, 19u);
  EXPECT_EQ(v.intervals[1].first, 21u);
  EXPECT_EQ(v.margin_samples, 200u);
}

TEST(FrictionVerdict, OptionsSayWhatIsWrong) {
  EXPECT_EQ(FrictionOptions{}.validate(), "");
  FrictionOptions o;
  o.min_grip_normal_N = 0.0;
  EXPECT_NE(o.validate().find("min_grip_normal_N must be positive"), std::string::npos);
  o = {};
  o.at_cone_share = 1.0;
  EXPECT_NE(o.validate().find("at_cone_share must be in [0, 1)"), std::string::npos);
  MarginsOptions m;
  m.friction.min_duration_s = -1.0;
  EXPECT_NE(m.validate().find("min_duration_s"), std::string::npos);
}

TEST(Margins, WithoutPoseTheGripNormalIsTheHandsLine) {
  // Drop the pose: the grip margins use the line between the hands, which for hands at
  // mid-depth on opposite faces is the face normal: the same numbers.
  const models::Scenario& sc = models::paper_scenario();
  const models::Trace full = testing::synthetic_trace(sc, models::plan_pivot(sc), {});
  models::Trace no_pose;
  for (std::size_t c = 0; c < full.names.size(); ++c)
    if (full.names[c].rfind("obj_", 0) != 0) {
      no_pose.add_column(full.names[c]);
      no_pose.columns.back() = full.columns[c];
    }
  const MarginsSummary a = compute_margins(full, sc), b = compute_margins(no_pose, sc);
  EXPECT_FALSE(b.has_pose);
  for (std::size_t i = 0; i < a.samples; i += 37) {
    EXPECT_NEAR(a.series.grip_margin_N[0][i], b.series.grip_margin_N[0][i], 1e-9);
    EXPECT_NEAR(a.series.floor_margin_N[i], b.series.floor_margin_N[i], 1e-9);
  }
}

TEST(Margins, ContactFlagMustBeZeroOrOne) {
  const models::Scenario& sc = models::paper_scenario();
  models::Trace tr = testing::synthetic_trace(sc, models::plan_pivot(sc), {});
  tr.source = "log.csv";
  tr.columns[static_cast<std::size_t>(tr.find("rf_contact"))][10] = 0.5;
  try {
    compute_margins(tr, sc);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 12);
    EXPECT_NE(std::string(e.what()).find("'rf_contact': expected 0 or 1"), std::string::npos) << e.what();
  }
}

// ---- through the command line ----
struct CliCase {
  const char* label;
  std::string content;
  int exit_code;
  int line;  // 0: not checked
  const char* says;
};
void PrintTo(const CliCase& c, std::ostream* os) { *os << c.label; }

std::string trace_text(const testing::SyntheticOptions& o = {}) {
  const models::Scenario& sc = models::paper_scenario();
  return models::format_trace(testing::synthetic_trace(sc, models::plan_pivot(sc), o));
}

TEST(MarginsCli, WritesSummaryCsvAndReport) {
  testing::ScratchDir d;
  const auto log = d.write("log.csv", trace_text({.zmp = true}));
  const auto r = testing::run_pivotal({"margins", log.string(), "--out", (d.path() / "o").string()});
  // Exit 1 on the one check the synthetic log cannot pass (its CoP is the static point while
  // its CoM jumps: Margins.BalancedPaperTraceKeepsPsAtTheSoleMidpoint).
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto s = nlohmann::json::parse(testing::read_file(d.path() / "o" / "summary.json"));
  for (const auto& c : s["checks"]) EXPECT_EQ(c["passed"].get<bool>(), c["name"] != kDisagreementCheck) << c["name"];
  for (const char* k : {"command", "version", "scenario", "inputs", "checks", "passed", "wall_s", "min_margin_m",
                        "t_min_margin_s", "samples", "samples_outside"})
    EXPECT_TRUE(s.contains(k)) << k;
  const auto& sc = models::paper_scenario();
  EXPECT_NEAR(s["min_margin_m"].get<double>(), sc.robot.sole_m.x() / 2, 1e-9);
  EXPECT_EQ(s["samples"], 2001);
  EXPECT_EQ(s["samples_outside"], 0);
  EXPECT_TRUE(s["friction"]["grip_right"].contains("min_margin_N"));
  const std::string csv = testing::read_file(d.path() / "o" / "margins.csv");
  EXPECT_EQ(csv.rfind("t,ps_x,ps_y,margin_m,support,", 0), 0u);
  EXPECT_NE(csv.find(",double,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(d.path() / "o" / "report.html"));
}

// CSV text as lines of fields, and back (no quoting: traces have none).
using Csv = std::vector<std::vector<std::string>>;
Csv split_csv(const std::string& text) {
  Csv rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream r(line);
    for (std::string f; std::getline(r, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}
std::string join_csv(const Csv& rows) {
  std::string out;
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) out += (i ? "," : "") + r[i];
    out += "\n";
  }
  return out;
}
std::size_t column_of(const Csv& rows, const std::string& column) {
  return static_cast<std::size_t>(std::find(rows[0].begin(), rows[0].end(), column) - rows[0].begin());
}

std::string with_row_changed(const std::string& text, int line, const std::string& column, const std::string& value) {
  // Replaces one field of one line of a CSV text (line 1 is the header).
  Csv rows = split_csv(text);
  rows[static_cast<std::size_t>(line - 1)][column_of(rows, column)] = value;
  return join_csv(rows);
}

std::string without_column(const std::string& text, const std::string& column) {
  Csv rows = split_csv(text);
  const std::size_t k = column_of(rows, column);
  for (auto& r : rows) r.erase(r.begin() + static_cast<long>(k));
  return join_csv(rows);
}

class MarginsBadInput : public ::testing::TestWithParam<CliCase> {};

TEST_P(MarginsBadInput, ExitCodeAndOneLine) {
  const CliCase& c = GetParam();
  testing::ScratchDir d;
  const auto log = d.write("log.csv", c.content);
  const auto r = testing::run_pivotal({"margins", log.string(), "--out", (d.path() / "o").string()});
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  if (c.exit_code == 2) {
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("pivotal: error: " + log.string() + ":" + std::to_string(c.line) + ":", 0), 0u) << r.err;
    EXPECT_EQ(testing::failed_set_problem(d.path() / "o", 2, r.err), "");
  } else {
    EXPECT_TRUE(std::filesystem::exists(d.path() / "o" / "summary.json"));
  }
  EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Spec, MarginsBadInput,
    ::testing::Values(
        CliCase{"missing_column", without_column(trace_text(), "lf_yaw"), 2, 1, "missing required column 'lf_yaw'"},
        CliCase{"nan", with_row_changed(trace_text(), 40, "rh_fz", "nan"), 2, 40, "expected a finite number"},
        CliCase{"non_unit_quaternion", with_row_changed(trace_text(), 41, "obj_qw", "0.5"), 2, 41,
                "expected a unit quaternion"},
        CliCase{"incomplete_pose", without_column(trace_text(), "obj_qz"), 2, 1, "object pose columns are incomplete"},
        CliCase{"contact_flag", with_row_changed(trace_text(), 9, "lf_contact", "2"), 2, 9, "expected 0 or 1"},
        // Issue 14, failure 3: feet at 1e308 m gave an infinite margin that passed.
        CliCase{"feet_far_away", with_row_changed(trace_text(), 12, "lf_x", "1e308"), 2, 12,
                "column 'lf_x': expected a position within 10000 m of the origin"},
        CliCase{"no_support", with_row_changed(with_row_changed(trace_text(), 500, "lf_contact", "0"), 500, "rf_contact", "0"),
                1, 0, "check failed: support: a sole in contact at every sample: 1 samples (limit <= 0 samples; samples at which neither sole is in contact; first at t = 2.49 s"}),
    [](const ::testing::TestParamInfo<CliCase>& i) { return std::string(i.param.label); });


// ---- the simulated paper trace (issue: margins must judge physics, not rounding) ----

nlohmann::json summary_at(const std::filesystem::path& dir) {
  return nlohmann::json::parse(testing::read_file(dir / "summary.json"));
}

const nlohmann::json& check_named(const nlohmann::json& summary, const std::string& name) {
  for (const auto& c : summary["checks"])
    if (c["name"] == name) return c;
  throw std::logic_error("no check " + name);
}

std::map<std::string, bool> verdicts(const nlohmann::json& summary) {
  std::map<std::string, bool> v;
  for (const auto& c : summary["checks"]) v[c["name"].get<std::string>()] = c["passed"].get<bool>();
  return v;
}

// One test, so that the paper is simulated once (~10 s): the clean trace, the same trace
// with wrist-sensor noise, and the simulate command's own verdict on it.
TEST(MarginsPaperTrace, EveryContactStaysInsideItsConeAndNoiseMovesItsMarginByNoise) {
  // Noise on the forces of a real robot's wrist sensors, per component (the figure).
  constexpr double kWristNoise_N = 0.5;
  testing::ScratchDir d;
  const auto& paper = testing::paper_simulation();
  const auto& sim = paper.dir;
  const auto trace = sim / "trace.csv";
  const auto& r = paper.result;
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // The clean trace: the hands grip (their force stays inside the cone once they press);
  // in step 4 the floor contact comes closest to its cone, at t = 9.16 s, when the floor
  // normal force falls as it takes the few newtons by which the position-controlled left
  // hand pushes less than the impedance-controlled right one. Before the lift guard
  // (pivot_task.h) lowered the hands there, it reached the cone for 0.125 s (9.115-9.24 s,
  // 0.61 N, balance off).
  const auto clean = testing::run_pivotal({"margins", trace.string(), "--out", (d.path() / "clean").string()});
  EXPECT_EQ(clean.exit_code, 0) << clean.err;
  const nlohmann::json s = summary_at(d.path() / "clean");
  const std::map<std::string, bool> expected = {
      {"balance: static balancing point inside the support polygon", true},
      {kDisagreementCheck, true},
      {"hand force ripple: right hand", true},
      {"hand force ripple: left hand", true},
      {"support: a sole in contact at every sample", true},
      {"grip friction: right hand", true},
      {"grip friction: left hand", true},
      {"floor friction at the object's contact", true},
      {"object equilibrium: the logged forces hold the object", true},
      {"object equilibrium: no window the logged forces cannot hold", true}};
  EXPECT_EQ(verdicts(s), expected);
  const auto& floor = s["friction"]["floor"];
  EXPECT_EQ(floor["intervals"].size(), 0u) << floor.dump();
  EXPECT_EQ(floor["at_cone_s"].get<double>(), 0.0);
  const auto& fc = check_named(s, "floor friction at the object's contact");
  EXPECT_EQ(fc["unit"], "s");
  EXPECT_EQ(fc["value"], floor["at_cone_s"]);
  // The least margins stay in the summary: the floor's 9.87 N at t = 9.045 s (outside the
  // 1 N at which a contact counts as at its cone), and the right grip's least once it
  // presses, 3.46 N. Pinned to 0.06 N, the run's own integration error in a grip (0.055 N
  // between accuracies 1e-4 and 1e-5): a change of the integration within it moves these
  // figures as much (measured: 2026-12-15, 4.80 N; 2026-12-19, the neck and finger speeds'
  // tolerances set by their time scales, 4.788 N and the floor's 1.140 N; 2026-12-20, the IK
  // on the Eigen tree, the floor's 1.127 N; CVODE on the Eigen equations, 4.828 N;
  // 2026-12-22, the IK's hands near-hard and its half step, sim/src/ik.h: the floor's
  // 1.13 N at 9.09 s became 4.89 N, the grip's 4.81 N 2.87 N, the hands now where the plan
  // puts them rather than where the IK's compromise with the CoM left them; later that day,
  // the hands closing without dragging their faces, control/pivot_task.h: 5.48 N and 3.46 N;
  // the hands carrying their static share, pivot_task.h: the floor's 9.78 N at 9.045 s;
  // the balance's feed-forward from the plan's statics, pivot_task.h: 9.87 N).
  constexpr double kMarginPin_N = 0.06;
  constexpr double kTimePin_s = 0.010;  // two control periods
  EXPECT_NEAR(floor["min_margin_N"].get<double>(), 9.87, kMarginPin_N);
  EXPECT_NEAR(floor["t_min_s"].get<double>(), 9.045, kTimePin_s);
  EXPECT_NEAR(s["friction"]["grip_right"]["min_judged_margin_N"].get<double>(), 3.46, kMarginPin_N);
  for (const char* k : {"min_margin_m", "t_min_margin_s", "samples", "samples_outside"}) EXPECT_TRUE(s.contains(k)) << k;

  // `simulate` judged its trace with the same checks (analysis::simulate_figures takes
  // compute_margins' checks): every one of them, the same verdicts, values, details.
  const nlohmann::json sim_s = summary_at(sim);
  ASSERT_FALSE(s["checks"].empty());
  for (const auto& c : s["checks"]) {
    const std::string name = c["name"];
    const auto& a = check_named(s, name);
    const auto& b = check_named(sim_s, std::string("margins: ") + name);
    EXPECT_EQ(a["passed"], b["passed"]) << name;
    EXPECT_EQ(a["value"], b["value"]) << name;
    EXPECT_EQ(a["detail"], b["detail"]) << name;
  }

  // The same trace with 0.5 N of Gaussian noise on every force component of the hands and
  // of the floor.
  models::Trace noisy = models::read_trace_file(trace);
  std::mt19937_64 rng(2006);
  std::normal_distribution<double> noise(0.0, kWristNoise_N);
  std::size_t noisy_columns = 0;
  for (std::size_t c = 0; c < noisy.names.size(); ++c) {
    const std::string& n = noisy.names[c];
    if (n.rfind("rh_f", 0) != 0 && n.rfind("lh_f", 0) != 0 && n.rfind("fo_f", 0) != 0) continue;
    ++noisy_columns;
    for (double& v : noisy.columns[c]) v += noise(rng);
  }
  ASSERT_EQ(noisy_columns, 9u);
  const auto noisy_path = d.path() / "noisy.csv";
  models::write_trace_file(noisy_path, noisy);
  const auto nr = testing::run_pivotal({"margins", noisy_path.string(), "--out", (d.path() / "noisy").string()});
  // Measured with this seed: every check passes (the floor's, below, is within the noise).
  EXPECT_EQ(nr.exit_code, 0) << nr.err;
  const nlohmann::json ns = summary_at(d.path() / "noisy");
  // The contacts the clean trace keeps well inside their cones stay there; the floor
  // contact, 4.89 N from its cone at the closest, is within the noise of it: its verdict may
  // flip, but its least margin moves by no more than
  // the noise does (3 sigma of the 0.5 N on each of its three components: 2.6 N).
  auto noisy_verdicts = verdicts(ns);
  auto clean_verdicts = expected;
  noisy_verdicts.erase("floor friction at the object's contact");
  clean_verdicts.erase("floor friction at the object's contact");
  EXPECT_EQ(noisy_verdicts, clean_verdicts);
  constexpr double kNoiseShift_N = 3.0 * kWristNoise_N * 1.7320508075688772;
  EXPECT_NEAR(ns["friction"]["floor"]["min_margin_N"].get<double>(), floor["min_margin_N"].get<double>(), kNoiseShift_N);
}

// Issue 14, failure 6: a log whose forces cannot hold the object fails the equilibrium
// check, whether the floor's reaction is logged (eq. 2) or not (eq. 3 about the contact,
// as on a robot with no force plate), and the forces that do hold it pass it.
TEST(MarginsEquilibrium, ForcesThatCannotHoldTheObjectFailIt) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Trace ref = models::read_trace_file(testing::source_path("tests/data/paper_reference_trace.csv"));
  const double share = MarginsOptions{}.max_median_equilibrium_share;
  const auto zeroed = [](models::Trace t, bool floor_too) {
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      const std::string& n = t.names[c];
      if (n.rfind("rh_f", 0) == 0 || n.rfind("lh_f", 0) == 0 || (floor_too && n.rfind("fo_f", 0) == 0))
        std::fill(t.columns[c].begin(), t.columns[c].end(), 0.0);
    }
    return t;
  };
  const auto without_floor = [](const models::Trace& t) {
    models::Trace out;
    out.source = t.source;
    for (std::size_t c = 0; c < t.names.size(); ++c)
      if (t.names[c].rfind("fo_", 0) != 0) {
        out.names.push_back(t.names[c]);
        out.columns.push_back(t.columns[c]);
      }
    return out;
  };
  const std::string name = "object equilibrium: the logged forces hold the object";

  // The simulated trace balances: the residuals are the object's M a in the transients.
  // Measured: eq. 2 0.38 %, eq. 3 12.3 % at the median (the limit is 50 %).
  const MarginsSummary held = compute_margins(ref, sc);
  EXPECT_TRUE(check(held, name).passed) << check(held, name).detail;
  EXPECT_LT(held.median_force_residual_share, 0.02);
  EXPECT_LT(held.median_moment_residual_share, 0.2);
  const MarginsSummary held_no_floor = compute_margins(without_floor(ref), sc);
  EXPECT_TRUE(check(held_no_floor, name).passed) << check(held_no_floor, name).detail;
  EXPECT_TRUE(std::isnan(held_no_floor.median_force_residual_share));

  // Every force zero, the floor's too: eq. 2 misses by the whole weight at every sample.
  const MarginsSummary none = compute_margins(zeroed(ref, true), sc);
  const Check& c = check(none, name);
  EXPECT_FALSE(c.passed);
  EXPECT_NEAR(none.median_force_residual_share, 1.0, 1e-12);  // |M g| / (M g)
  EXPECT_GT(c.value, share);
  // Through the command line: exit 1 and the check named on stderr, the set written.
  {
    testing::ScratchDir d;
    const auto log = d.path() / "zero.csv";
    models::write_trace_file(log, zeroed(ref, true));
    const auto r = testing::run_pivotal({"margins", log.string(), "--out", (d.path() / "o").string()});
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("check failed: object equilibrium: the logged forces hold the object: 1 "), std::string::npos)
        << r.err;
    EXPECT_FALSE(summary_at(d.path() / "o")["passed"].get<bool>());
  }
  // The other checks still pass: only the equilibrium's (its median and its window) see
  // that nothing holds the box.
  for (const Check& k : none.checks) {
    if (k.name != name && k.name != "object equilibrium: no window the logged forces cannot hold") {
      EXPECT_TRUE(k.passed) << k.name;
    }
  }

  // The hands' forces zero and no floor force logged (a robot's log): the weight's moment
  // about the pivot vertex is unbalanced wherever the box stands on it, by the whole of it
  // (a share of 1 wherever its lever is above the least, 1 cm).
  const MarginsSummary hands_none = compute_margins(without_floor(zeroed(ref, false)), sc);
  EXPECT_FALSE(check(hands_none, name).passed) << check(hands_none, name).detail;
  EXPECT_NEAR(hands_none.median_moment_residual_share, 1.0, 1e-12);

  // Neither residual defined (no pose, no floor force): no check, and the summary says why.
  models::Trace bare;
  for (std::size_t c2 = 0; c2 < ref.names.size(); ++c2) {
    const std::string& n = ref.names[c2];
    if (n.rfind("fo_", 0) == 0 || n.rfind("obj_", 0) == 0) continue;
    bare.names.push_back(n);
    bare.columns.push_back(ref.columns[c2]);
  }
  const MarginsSummary b = compute_margins(bare, sc);
  for (const Check& k : b.checks) EXPECT_NE(k.name, name);
  EXPECT_NE(b.equilibrium_not_judged.find("no object pose"), std::string::npos) << b.equilibrium_not_judged;
}

}  // namespace
}  // namespace pivotal::analysis
