#include "pivotal/analysis/validate.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "pivotal/analysis/margins.h"
#include "pivotal/models/error.h"
#include "pivotal/models/phase.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The alignment grid's step: the trace's median sample interval, but never finer than
// this (a 1 kHz log aligned at 1 ms is already well below what the signals resolve).
constexpr double kMinAlignmentStep_s = 1e-3;
// A signal whose standard deviation over the trace is below this (in its unit) is flat:
// it cannot locate a shift.
constexpr double kFlatSignalStd = 1e-9;
// A window's resolved times are matched to rows to within this (clock rounding).
constexpr double kTimeEpsilon_s = 1e-9;

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// Linear interpolation of (ts, v) at t, which must lie within [ts.front(), ts.back()].
double interpolate(const std::vector<double>& ts, const std::vector<double>& v, double t) {
  auto it = std::lower_bound(ts.begin(), ts.end(), t);
  if (it == ts.begin()) return v.front();
  if (it == ts.end()) return v.back();
  const std::size_t j = static_cast<std::size_t>(it - ts.begin());
  const double t0 = ts[j - 1], t1 = ts[j];
  const double a = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  return v[j - 1] + a * (v[j] - v[j - 1]);
}

double median_step(const std::vector<double>& t) {
  if (t.size() < 2) return kMinAlignmentStep_s;
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) d[i - 1] = t[i] - t[i - 1];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return std::max(kMinAlignmentStep_s, d[d.size() / 2]);
}

double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}


// A figure reads a log as a person reads its plot: a value at an instant is the median of
// the samples over kLevelWindow_s (one motion-capture sample carries its noise: 0.5 deg on a
// 1.2 m box is 5 mm at its CoM), and the extremes are taken on a running median over
// kMedianSamples samples (a wrist sensor's spike is one sample; a running median of 5 keeps
// every ramp of a clean trace as it is). Non-finite samples are left out.
constexpr double kLevelWindow_s = 0.2;
constexpr std::size_t kMedianSamples = 5;

double median_of(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// v less its level at the trace's start (the median over its first kLevelWindow_s).
std::vector<double> from_start(const std::vector<double>& t, const std::vector<double>& v) {
  std::vector<double> w;
  for (std::size_t i = 0; i < v.size() && t[i] <= t.front() + kLevelWindow_s; ++i) w.push_back(v[i]);
  const double v0 = median_of(std::move(w));
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] - v0;
  return out;
}

// The trace's events (models::TraceTime), or why one cannot be located.
struct Events {
  double start_s = kNaN, end_s = kNaN, sequence_start_s = kNaN, sequence_end_s = kNaN;
  std::string why_no_sequence;
  double at(const models::TraceTime& tt, std::string* why) const {
    if (tt.event.empty()) return tt.offset_s;
    double base = kNaN;
    if (tt.event == "start") base = start_s;
    else if (tt.event == "end") base = end_s;
    else if (tt.event == "sequence_start") base = sequence_start_s;
    else if (tt.event == "sequence_end") base = sequence_end_s;
    if (std::isnan(base) && why) *why = "event " + tt.event + " not in the trace: " + why_no_sequence;
    return base + tt.offset_s;
  }
};

Events trace_events(const models::Trace& tr) {
  Events e;
  const auto& t = tr.column("t");
  e.start_s = t.front();
  e.end_s = t.back();
  if (!tr.has(models::kPhaseColumn)) {
    e.why_no_sequence = "the trace has no phase column (a simulator's); give the window in seconds";
    return e;
  }
  const auto& ph = tr.column(models::kPhaseColumn);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (ph[i] == models::kPhaseSequenceCode) {
      e.sequence_start_s = t[i];
      break;
    }
  if (std::isnan(e.sequence_start_s)) {
    e.why_no_sequence = "the phase column never reaches the sequence";
    return e;
  }
  e.sequence_end_s = t.back();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > e.sequence_start_s && ph[i] == models::kPhaseHoldCode) {
      e.sequence_end_s = t[i];
      break;
    }
  return e;
}

