// Logs streamed with flat memory (issue 14, failure 9): the trace read block by block, the
// margins computed as the blocks come (the same figures as over the whole trace, whatever
// the blocks), the equilibrium check's median from a bounded histogram, the report of a
// long log thinned to a bounded size, and `pivotal margins` on a long log.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/motion.h"
#include "pivotal/analysis/balance.h"
#include "pivotal/estimation/identify.h"
#include "pivotal/models/error.h"
#include "pivotal/models/planner.h"
#include "pivotal/reports/margins_report.h"
#include "support.h"
#include "synthetic.h"

namespace pivotal {
namespace {

namespace fs = std::filesystem;

// The paper's sequence as a robot would log it: 0.3 N force noise, the CoP, a force plate.
models::Trace robot_like_log() { return testing::paper_log({.force_noise_N = 0.3, .floor_force = true, .zmp = true}); }

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
bool same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

// Every field of two samples, bit for bit (NaN equal to NaN).
void expect_same_sample(const analysis::MarginsSample& a, const analysis::MarginsSample& b) {
  EXPECT_EQ(a.row, b.row);
  EXPECT_TRUE(same(a.t_s, b.t_s));
  EXPECT_TRUE(same(a.p_s, b.p_s) && same(a.p_s_printed, b.p_s_printed) && same(a.p_dyn, b.p_dyn) &&
              same(a.com_xy, b.com_xy) && same(a.cop, b.cop))
      << "row " << a.row;
  EXPECT_TRUE(same(a.margin_m, b.margin_m) && same(a.widened_margin_m, b.widened_margin_m)) << "row " << a.row;
  EXPECT_EQ(a.nearest_edge, b.nearest_edge);
  EXPECT_EQ(a.support, b.support);
  EXPECT_EQ(a.contact, b.contact);
  for (std::size_t h = 0; h < 2; ++h)
    EXPECT_TRUE(same(a.grip_margin_N[h], b.grip_margin_N[h]) && same(a.grip_normal_N[h], b.grip_normal_N[h]) &&
                same(a.grip_force_N[h], b.grip_force_N[h]))
        << "row " << a.row;
  EXPECT_TRUE(same(a.floor_margin_N, b.floor_margin_N) && same(a.floor_normal_N, b.floor_normal_N) &&
              same(a.floor_force_N, b.floor_force_N) && same(a.f_floor_N, b.f_floor_N))
      << "row " << a.row;
  EXPECT_TRUE(same(a.moment_residual_Nm, b.moment_residual_Nm) && same(a.force_residual_N, b.force_residual_N) &&
              same(a.printed_eq3_residual_Nm, b.printed_eq3_residual_Nm) && same(a.tipping_margin_m, b.tipping_margin_m))
      << "row " << a.row;
}

TEST(TraceScan, TheBlocksAreTheWholeTraceInOrder) {
  testing::ScratchDir d;
  const auto path = d.path() / "log.csv";
  models::write_trace_file(path, robot_like_log());
  const models::Trace whole = models::read_trace_file(path);
  constexpr std::size_t kBlockRows = 7;  // not a divisor of the 2001 rows: a short last block
  models::Trace joined;
  std::size_t blocks = 0;
  const models::TraceScan scan = models::scan_trace_file(path, {}, [&](const models::Trace& b) {
    EXPECT_EQ(b.first_row, joined.rows());
    EXPECT_LE(b.rows(), kBlockRows);
    EXPECT_EQ(b.source, path.string());
    if (blocks++ == 0) {
      joined.names = b.names;
      joined.columns.assign(b.names.size(), {});
    }
    for (std::size_t c = 0; c < b.names.size(); ++c)
      joined.columns[c].insert(joined.columns[c].end(), b.columns[c].begin(), b.columns[c].end());
  }, kBlockRows);
  EXPECT_FALSE(scan.stopped);
  EXPECT_EQ(scan.rows, whole.rows());
  EXPECT_EQ(scan.names, whole.names);
  EXPECT_EQ(blocks, (whole.rows() + kBlockRows - 1) / kBlockRows);
  EXPECT_EQ(joined.columns, whole.columns);
}

TEST(TraceScan, AnErrorInALaterBlockNamesItsLineInTheFile) {
  testing::ScratchDir d;
  std::string text = "t,x\n";
  constexpr int kBadRow = 1000;  // line 1002
  for (int i = 0; i < 2000; ++i) text += std::to_string(i) + "," + (i == kBadRow ? "abc" : "1") + "\n";
  const auto path = d.write("bad.csv", text);
  std::size_t delivered = 0;
  try {
    models::scan_trace_file(path, {}, [&](const models::Trace& b) { delivered += b.rows(); }, 100);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), kBadRow + 2);
    EXPECT_EQ(e.column(), static_cast<int>(std::to_string(kBadRow).size()) + 2);
  }
  EXPECT_EQ(delivered, 1000u);  // the ten blocks before the bad row's
}

