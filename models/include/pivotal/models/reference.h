// What a trace is validated against (`pivotal validate --reference`, `pivotal run`): a
// reference trace with per-signal tolerances, or reference figures (named quantities of
// a run, each with its tolerance and the reason for it). A description: immutable after
// loading, no verdicts (analysis/validate.h computes them).
//
// REF is one of
//   - a trace CSV: compared signal by signal with the default tolerances;
//   - a YAML file, `version: 1`, `kind: trace` (a trace CSV, the alignment and per-signal
//     tolerances) or `kind: figures` (a list of figures);
//   - `paper-figures`: the paper's figures, models/references/paper_figures.yaml, built in.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pivotal::models {

/// The tolerances of one signal of a trace-against-trace comparison. NaN: not judged.
struct SignalTolerance {
  std::string signal;
  double rmse = std::numeric_limits<double>::quiet_NaN();
  double max_abs = std::numeric_limits<double>::quiet_NaN();
  double final_abs = std::numeric_limits<double>::quiet_NaN();
  std::string unit;
  std::string why;  // the reason for these numbers
  int line = 0;     // where it was given (0: a default)
};

/// A time in a trace: an event of the trace plus an offset, or an absolute time (event
/// empty). Events: start, end (the trace's first and last sample), sequence_start,
/// sequence_end (the pivot sequence's first sample and the hold's first, from the trace's
/// `phase` column).
struct TraceTime {
  std::string event;
  double offset_s = 0.0;
  std::string text() const;
};

enum class FigureStatistic {
  Final,          // the signal's value at the window's end
  Mean,           // its mean over the window (sample mean)
  Min,
  Max,
  Change,         // end minus start of the window
  ExtremeChange,  // the signed largest excursion from its value at the window's start
  PhaseDuration,  // how long the trace's phase column holds `phase` (the signal is ignored)
  Band,           // a time series (t from the window's start, value): the largest |trace - it|
};
std::string_view to_string(FigureStatistic s);

struct ReferenceFigure {
  std::string id;  // optional: a name for code and tables to quote it by (paper_figure), [a-z0-9_]
  std::string name;
  std::string signal;  // a trace column or a derived signal (analysis::validate_signal_names)
  FigureStatistic statistic = FigureStatistic::Final;
  TraceTime from{"start", 0.0}, to{"end", 0.0};
  std::string phase;                                 // PhaseDuration
  std::vector<std::pair<double, double>> band;       // Band: (t from the window's start, value)
  // Passed when |value - expected| <= tolerance (Band: the largest deviation <= tolerance),
  // and value <= at_most, value >= at_least where given. At least one is given.
  std::optional<double> expected, tolerance, at_most, at_least;
  std::string unit;
  std::string why;     // the reason for the tolerance
  std::string source;  // where the expected value comes from (the paper's figure, a run)
  int line = 0;
};

struct Reference {
  enum class Kind { Trace, Figures };
  Kind kind = Kind::Figures;
  std::string source;  // the file (or "paper-figures"), for messages
  std::string name;
  // Kind::Trace
  std::filesystem::path trace_path;
  std::string align_signal;  // empty: the first of the default alignment signals the traces have
  double max_shift_s = 1.0;  // the alignment searches shifts within +-this
  bool align = true;
  std::vector<SignalTolerance> signals;  // empty: the default set (analysis/validate.h)
  // Kind::Figures
  std::vector<ReferenceFigure> figures;
};

/// The built-in paper figures' YAML text (models/references/paper_figures.yaml).
std::string_view paper_figures_yaml();

/// Parses a reference YAML; relative trace paths are taken from `base_dir`. InputError
/// with file, line and key on anything wrong.
Reference parse_reference(std::string_view yaml_text, const std::string& source, const std::string& base_dir);

/// `paper-figures`, a .csv trace (default tolerances) or a YAML reference file.
Reference load_reference(const std::string& arg);

/// The built-in paper figures (models/references/paper_figures.yaml), parsed once: the one
/// home of the paper's figures, which `run` validates against and the reports quote.
const Reference& paper_figures();
/// The paper's figure of that id (its expected value); asserts that the file has it.
double paper_figure(std::string_view id);

}  // namespace pivotal::models