Check named_check(const std::string& name, double value, Check::Relation rel, double limit, const std::string& unit,
                  std::string detail, double t_s, const std::string& signal) {
  Check c = make_check(name, value, rel, limit, unit, std::move(detail));
  c.t_s = t_s;
  c.signal = signal;
  return c;
}

}  // namespace

const std::vector<double>* SignalSet::find(const std::string& name) const {
  const auto it = values.find(name);
  return it == values.end() ? nullptr : it->second;
}

const std::vector<std::string>& derived_signal_names() {
  static const std::vector<std::string> names = {"obj_com_dx", "obj_com_dy", "obj_yaw_deg", "waist_dx", "grip_right_N",
                                                 "grip_left_N", "ps_x",       "ps_y",        "margin_m"};
  return names;
}

SignalSet trace_signals(const models::Trace& tr, const models::Scenario& sc) {
  SignalSet s;
  for (std::size_t c = 0; c < tr.names.size(); ++c) {
    s.names.push_back(tr.names[c]);
    s.values[tr.names[c]] = &tr.columns[c];
  }
  const auto add = [&](const std::string& name, std::vector<double> v, const char* unit) {
    s.names.push_back(name);
    s.values[name] = &(s.derived[name] = std::move(v));
    s.units[name] = unit;
  };
  const std::size_t n = tr.rows();
  const std::vector<double>& ts = tr.column("t");
  bool pose = true;
  for (const auto& c : models::kObjectPoseColumns) pose = pose && tr.has(c);
  if (pose && n > 0) {
    const models::ObjectPoseColumns P(tr);
    std::vector<double> cx(n), cy(n), yaw(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d c = P.p_WO(i) + P.R_WO(i) * sc.object.p_OOcm_O;
      cx[i] = c.x(), cy[i] = c.y();
      const Eigen::Matrix3d R = P.R_WO(i);
      yaw[i] = std::atan2(R(1, 0), R(0, 0));
    }
    // Unwrapped, in degrees, from the start.
    for (std::size_t i = 1; i < n; ++i) {
      double d = yaw[i] - yaw[i - 1];
      d -= 2 * std::numbers::pi * std::round(d / (2 * std::numbers::pi));
      yaw[i] = yaw[i - 1] + d;
    }
    for (double& y : yaw) y *= 180.0 / std::numbers::pi;
    add("obj_com_dx", from_start(ts, cx), "m");
    add("obj_com_dy", from_start(ts, cy), "m");
    add("obj_yaw_deg", from_start(ts, yaw), "deg");
  } else {
    for (const char* d : {"obj_com_dx", "obj_com_dy", "obj_yaw_deg"}) s.missing[d] = "the trace has no object pose (obj_*)";
  }
  if (tr.has(models::trace_schema::column("waist_x")) && n > 0)
    add("waist_dx", from_start(tr.column(models::kTimeColumn), tr.column(models::trace_schema::column("waist_x"))), "m");
  else s.missing["waist_dx"] = "the trace has no waist_x (a simulator's column)";
  bool margins = n > 0;
  std::string lacking;
  for (const auto& c : margins_required_columns())
    if (!tr.has(c)) margins = false, lacking = c;
  if (margins) {
    const MarginsSummary m = compute_margins(tr, sc);
    add("grip_right_N", m.series.grip_normal_N[0], "N");
    add("grip_left_N", m.series.grip_normal_N[1], "N");
    std::vector<double> px(n), py(n);
    for (std::size_t i = 0; i < n; ++i) px[i] = m.series.p_s[i].x(), py[i] = m.series.p_s[i].y();
    add("ps_x", px, "m");
    add("ps_y", py, "m");
    add("margin_m", m.series.margin_m, "m");
  } else {
    for (const char* d : {"grip_right_N", "grip_left_N", "ps_x", "ps_y", "margin_m"})
      s.missing[d] = "the margins analysis needs column " + lacking;
  }
  return s;
}