TEST(TraceScan, StopEndsTheReadingBetweenBlocksKeepingTheRowsRead) {
  testing::ScratchDir d;
  std::string text = "t,x\n";
  constexpr int kRows = 600'000;  // about 7 MB: more than one 4 MiB read
  for (int i = 0; i < kRows; ++i) text += std::to_string(i) + ",1\n";
  const auto path = d.write("long.csv", text);
  int asked = 0;
  models::TraceReadOptions opt;
  opt.stop = [&] { return ++asked > 1; };  // let the first 4 MiB through
  std::size_t delivered = 0;
  const models::TraceScan scan = models::scan_trace_file(path, opt, [&](const models::Trace& b) { delivered += b.rows(); });
  EXPECT_TRUE(scan.stopped);
  EXPECT_GT(scan.rows, 0u);
  EXPECT_LT(scan.rows, static_cast<std::size_t>(kRows));
  EXPECT_EQ(delivered, scan.rows);
  // Stopped before the header: nothing read, and no error.
  opt.stop = [] { return true; };
  const models::TraceScan none = models::scan_trace_file(path, opt, [&](const models::Trace&) { FAIL(); });
  EXPECT_TRUE(none.stopped);
  EXPECT_EQ(none.rows, 0u);
}

TEST(MarginsStream, BlocksOfAnySizeGiveTheMarginsOfTheWholeTrace) {
  const models::Scenario& sc = models::paper_scenario();
  const models::Trace tr = robot_like_log();
  const analysis::MarginsSummary whole = analysis::compute_margins(tr, sc);
  ASSERT_EQ(whole.series.size(), tr.rows());
  for (const std::size_t block_rows : {std::size_t{1}, std::size_t{7}, std::size_t{333}}) {
    std::vector<analysis::MarginsSample> samples;
    analysis::MarginsStream stream(sc, {}, tr.names, tr.source,
                                   [&](const analysis::MarginsSample& x, const double* raw) {
                                     // The raw row is the trace's row of the sample.
                                     EXPECT_EQ(raw[tr.find("t")], tr.column("t")[x.row]);
                                     samples.push_back(x);
                                   });
    for (std::size_t first = 0; first < tr.rows(); first += block_rows) {
      models::Trace b;
      b.names = tr.names;
      b.first_row = first;
      const std::size_t last = std::min(tr.rows(), first + block_rows);
      for (const auto& c : tr.columns) b.columns.emplace_back(c.begin() + static_cast<long>(first), c.begin() + static_cast<long>(last));
      stream.add(b);
    }
    const analysis::MarginsSummary m = stream.finish();
    ASSERT_EQ(samples.size(), tr.rows()) << block_rows;
    for (std::size_t i = 0; i < samples.size(); ++i) expect_same_sample(samples[i], whole.series.at(i));
    EXPECT_EQ(m.samples, whole.samples);
    EXPECT_EQ(m.margin.value, whole.margin.value);
    EXPECT_EQ(m.margin.index, whole.margin.index);
    EXPECT_EQ(m.median_force_residual_share, whole.median_force_residual_share);
    ASSERT_EQ(m.checks.size(), whole.checks.size());
    for (std::size_t k = 0; k < m.checks.size(); ++k) {
      EXPECT_TRUE(same(m.checks[k].value, whole.checks[k].value)) << m.checks[k].name;
      EXPECT_EQ(m.checks[k].passed, whole.checks[k].passed) << m.checks[k].name;
    }
    ASSERT_TRUE(m.worst);
    EXPECT_EQ(m.worst->row, whole.margin.index);
  }
}

