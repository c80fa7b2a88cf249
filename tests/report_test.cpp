// The HTML report is self-contained (no external resource), carries the run's data as
// JSON that parses back to what was embedded, and survives hostile strings.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/support.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/margins_report.h"
#include "pivotal/reports/report.h"
#include "pivotal/reports/run_report.h"

namespace pivotal::reports {
namespace {

std::string embedded_json(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"pivotal-data\">";
  const auto a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  return html.substr(a + open.size(), b - a - open.size());
}

TEST(Report, DataRoundTripsEvenWithHostileStrings) {
  Page page;
  page.title = "t <b>&";
  page.view = "plan";
  page.data = {{"evil", "</script><script>alert(1)</script><!-- x"}, {"n", 1.5}, {"list", {1, 2, 3}}};
  const std::string html = render_html(page);
  const auto j = nlohmann::json::parse(embedded_json(html));
  EXPECT_EQ(j["data"], page.data);
  EXPECT_EQ(j["view"], "plan");
  EXPECT_NE(html.find("<title>t &lt;b&gt;&amp;</title>"), std::string::npos);
}

TEST(Report, SelfContained) {
  const std::string html = render_html({"x", "plan", nlohmann::json::object()});
  // No resource is fetched: no src= or href= attribute anywhere, no @import, no url(http...).
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<(script|img|link|iframe)[^>]*\s(src|href)\s*=)", std::regex::icase)));
  EXPECT_EQ(html.find("@import"), std::string::npos);
  // The libraries are inlined: uPlot's and three.js's own code, and their licence banners.
  EXPECT_NE(html.find("uPlot"), std::string::npos);
  EXPECT_NE(html.find("Three.js Authors"), std::string::npos);
  // The template's four script elements (data, uPlot, three.js, ours) each close once:
  // no inlined text ended one early.
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto p = html.find(what); p != std::string::npos; p = html.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<script"), 4u);
  EXPECT_EQ(count("</script"), 4u);
  EXPECT_EQ(html.find("@PIVOTAL_"), std::string::npos);  // every placeholder filled
}

TEST(Report, ChecksJsonHasTheSpecKeys) {
  const auto j = checks_json({make_check("c", 1.0, Check::Relation::AtMost, 2.0, "m")});
  ASSERT_EQ(j.size(), 1u);
  for (const char* k : {"name", "value", "limit", "passed"}) EXPECT_TRUE(j[0].contains(k)) << k;
  EXPECT_TRUE(j[0]["passed"].get<bool>());
  // JSON has no NaN: a non-finite value is written as null, never as invalid JSON.
  const auto n = checks_json({make_check("nan", std::nan(""), Check::Relation::AtMost, 1.0, "m")});
  EXPECT_TRUE(n[0]["value"].is_null());
  EXPECT_FALSE(n[0]["passed"].get<bool>());
}

}  // namespace
}  // namespace pivotal::reports

namespace pivotal::reports {
namespace {

TEST(Report, PlotRowsThinKeepTheLastAndWhatIsAskedFor) {
  // 10 000 samples into at most 1000: every 10th, plus the last, plus 4321 and 9995.
  const auto rows = plot_rows(10000, 1000, {4321, 9995, 123456});
  EXPECT_EQ(rows.front(), 0u);
  EXPECT_EQ(rows.back(), 9999u);
  EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
  EXPECT_EQ(std::adjacent_find(rows.begin(), rows.end()), rows.end());  // no duplicates
  EXPECT_NE(std::find(rows.begin(), rows.end(), 4321u), rows.end());
  EXPECT_NE(std::find(rows.begin(), rows.end(), 9995u), rows.end());
  EXPECT_EQ(rows.size(), 1000u + 3u);  // 0, 10, ..., 9990; then 9999, 4321, 9995 (123456 is beyond n)
  EXPECT_EQ(plot_rows(5, 1000).size(), 5u);
  EXPECT_TRUE(plot_rows(0, 10).empty());
}

}  // namespace
}  // namespace pivotal::reports