const std::vector<models::SignalTolerance>& default_signal_tolerances() {
  // Defaults for two runs of one scenario (another integrator, accuracy, version or
  // machine). Measured on the paper run (2026-12-19): CVODE against CPodes, and accuracy
  // 1e-4 against 1e-5, differ by at most 1e-5 m in any position, 5e-4 deg in the heading
  // and 0.06 N in a grip. The defaults are 100 times looser than that: a trace within them
  // shows the same motion to the millimetre, the scale of the checks' own limits (the pivot
  // vertex's 1 mm, a foot step's 1 cm). A tight regression gives its own tolerances
  // (tests/data/paper_regression.yaml); a hardware log against a simulation, looser ones.
  static const std::string pos = "default: 100x the difference between two integrators on the paper run (1e-5 m); "
                                 "millimetres, the scale of the checks' limits";
  static const std::string ang = "default: 1 mm over the box's 0.2 m depth is 0.3 deg; two integrators differ by 5e-4 deg";
  static const std::string force = "default: two integrators differ by 0.06 N in a grip, 2e-5 m in p_s; a grip's own "
                                   "chatter on its contact pads is a few N";
  static const std::vector<models::SignalTolerance> t = {
      {"obj_com_dx", 2e-3, 5e-3, 3e-3, "m", pos},   {"obj_com_dy", 2e-3, 5e-3, 3e-3, "m", pos},
      {"obj_yaw_deg", 0.3, 1.0, 0.5, "deg", ang},   {"obj_z", 1e-3, 3e-3, 1e-3, "m", pos},
      {"com_x", 2e-3, 5e-3, 3e-3, "m", pos},        {"com_y", 2e-3, 5e-3, 3e-3, "m", pos},
      {"com_z", 1e-3, 3e-3, 1e-3, "m", pos},        {"waist_dx", 2e-3, 5e-3, 3e-3, "m", pos},
      {"lf_x", 1e-3, 3e-3, 2e-3, "m", pos},         {"lf_y", 1e-3, 3e-3, 2e-3, "m", pos},
      {"rf_x", 1e-3, 3e-3, 2e-3, "m", pos},         {"rf_y", 1e-3, 3e-3, 2e-3, "m", pos},
      {"ps_x", 3e-3, 10e-3, 3e-3, "m", force},      {"ps_y", 3e-3, 10e-3, 3e-3, "m", force},
      {"grip_right_N", 1.5, 8.0, 2.0, "N", force},  {"grip_left_N", 1.5, 8.0, 2.0, "N", force},
  };
  return t;
}

const std::vector<std::string>& default_alignment_signals() {
  static const std::vector<std::string> s = {"obj_com_dx", "obj_x", "com_x"};
  return s;
}