// The stream's dynamic balancing point against a second computation: point_acceleration
// over the whole columns (its own window search) and dynamic_balancing_point.
TEST(MarginsStream, TheDynamicPointAgreesWithTheWholeColumnFits) {
  constexpr double kTol_m = 1e-12;  // the same arithmetic in the same order: only rounding may differ
  const models::Scenario& sc = models::paper_scenario();
  const models::Trace tr = robot_like_log();
  const analysis::MarginsSummary m = analysis::compute_margins(tr, sc);
  const double w = analysis::MarginsOptions{}.com_acceleration_half_window_s;
  const auto& t = tr.column("t");
  const auto c = [&](const char* n) -> const std::vector<double>& { return tr.column(n); };
  const auto a = analysis::point_acceleration(t, c("com_x"), c("com_y"), c("com_z"), w);
  const auto fr = analysis::point_acceleration(t, c("rh_fx"), c("rh_fy"), c("rh_fz"), w);
  const auto fl = analysis::point_acceleration(t, c("lh_fx"), c("lh_fy"), c("lh_fz"), w);
  std::size_t compared = 0;
  for (std::size_t i = 0; i < tr.rows(); ++i) {
    const bool expected = a.valid[i] && fr.valid[i] && fl.valid[i];
    if (!expected) {
      EXPECT_FALSE(m.series.p_dyn[i].allFinite()) << i;
      continue;
    }
    const std::array<analysis::HandForce, 2> hands = {
        analysis::HandForce{{c("rh_x")[i], c("rh_y")[i], c("rh_z")[i]}, fr.p[i]},
        analysis::HandForce{{c("lh_x")[i], c("lh_y")[i], c("lh_z")[i]}, fl.p[i]}};
    const auto dyn = analysis::dynamic_balancing_point({c("com_x")[i], c("com_y")[i], c("com_z")[i]}, a.a[i],
                                                       Eigen::Vector3d::Zero(), sc.robot.mass_kg, hands);
    ASSERT_TRUE(dyn.valid);
    EXPECT_NEAR((dyn.p_W - m.series.p_dyn[i]).norm(), 0.0, kTol_m) << i;
    ++compared;
  }
  EXPECT_GT(compared, tr.rows() - 20);  // all but the log's ends
}

TEST(ShareMedian, AgreesWithTheExactMedianToItsBinWidth) {
  constexpr double kBinShare = 1e-3;  // the histogram's 0.1 % bins
  std::mt19937 rng(9);
  std::lognormal_distribution<double> share(std::log(0.05), 1.5);
  for (const std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{10'000}, std::size_t{10'001}}) {
    analysis::ShareMedian h;
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i) {
      v.push_back(share(rng));
      h.add(v.back());
    }
    std::sort(v.begin(), v.end());
    const double exact = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    EXPECT_NEAR(h.median(), exact, kBinShare * exact) << n;
    EXPECT_EQ(h.count(), n);
  }
  // Equal values (every share 1: nothing but the weight acts), zeros, values beyond the bins.
  for (const double x : {1.0, 0.0, 5e3}) {
    analysis::ShareMedian h;
    for (int i = 0; i < 1000; ++i) h.add(x);
    EXPECT_EQ(h.median(), x);
  }
  EXPECT_TRUE(std::isnan(analysis::ShareMedian{}.median()));
}

