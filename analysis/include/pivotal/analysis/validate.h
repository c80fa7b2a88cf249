// `pivotal validate`: a trace against a reference trace (aligned in time, signal by
// signal) or against reference figures (models/reference.h). Every comparison is a
// Check; what could not be compared is listed with the reason, never skipped silently.
//
// Signals: every column of a trace, and the derived signals its columns allow:
//   obj_com_dx, obj_com_dy  the object's CoM on the floor from where it started (m; Fig. 8)
//   obj_yaw_deg             the object's heading from where it started (deg, unwrapped)
//   waist_dx                the waist's x from where it started (m; Fig. 10)
//   grip_right_N, grip_left_N, ps_x, ps_y, margin_m
//                           from the margins analysis (analysis/margins.h): each hand's
//                           normal force on its face, the static balancing point, its
//                           margin in the support polygon
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pivotal/models/check.h"
#include "pivotal/models/reference.h"
#include "pivotal/models/scenario.h"
#include "pivotal/models/trace.h"

namespace pivotal::analysis {

/// The signals of one trace: its columns (pointing into the trace, which must outlive
/// this) and the derived ones (held here).
struct SignalSet {
  std::vector<std::string> names;                           // columns in file order, then the derived ones computed
  std::map<std::string, const std::vector<double>*> values;  // per row of the trace
  std::map<std::string, std::vector<double>> derived;       // the derived signals' storage
  std::map<std::string, std::string> units;           // where known
  std::map<std::string, std::string> missing;         // a derived signal not computed, and why
  const std::vector<double>* find(const std::string& name) const;

  // Moved, never copied: a copy's derived pointers would point into the original.
  SignalSet() = default;
  SignalSet(SignalSet&&) = default;
  SignalSet& operator=(SignalSet&&) = default;
  SignalSet(const SignalSet&) = delete;
  SignalSet& operator=(const SignalSet&) = delete;
};

/// The derived signals' names (see above).
const std::vector<std::string>& derived_signal_names();

SignalSet trace_signals(const models::Trace& trace, const models::Scenario& scenario);

/// The default tolerances of a trace-against-trace comparison (a reference CSV without a
/// reference file), one per signal, with their reasons: millimetres, about 100 times what
/// two integrators differ by on the paper run. A tight regression or a hardware log gives
/// its own (models/reference.h, `kind: trace`).
const std::vector<models::SignalTolerance>& default_signal_tolerances();

/// The default alignment signals, first present used.
const std::vector<std::string>& default_alignment_signals();

// A shift is taken as found where the aligned signals correlate at least this well
// (Pearson): below it, the two traces do not show the same motion.
inline constexpr double kMinAlignmentCorrelation = 0.9;

/// The shift s (s) for which trace(t) best matches reference(t - s), within +-max_shift_s,
/// by the normalised cross-correlation of the two signals on a uniform grid at step dt_s,
/// refined by a parabola through the peak. `correlation` receives the peak's value.
double estimate_time_shift(const std::vector<double>& t_trace, const std::vector<double>& trace,
                           const std::vector<double>& t_reference, const std::vector<double>& reference,
                           double max_shift_s, double dt_s, double* correlation);

struct SignalComparison {
  models::SignalTolerance tolerance;
  std::size_t samples = 0;
  std::size_t skipped = 0;  // samples where either trace has no finite value, left out
  double rmse = 0.0, max_abs = 0.0, t_max_s = 0.0, final_abs = 0.0;  // trace - reference
  bool passed = false;
  // The compared samples: trace time, trace value, reference at (t - shift).
  std::vector<double> t_s, trace, reference;
};

struct FigureResult {
  models::ReferenceFigure figure;
  double value;             // NaN when it could not be evaluated (why_not says why)
  double t_from_s, t_to_s;  // the window, resolved in the trace's time (NaN if not)
  bool passed = false;
  std::string why_not;
};

struct ValidateSummary {
  models::Reference::Kind kind = models::Reference::Kind::Figures;
  std::string reference_source;
  // Trace against trace.
  std::string align_signal;  // empty: not aligned
  double shift_s = 0.0;
  double correlation = 0.0;
  std::string align_note;
  double overlap_from_s = 0.0, overlap_to_s = 0.0;  // in the trace's time
  std::vector<SignalComparison> signals;
  std::vector<std::string> only_in_trace, only_in_reference;  // signals in one of the two
  std::vector<std::string> not_compared;                      // in both, no tolerance for them
  std::map<std::string, std::string> not_computed;            // a compared signal missing, and why
  // Figures.
  std::vector<FigureResult> figures;
  std::vector<Check> checks;
};

ValidateSummary validate_against_trace(const models::Trace& trace, const models::Trace& reference,
                                       const models::Scenario& scenario, const models::Reference& spec);

ValidateSummary validate_against_figures(const models::Trace& trace, const models::Scenario& scenario,
                                         const models::Reference& spec);

}  // namespace pivotal::analysis