double estimate_time_shift(const std::vector<double>& ta, const std::vector<double>& a, const std::vector<double>& tb,
                           const std::vector<double>& b, double max_shift_s, double dt, double* correlation) {
  // Both on one grid (origin the earlier start), each where it has samples.
  const double t0 = std::min(ta.front(), tb.front());
  const auto grid = [&](const std::vector<double>& ts, const std::vector<double>& v, long& first) {
    first = static_cast<long>(std::ceil((ts.front() - t0) / dt - 1e-9));
    const long last = static_cast<long>(std::floor((ts.back() - t0) / dt + 1e-9));
    std::vector<double> g;
    for (long k = first; k <= last; ++k) g.push_back(interpolate(ts, v, t0 + static_cast<double>(k) * dt));
    return g;
  };
  long fa = 0, fb = 0;
  const std::vector<double> A = grid(ta, a, fa), B = grid(tb, b, fb);
  const long K = static_cast<long>(std::floor(max_shift_s / dt));
  // r(k): Pearson correlation of A at grid index i with B at i - k over their overlap
  // (trace at t against the reference at t - k dt).
  const auto r_at = [&](long k) {
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    long count = 0;
    for (long i = 0; i < static_cast<long>(A.size()); ++i) {
      const long j = i + fa - k - fb;  // B's index of grid point (i + fa - k)
      if (j < 0 || j >= static_cast<long>(B.size())) continue;
      const double x = A[static_cast<std::size_t>(i)], y = B[static_cast<std::size_t>(j)];
      sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y, ++count;
    }
    if (count < 3) return -2.0;
    const double n = static_cast<double>(count);
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
    if (va <= 0 || vb <= 0) return -2.0;
    return (sab - sa * sb / n) / std::sqrt(va * vb);
  };
  std::vector<double> r(static_cast<std::size_t>(2 * K + 1));
  long best = 0;
  for (long k = -K; k <= K; ++k) {
    r[static_cast<std::size_t>(k + K)] = r_at(k);
    if (r[static_cast<std::size_t>(k + K)] > r[static_cast<std::size_t>(best + K)]) best = k;
  }
  double shift = static_cast<double>(best) * dt;
  double peak = r[static_cast<std::size_t>(best + K)];
  if (best > -K && best < K) {  // a parabola through the peak and its neighbours
    const double rm = r[static_cast<std::size_t>(best - 1 + K)], r0 = peak, rp = r[static_cast<std::size_t>(best + 1 + K)];
    const double den = rm - 2 * r0 + rp;
    if (den < 0) {
      const double d = 0.5 * (rm - rp) / den;
      if (std::abs(d) <= 1.0) shift += d * dt, peak = r0 - 0.25 * (rm - rp) * d;
    }
  }
  if (correlation) *correlation = peak;
  return shift;
}