TEST(MarginsThinning, KeepsAStrideOfRowsTheLeastMarginAndThePhasesStartsWhereverTheyFall) {
  constexpr std::size_t kMax = 1000, kRows = 100'003, kWorst = 77'777;  // the worst row on no stride
  constexpr std::size_t kPhase1 = 12'345, kPhase2 = 54'321;             // phases' first rows, on no stride
  reports::MarginsThinning thin({"t", "x", "phase"}, kMax);
  for (std::size_t i = 0; i < kRows; ++i) {
    analysis::MarginsSample x;
    x.row = i;
    x.t_s = 0.005 * static_cast<double>(i);
    x.margin_m = i == kWorst ? -0.5 : 0.1 + 0.01 * std::sin(0.001 * static_cast<double>(i));
    const double raw[3] = {x.t_s, static_cast<double>(i) * 2.0, i < kPhase1 ? 0.0 : i < kPhase2 ? 3.0 : 4.0};
    thin.add(x, raw);
  }
  analysis::MarginsSeries s;
  models::Trace tr;
  thin.finish(s, tr);
  EXPECT_LE(s.size(), 2 * kMax + 3);
  EXPECT_GE(s.size(), kMax);
  EXPECT_EQ(tr.rows(), s.size());
  EXPECT_TRUE(std::is_sorted(s.row.begin(), s.row.end()));
  EXPECT_EQ(std::adjacent_find(s.row.begin(), s.row.end()), s.row.end());  // each row once
  std::size_t off_stride = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(tr.columns[1][k], 2.0 * static_cast<double>(s.row[k]));
    EXPECT_EQ(tr.columns[0][k], s.t_s[k]);
    if (s.row[k] % thin.stride() != 0) ++off_stride;
  }
  EXPECT_EQ(off_stride, 3u);
  for (const std::size_t r : {kWorst, kPhase1, kPhase2}) EXPECT_NE(std::find(s.row.begin(), s.row.end(), r), s.row.end()) << r;
  EXPECT_EQ(*std::min_element(s.margin_m.begin(), s.margin_m.end()), -0.5);
  // The phases change in the thinned trace exactly where they changed in the log.
  const auto& ph = tr.columns[2];
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (ph[k] != ph[k - 1]) {
      EXPECT_TRUE(s.row[k] == kPhase1 || s.row[k] == kPhase2) << s.row[k];
    }
  }
}

// `pivotal margins` on logs of 20 and 100 copies of the paper's sequence (40 k and 200 k
// rows): margins.csv holds every sample, the figures are those of the whole log computed
// in memory, and the report stays the size of a short log's.
TEST(MarginsCli, ALongLogIsStreamedAndItsReportBounded) {
  // Both reports plot kMaxPlotSamples points; the replay is thinned to its own bound. The
  // rest of the page is the same: 10 % is the pages' difference in number lengths.
  constexpr double kReportSizeRatio = 1.1;
  testing::ScratchDir d;
  const models::Trace tile = robot_like_log();
  std::map<int, std::uintmax_t> report_bytes;
  for (const int copies : {20, 100}) {
    const auto log = d.path() / ("log" + std::to_string(copies) + ".csv");
    models::write_trace_file(log, testing::tiled(tile, copies));
    const auto out = d.path() / ("out" + std::to_string(copies));
    const auto r = testing::run_pivotal({"margins", log.string(), "--out", out.string()});
    // Exit 1: the synthetic log's CoP is its static balancing point while its CoM jumps at
    // the contact changes (margins_test, Margins.BalancedPaperTraceKeepsPsAtTheSoleMidpoint).
    ASSERT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("check failed: balance: dynamic balancing point agrees with the measured centre of pressure"),
              std::string::npos)
        << r.err;
    const auto s = nlohmann::json::parse(testing::read_file(out / "summary.json"));
    const std::size_t rows = tile.rows() * static_cast<std::size_t>(copies);
    EXPECT_EQ(s["samples"].get<std::size_t>(), rows);
    std::ifstream csv(out / "margins.csv");
    std::size_t lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, rows + 1);
    const analysis::MarginsSummary m = analysis::compute_margins(
        models::read_trace_file(log, {analysis::margins_required_columns()}), models::paper_scenario());
    EXPECT_EQ(s["min_margin_m"].get<double>(), m.margin.value);
    EXPECT_EQ(s["equilibrium"]["median_force_residual_share"].get<double>(), m.median_force_residual_share);
    report_bytes[copies] = fs::file_size(out / "report.html");
  }
  EXPECT_LT(static_cast<double>(report_bytes[100]), kReportSizeRatio * static_cast<double>(report_bytes[20]))
      << report_bytes[20] << " and " << report_bytes[100] << " bytes";
}

