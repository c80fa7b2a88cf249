// summary.json, margins.csv and report.html of `pivotal margins`.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/scenario.h"
#include "pivotal/reports/report.h"

namespace pivotal::reports {

nlohmann::json margins_summary(const models::Scenario& scenario, const analysis::MarginsSummary& m,
                               const nlohmann::json& inputs, double wall_s);

/// margins.csv: t ps_x ps_y margin_m support (SPEC.md), then the other series.
std::string margins_csv(const analysis::MarginsSummary& m);
/// The same file written as the samples are computed: its header line, then a row per
/// sample appended to `out`.
std::string margins_csv_header(bool has_zmp);
void append_margins_csv_row(std::string& out, const analysis::MarginsSample& s, bool has_pose, bool has_zmp);

/// What the report of a streamed trace keeps, in bounded memory: the samples whose row is
/// a multiple of a stride (doubled whenever more than 2 x max_samples are kept) with their
/// trace rows, the sample of the least margin wherever it falls, and the first row of each
/// phase of a `phase` column (up to max_samples of them: the report's phase bands start
/// where the log's phases do). A ten-hour log's page is the size of a minute's.
class MarginsThinning {
 public:
  MarginsThinning(std::vector<std::string> names, std::size_t max_samples = kMaxPlotSamples);
  void add(const analysis::MarginsSample& sample, const double* raw_row);
  /// The kept samples as a series, and their rows as a trace (the replay's), in row order.
  void finish(analysis::MarginsSeries& series, models::Trace& trace) const;
  std::size_t stride() const { return stride_; }

 private:
  struct Kept {
    analysis::MarginsSample sample;
    std::vector<double> raw;
  };
  std::vector<std::string> names_;
  std::size_t max_;
  std::size_t stride_ = 1;
  std::vector<Kept> kept_;
  std::optional<Kept> worst_;
  int phase_ = -1;  // the phase column, or -1
  double last_phase_ = 0.0;
  std::vector<Kept> phase_starts_;
};

/// `trace`, when given, adds the 3D replay and the phase bands (reports/web/DATA.md).
Page margins_page(const models::Scenario& scenario, const analysis::MarginsSummary& m, const nlohmann::json& summary,
                  const models::Trace* trace = nullptr);

}  // namespace pivotal::reports