ValidateSummary validate_against_trace(const models::Trace& trace, const models::Trace& reference,
                                       const models::Scenario& sc, const models::Reference& spec) {
  ValidateSummary out;
  out.kind = models::Reference::Kind::Trace;
  out.reference_source = spec.source;
  if (trace.rows() < 2 || reference.rows() < 2)
    throw InputError(trace.rows() < 2 ? trace.source : reference.source, 0, 0, "expected at least two samples to compare");
  const SignalSet A = trace_signals(trace, sc), B = trace_signals(reference, sc);
  const std::set<std::string> in_a(A.names.begin(), A.names.end()), in_b(B.names.begin(), B.names.end());
  for (const auto& n : A.names)
    if (!in_b.count(n)) out.only_in_trace.push_back(n);
  for (const auto& n : B.names)
    if (!in_a.count(n)) out.only_in_reference.push_back(n);
  const auto& ta = trace.column("t");
  const auto& tb = reference.column("t");

  // Alignment.
  if (spec.align) {
    std::string sig = spec.align_signal;
    if (sig.empty())
      for (const auto& c : default_alignment_signals())
        if (A.find(c) && B.find(c)) {
          sig = c;
          break;
        }
    if (sig.empty()) {
      out.align_note = "not aligned: neither trace has any of the alignment signals (obj_com_dx, obj_x, com_x)";
    } else if (!A.find(sig) || !B.find(sig)) {
      throw InputError(spec.source, 0, 0, "alignment signal '" + sig + "' is not in " + (A.find(sig) ? "the reference" : "the trace"));
    } else if (stddev(*A.find(sig)) < kFlatSignalStd || stddev(*B.find(sig)) < kFlatSignalStd) {
      out.align_note = "not aligned: " + sig + " does not vary";
    } else {
      out.align_signal = sig;
      out.shift_s = estimate_time_shift(ta, *A.find(sig), tb, *B.find(sig), spec.max_shift_s, median_step(ta), &out.correlation);
      out.align_note = "shift found by the normalised cross-correlation of " + sig + " within +-" + num(spec.max_shift_s) + " s";
      out.checks.push_back(named_check("time alignment: correlation of " + sig, out.correlation, Check::Relation::AtLeast,
                                       kMinAlignmentCorrelation, "",
                                       "the trace runs " + num(out.shift_s) + " s behind the reference; below " +
                                           num(kMinAlignmentCorrelation) + " the two do not show the same motion",
                                       kNaN, sig));
    }
  }
  const double s = out.shift_s;
  out.overlap_from_s = std::max(ta.front(), tb.front() + s);
  out.overlap_to_s = std::min(ta.back(), tb.back() + s);
  if (!(out.overlap_to_s > out.overlap_from_s))
    throw InputError(spec.source, 0, 0, "the trace and the reference do not overlap in time (after a shift of " + num(s) + " s)");

  const std::vector<models::SignalTolerance>& tols = spec.signals.empty() ? default_signal_tolerances() : spec.signals;
  std::set<std::string> judged;
  for (const auto& tol : tols) {
    judged.insert(tol.signal);
    const auto* va = A.find(tol.signal);
    const auto* vb = B.find(tol.signal);
    if (!va || !vb) {
      const auto why = [&](const SignalSet& S, const char* which) {
        const auto it = S.missing.find(tol.signal);
        return std::string(which) + (it != S.missing.end() ? ": " + it->second : " has no such column");
      };
      if (!spec.signals.empty()) {  // asked for by name: not comparing it fails
        const std::string w = !va ? why(A, "the trace") : why(B, "the reference");
        out.not_computed[tol.signal] = w;
        out.checks.push_back(named_check(tol.signal + ": compared", 0.0, Check::Relation::AtLeast, 1.0, "",
                                         "not compared: " + w, kNaN, tol.signal));
      } else if (va || vb) {
        out.not_computed[tol.signal] = !va ? why(A, "the trace") : why(B, "the reference");
      }
      continue;
    }
    SignalComparison c;
    c.tolerance = tol;
    if (c.tolerance.unit.empty()) {
      const auto u = A.units.find(tol.signal);
      if (u != A.units.end()) c.tolerance.unit = u->second;
    }
    double ss = 0.0, t_final = kNaN;
    for (std::size_t i = 0; i < ta.size(); ++i) {
      if (ta[i] < out.overlap_from_s - kTimeEpsilon_s || ta[i] > out.overlap_to_s + kTimeEpsilon_s) continue;
      const double ref = interpolate(tb, *vb, ta[i] - s);
      const double e = (*va)[i] - ref;
      c.t_s.push_back(ta[i]);
      c.trace.push_back((*va)[i]);
      c.reference.push_back(ref);
      if (!std::isfinite(e)) {  // a sample where either has no value (p_s with no sole down)
        ++c.skipped;
        continue;
      }
      ss += e * e;
      if (std::abs(e) > c.max_abs || c.samples == 0) c.max_abs = std::abs(e), c.t_max_s = ta[i];
      c.final_abs = std::abs(e);
      t_final = ta[i];
      ++c.samples;
    }
    if (c.samples == 0) {
      out.not_computed[tol.signal] = "no sample where both traces have a value";
      continue;
    }
    c.rmse = std::sqrt(ss / static_cast<double>(c.samples));
    c.passed = true;
    const std::string& u = c.tolerance.unit;
    const auto judge = [&](const char* what, double value, double limit, double t, const std::string& detail) {
      if (std::isnan(limit)) return;
      Check k = named_check(tol.signal + ": " + what, value, Check::Relation::AtMost, limit, u, detail + "; " + tol.why, t,
                            tol.signal);
      c.passed = c.passed && k.passed;
      out.checks.push_back(std::move(k));
    };
    judge("rms error", c.rmse, tol.rmse, kNaN,
          "over " + std::to_string(c.samples) + " samples" +
              (c.skipped ? " (" + std::to_string(c.skipped) + " without a value in one of the two left out)" : ""));
    judge("largest error", c.max_abs, tol.max_abs, c.t_max_s, "at t = " + num(c.t_max_s) + " s");
    judge("final error", c.final_abs, tol.final_abs, t_final, "at t = " + num(t_final) + " s");
    out.signals.push_back(std::move(c));
  }
  for (const auto& n : A.names)
    if (in_b.count(n) && !judged.count(n) && n != "t") out.not_compared.push_back(n);
  return out;
}