// The identification from a file, in segments with their windows' context, against the
// whole log in memory: the same samples, the same fit, bit for bit (the orientation noise,
// a median per segment averaged, excepted).
TEST(IdentifyStream, SegmentsOfAnySizeGiveTheWholeLogsIdentification) {
  const models::Scenario& sc = models::paper_scenario();
  testing::SyntheticOptions so;
  so.true_mass_kg = 3.4;
  so.force_noise_N = 0.3;
  so.spike_fraction = 0.02;
  so.seed = 5;
  testing::ScratchDir d;
  const auto path = d.path() / "log.csv";
  models::write_trace_file(path, testing::tiled(testing::synthetic_trace(sc, models::plan_pivot(sc), so), 4));
  estimation::IdentifyOptions opt;
  opt.dynamics = false;  // the generator's logs are quasi-static
  opt.contact_offset_sigma_m = 1e-6;
  models::TraceReadOptions read;
  read.required = estimation::identify_required_columns();
  const estimation::IdentifySummary whole = estimation::identify_object(models::read_trace_file(path, read), sc, opt);
  ASSERT_TRUE(whole.robust.mass.value);
  for (const std::size_t segment_rows : {std::size_t{500}, std::size_t{3001}, std::size_t{100'000}}) {
    const estimation::IdentifySummary r = estimation::identify_log_file(path, sc, opt, read, segment_rows);
    EXPECT_EQ(r.samples_total, whole.samples_total);
    EXPECT_EQ(r.samples_used, whole.samples_used) << segment_rows;
    EXPECT_EQ(r.excluded_spikes, whole.excluded_spikes);
    EXPECT_EQ(r.excluded_motion, whole.excluded_motion);
    EXPECT_EQ(r.excluded_transition, whole.excluded_transition);
    EXPECT_EQ(r.used, whole.used);
    ASSERT_TRUE(r.robust.mass.value) << r.robust.mass.reason;
    EXPECT_EQ(*r.robust.mass.value, *whole.robust.mass.value) << segment_rows;
    EXPECT_EQ(r.robust.mass.std, whole.robust.mass.std);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(r.robust.com.value[k], whole.robust.com.value[k]) << segment_rows << " " << k;
      EXPECT_EQ(r.robust.com.std[k], whole.robust.com.std[k]);
    }
    ASSERT_EQ(r.residual.size(), whole.residual.size());
    for (std::size_t i = 0; i < r.residual.size(); ++i) ASSERT_TRUE(same(r.residual[i], whole.residual[i])) << i;
    // A median per segment, averaged: near the whole log's median.
    constexpr double kNoiseShare = 0.2;
    EXPECT_NEAR(r.orientation_noise_rad, whole.orientation_noise_rad, kNoiseShare * whole.orientation_noise_rad + 1e-9);
  }
}

// A gap in the log longer than the segments' context, just before a segment's first core
// row, inside a contact run that goes on across it: the segment must still see the run
// start before the gap, as the whole log does (it kept only the rows after the gap, took
// the run for one shorter than the contact dwell and left its rows out).
TEST(IdentifyStream, AContactRunAcrossAGapBeforeASegmentIsTheWholeLogsRun) {
  constexpr double kGap_s = 0.6;  // more than the 0.55 s of context
  models::Scenario sc = models::paper_scenario();
  sc.control.period_s = 0.001;  // 1 kHz: the 7 context rows are 7 ms, less than the 50 ms dwell
  testing::SyntheticOptions so;
  so.force_noise_N = 0.3;
  so.seed = 8;
  models::Trace log = testing::synthetic_trace(sc, models::plan_pivot(sc), so);
  estimation::IdentifyOptions opt;
  opt.dynamics = false;
  opt.contact_offset_sigma_m = 1e-6;
  // A vertex run's end E with at least 100 rows of it before; the segment's core starts 30
  // rows before E (an even row), the gap 8 rows before that.
  const estimation::IdentifySummary plain = estimation::identify_object(log, sc, opt);
  std::size_t end = 0;
  for (std::size_t i = 100; i < plain.contact.size() && !end; ++i) {
    bool run = plain.contact[i] != plain.contact[i - 1] && plain.contact[i - 1] == static_cast<int>(analysis::ContactMode::Vertex);
    for (std::size_t j = i - 100; run && j < i; ++j) run = plain.contact[j] == plain.contact[i - 1];
    if (run) end = i;
  }
  ASSERT_GT(end, 0u);
  std::size_t core = end - 30;
  if (core % 2) --core;
  const int tc = log.find("t");
  for (std::size_t i = core - 8; i < log.rows(); ++i) log.columns[static_cast<std::size_t>(tc)][i] += kGap_s;
  testing::ScratchDir d;
  const auto path = d.path() / "gap.csv";
  models::write_trace_file(path, log);
  models::TraceReadOptions read;
  read.required = estimation::identify_required_columns();
  const estimation::IdentifySummary whole = estimation::identify_object(models::read_trace_file(path, read), sc, opt);
  ASSERT_TRUE(whole.used[core]) << "the case needs the core's first rows used in the whole log";
  const estimation::IdentifySummary r = estimation::identify_log_file(path, sc, opt, read, core);
  EXPECT_EQ(r.excluded_transition, whole.excluded_transition);
  EXPECT_EQ(r.used, whole.used);
  EXPECT_EQ(r.samples_used, whole.samples_used);
}

// A log longer than the 100,000 rows the fit holds is fitted on one row in k, its motion
// from every row; the estimate's sigma still covers its error.
TEST(IdentifyStream, ALongLogIsFittedOnAStrideAndItsSigmaCoversTheError) {
  constexpr double kTrueMass_kg = 3.4;
  constexpr double kCoverage = 3.0;  // sigmas
  const models::Scenario& sc = models::paper_scenario();
  testing::SyntheticOptions so;
  so.true_mass_kg = kTrueMass_kg;
  so.force_noise_N = 0.3;
  so.seed = 6;
  // Each copy of the sequence with its own noise (copies of one realisation would repeat
  // its error, which no sigma of the copies can show).
  constexpr int kCopies = 51;  // 102,051 rows: a stride of 2
  models::Trace log;
  for (int k = 0; k < kCopies; ++k) {
    so.seed = 6 + static_cast<std::uint64_t>(k);
    testing::append_later(log, testing::synthetic_trace(sc, models::plan_pivot(sc), so), 10.0);
  }
  testing::ScratchDir d;
  const auto path = d.path() / "long.csv";
  models::write_trace_file(path, log);
  estimation::IdentifyOptions opt;
  opt.dynamics = false;
  opt.contact_offset_sigma_m = 1e-6;
  models::TraceReadOptions read;
  read.required = estimation::identify_required_columns();
  const estimation::IdentifySummary r = estimation::identify_log_file(path, sc, opt, read);
  const std::size_t rows = log.rows();
  EXPECT_EQ(rows, 2001u * kCopies);
  EXPECT_EQ(r.samples_total, rows);
  EXPECT_EQ(r.fit_stride, 2u);
  EXPECT_EQ(r.t_s.size(), (rows + 1) / 2);
  // Outliers are counted over the fitted rows (over the log's rows they were read past the end).
  EXPECT_LE(r.outliers, r.samples_used);
  EXPECT_EQ(r.used.size(), r.t_s.size());
  ASSERT_TRUE(r.robust.mass.value) << r.robust.mass.reason;
  EXPECT_LT(std::abs(*r.robust.mass.value - kTrueMass_kg), kCoverage * r.robust.mass.std)
      << *r.robust.mass.value << " +- " << r.robust.mass.std;
}

}  // namespace
}  // namespace pivotal