namespace pivotal::reports {
namespace {

// `pivotal run`'s verdict from its stages (SPEC.md: "passed" only when every stage ran and
// every check held; the exit code agrees). Before, a stage that did not run, or that
// failed numerically, left "passed": true.
TEST(RunVerdict, AStageThatDidNotRunOrFailedFailsTheRun) {
  const std::vector<Check> held = {make_check("a", 1.0, Check::Relation::AtMost, 2.0, "m")};
  const std::vector<Check> failed = {make_check("a", 1.0, Check::Relation::AtMost, 2.0, "m"),
                                     make_check("b", 3.0, Check::Relation::AtMost, 2.0, "m"),
                                     make_check("c", 3.0, Check::Relation::AtMost, 2.0, "m")};
  const Stage plan = stage_that_ran("plan", {"plan.csv"}, held);
  EXPECT_TRUE(plan.ran && plan.passed);
  const std::vector<Stage> one = {plan}, none;
  EXPECT_TRUE(run_verdict(one).passed);
  EXPECT_FALSE(run_verdict(none).passed);  // nothing ran: nothing passed

  const Stage sim = stage_that_ran("simulate", {"trace.csv"}, failed);
  EXPECT_FALSE(sim.passed);
  EXPECT_EQ(sim.why, "check failed: b; c");

  const Stage not_run = stage_not_run("identify", "too few samples");
  const std::vector<Stage> with_one_not_run = {plan, not_run};
  RunVerdict v = run_verdict(with_one_not_run);
  EXPECT_FALSE(v.passed);
  EXPECT_FALSE(v.numerical_failure);
  ASSERT_EQ(v.failed.size(), 1u);
  EXPECT_EQ(v.failed[0]->name, "identify");

  // The identification's solver gives up: the stage ran, failed, and the run is a
  // numerical failure (exit 3) whatever else held.
  Stage numerical = stage_not_run("identify", "numerical failure: Ceres did not converge");
  numerical.ran = true;
  numerical.numerical_failure = true;
  const std::vector<Stage> with_numerical = {plan, sim, numerical};
  v = run_verdict(with_numerical);
  EXPECT_FALSE(v.passed);
  EXPECT_TRUE(v.numerical_failure);
  ASSERT_EQ(v.failed.size(), 2u);
  EXPECT_EQ(v.failed[0]->name, "simulate");  // in the order the stages ran

  nlohmann::json j = stages_json({plan, sim, not_run});
  EXPECT_EQ(j["plan"], (nlohmann::json{{"ran", true}, {"passed", true}, {"files", {"plan.csv"}}}));
  EXPECT_EQ(j["simulate"]["why"], "check failed: b; c");
  EXPECT_EQ(j["identify"],
            (nlohmann::json{{"ran", false}, {"passed", false}, {"files", nlohmann::json::array()}, {"why", "too few samples"}}));
  j = stages_json({numerical});
  EXPECT_TRUE(j["identify"]["ran"].get<bool>());
  EXPECT_FALSE(j["identify"]["passed"].get<bool>());
  EXPECT_TRUE(j["identify"]["numerical_failure"].get<bool>());
}

// The replay draws the soles and the support polygon as the analysis computes them: one
// entry from the first frame, a new one where a sole lifts, one where it lands again 0.1 m
// ahead; each entry the analysis' hull of the soles in contact (support.h), which the page
// draws without a geometry of its own.
TEST(Replay, TheSolesAndTheSupportPolygonAreTheAnalysisOnesWhereTheyChange) {
  const auto& sc = models::paper_scenario();
  models::Trace log;
  log.source = "step.csv";
  for (const char* c : {"t", "rh_x", "rh_y", "rh_z", "lh_x", "lh_y", "lh_z", "rh_fx", "rh_fy", "rh_fz", "lh_fx", "lh_fy",
                        "lh_fz", "com_x", "com_y", "com_z", "lf_x", "lf_y", "lf_yaw", "lf_contact", "rf_x", "rf_y",
                        "rf_yaw", "rf_contact"})
    log.add_column(c);
  const double w = sc.robot.stance_width_m / 2;
  constexpr int kRows = 100, kLift = 40, kLand = 60;  // 100 Hz: the left sole lifts at 0.4 s, lands at 0.6 s
  for (int k = 0; k < kRows; ++k) {
    const double lf_x = k >= kLand ? 0.1 : 0.0, lf_c = k >= kLift && k < kLand ? 0.0 : 1.0;
    log.append_row(std::array<double, 24>{0.01 * k, 0.4, -0.2, 0.6, 0.4, 0.2, 0.6, 0, 0, 0, 0, 0, 0, 0.0, -w, 0.8, lf_x, w,
                                          0.0, lf_c, 0.0, -w, 0.0, 1.0});
  }
  const analysis::MarginsSummary m = analysis::compute_margins(log, sc);
  const nlohmann::json summary = margins_summary(sc, m, {{"trace", log.source}}, 0.0);
  const Page page = margins_page(sc, m, summary, &log);
  const nlohmann::json& R = page.data["replay"];
  const nlohmann::json& S = R["support"];
  ASSERT_TRUE(S.is_object()) << R.dump().substr(0, 500);
  ASSERT_EQ(S["frame"].size(), 3u) << S["frame"].dump();
  const auto& t = R["t"];
  const std::size_t lift = S["frame"][1].get<std::size_t>(), land = S["frame"][2].get<std::size_t>();
  EXPECT_EQ(S["frame"][0].get<std::size_t>(), 0u);
  EXPECT_GE(t[lift].get<double>(), 0.01 * kLift - 1e-9);
  EXPECT_GT(t[lift].get<double>(), t[lift - 1].get<double>());
  EXPECT_LT(t[lift - 1].get<double>(), 0.01 * kLift);
  EXPECT_GE(t[land].get<double>(), 0.01 * kLand - 1e-9);
  EXPECT_LT(t[land - 1].get<double>(), 0.01 * kLand);
  // Each entry: the analysis' soles and hull at that frame's row.
  const auto polygon = [&](double lf_x, bool left_down) {
    const std::array<analysis::SolePlacement, 2> soles{analysis::SolePlacement{{lf_x, w}, 0.0, left_down},
                                                       analysis::SolePlacement{{0.0, -w}, 0.0, true}};
    nlohmann::json a = nlohmann::json::array();
    for (const Eigen::Vector2d& q : analysis::support_polygon(soles, sc.robot.sole_m).vertices) a.push_back({q.x(), q.y()});
    return a;
  };
  EXPECT_EQ(S["polygon"][0], polygon(0.0, true));
  EXPECT_EQ(S["polygon"][1], polygon(0.0, false));
  EXPECT_EQ(S["polygon"][1].size(), 4u);  // the right sole alone
  EXPECT_EQ(S["polygon"][2], polygon(0.1, true));
  EXPECT_EQ(S["polygon"][2].size(), 6u);  // the staggered soles' hull
  EXPECT_EQ(S["soles"][2][0][1][0].get<double>(), 0.1 + sc.robot.sole_m.x() / 2);  // the left sole's front right corner
}

}  // namespace
}  // namespace pivotal::reports