namespace {

// The running median of v over rows [i0, i1] (the window shrinks at the ends).
std::vector<double> running_median(const std::vector<double>& v, std::size_t i0, std::size_t i1) {
  std::vector<double> out;
  out.reserve(i1 - i0 + 1);
  const std::size_t h = kMedianSamples / 2;
  for (std::size_t i = i0; i <= i1; ++i) {
    const std::size_t a = std::max(i0, i >= h ? i - h : 0), b = std::min(i1, i + h);
    out.push_back(median_of(std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(a), v.begin() + static_cast<std::ptrdiff_t>(b) + 1)));
  }
  return out;
}

// The level at the window's start (first) or end (last): the median over kLevelWindow_s.
double level(const std::vector<double>& t, const std::vector<double>& v, std::size_t i0, std::size_t i1, bool at_end) {
  std::vector<double> w;
  for (std::size_t i = i0; i <= i1; ++i)
    if (at_end ? t[i] >= t[i1] - kLevelWindow_s : t[i] <= t[i0] + kLevelWindow_s) w.push_back(v[i]);
  return median_of(w);
}

// The figure's statistic over rows [i0, i1] of (t, v).
double statistic(const models::ReferenceFigure& f, const std::vector<double>& t, const std::vector<double>& v, std::size_t i0,
                 std::size_t i1, double* t_at) {
  using S = models::FigureStatistic;
  *t_at = kNaN;
  switch (f.statistic) {
    case S::Final: *t_at = t[i1]; return level(t, v, i0, i1, true);
    case S::Change: *t_at = t[i1]; return level(t, v, i0, i1, true) - level(t, v, i0, i1, false);
    case S::Mean: {
      double m = 0.0;
      std::size_t n = 0;
      for (double x : running_median(v, i0, i1))
        if (std::isfinite(x)) m += x, ++n;
      return n ? m / static_cast<double>(n) : kNaN;
    }
    case S::Min:
    case S::Max:
    case S::ExtremeChange: {
      const std::vector<double> m = running_median(v, i0, i1);
      const double base = f.statistic == S::ExtremeChange ? level(t, v, i0, i1, false) : 0.0;
      double best = kNaN;
      for (std::size_t k = 0; k < m.size(); ++k) {
        if (!std::isfinite(m[k])) continue;
        const double x = m[k] - base;
        const bool better = std::isnan(best) || (f.statistic == S::Min ? x < best : f.statistic == S::Max ? x > best
                                                                                                           : std::abs(x) > std::abs(best));
        if (better) best = x, *t_at = t[i0 + k];
      }
      return best;
    }
    case S::Band: {
      const std::vector<double> m = running_median(v, i0, i1);
      double worst = 0.0;
      std::vector<double> bt, bv;
      for (const auto& [bt_s, b] : f.band) bt.push_back(bt_s + t[i0]), bv.push_back(b);
      for (std::size_t k = 0; k < m.size(); ++k) {
        const std::size_t i = i0 + k;
        if (t[i] < bt.front() || t[i] > bt.back() || !std::isfinite(m[k])) continue;
        const double d = std::abs(m[k] - interpolate(bt, bv, t[i]));
        if (d >= worst) worst = d, *t_at = t[i];
      }
      return worst;
    }
    case S::PhaseDuration: break;
  }
  return kNaN;
}

}  // namespace

ValidateSummary validate_against_figures(const models::Trace& trace, const models::Scenario& sc, const models::Reference& spec) {
  ValidateSummary out;
  out.kind = models::Reference::Kind::Figures;
  out.reference_source = spec.source;
  if (trace.rows() < 1) throw InputError(trace.source, 0, 0, "expected at least one sample");
  const SignalSet S = trace_signals(trace, sc);
  const Events ev = trace_events(trace);
  const auto& t = trace.column("t");
  for (const auto& f : spec.figures) {
    FigureResult r{f, kNaN, kNaN, kNaN, false, {}};
    double t_at = kNaN;
    std::string why;
    const double a = ev.at(f.from, &why), b = ev.at(f.to, &why);
    r.t_from_s = a, r.t_to_s = b;
    if (why.empty() && !(b >= a)) why = "the window ends (" + num(b) + " s) before it starts (" + num(a) + " s)";
    std::size_t i0 = 0, i1 = 0;
    if (why.empty()) {
      i0 = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a - kTimeEpsilon_s) - t.begin());
      i1 = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), b + kTimeEpsilon_s) - t.begin());
      if (i1 == 0 || i0 >= i1) why = "no sample of the trace in the window " + num(a) + " to " + num(b) + " s";
      else --i1;
    }
    if (why.empty()) {
      if (f.statistic == models::FigureStatistic::PhaseDuration) {
        const int code = models::phase_code(f.phase);
        if (code < 0) why = "unknown phase '" + f.phase + "' (expected approach, close, settle, sequence, hold or step)";
        else if (!trace.has(models::kPhaseColumn)) why = "the trace has no " + models::kPhaseColumn + " column";
        else {
          const auto& ph = trace.column(models::kPhaseColumn);
          double d = 0.0;  // each sample in the phase stands for its interval to the next
          for (std::size_t i = i0; i <= i1 && i + 1 < t.size(); ++i)
            if (ph[i] == code) d += t[i + 1] - t[i];
          r.value = d;
        }
      } else if (const auto* v = S.find(f.signal)) {
        r.value = statistic(f, t, *v, i0, i1, &t_at);
      } else {
        const auto it = S.missing.find(f.signal);
        why = "the trace has no signal " + f.signal + (it != S.missing.end() ? ": " + it->second : "");
      }
    }
    r.why_not = why;
    const std::string window = "over " + f.from.text() + " to " + f.to.text();
    const std::string source = f.source.empty() ? "" : " (" + f.source + ")";
    std::vector<Check> cs;
    if (!why.empty()) {
      // The limit it would have been judged against: the tolerance, else the bound given.
      const bool at_least_only = !f.tolerance && !f.at_most && f.at_least;
      cs.push_back(named_check(f.name, kNaN, at_least_only ? Check::Relation::AtLeast : Check::Relation::AtMost,
                               f.tolerance ? *f.tolerance : f.at_most ? *f.at_most : f.at_least.value_or(kNaN), f.unit,
                               "not evaluated: " + why, kNaN, f.signal));
      cs.back().passed = false;
    } else {
      const std::string what = std::string(models::to_string(f.statistic)) + " of " +
                               (f.signal.empty() ? "phase " + f.phase : f.signal) + " " + window + " = " + num(r.value) +
                               (f.unit.empty() ? "" : " " + f.unit);
      if (f.statistic == models::FigureStatistic::Band)
        cs.push_back(named_check(f.name, r.value, Check::Relation::AtMost, *f.tolerance, f.unit,
                                 "largest deviation from the reference band " + window + source + "; " + f.why, t_at, f.signal));
      else if (f.expected)
        cs.push_back(named_check(f.name, std::abs(r.value - *f.expected), Check::Relation::AtMost, *f.tolerance, f.unit,
                                 what + " against " + num(*f.expected) + source + ": the deviation; " + f.why, t_at, f.signal));
      if (f.at_most)
        cs.push_back(named_check(f.name + (f.expected ? " (at most)" : ""), r.value, Check::Relation::AtMost, *f.at_most, f.unit,
                                 what + source + "; " + f.why, t_at, f.signal));
      if (f.at_least)
        cs.push_back(named_check(f.name + (f.expected ? " (at least)" : ""), r.value, Check::Relation::AtLeast, *f.at_least,
                                 f.unit, what + source + "; " + f.why, t_at, f.signal));
    }
    r.passed = all_passed(cs);
    for (auto& c : cs) out.checks.push_back(std::move(c));
    out.figures.push_back(std::move(r));
  }
  return out;
}

}  // namespace pivotal::analysis
