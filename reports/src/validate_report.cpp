#include "pivotal/reports/validate_report.h"

#include <cmath>

namespace pivotal::reports {

namespace {

nlohmann::json opt(const std::optional<double>& v) { return v ? json_number(*v) : nlohmann::json(nullptr); }

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void put(std::string& out, double v) { append_csv_number(out, v); }
void put(std::string& out, const std::optional<double>& v) { append_csv_number(out, v ? *v : std::nan("")); }

}  // namespace

nlohmann::json validate_summary(const models::Scenario& sc, const models::Reference& ref, const analysis::ValidateSummary& v,
                                const nlohmann::json& inputs, double wall_s) {
  nlohmann::json s = summary_base("validate", sc.name, inputs, v.checks, wall_s);
  const bool trace = v.kind == models::Reference::Kind::Trace;
  s["reference"] = {{"kind", trace ? "trace" : "figures"}, {"source", ref.source}, {"name", ref.name}};
  nlohmann::json c = {{"kind", trace ? "trace" : "figures"}};
  if (trace) {
    c["align_signal"] = v.align_signal.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.align_signal);
    c["shift_s"] = json_number(v.shift_s);
    c["correlation"] = v.align_signal.empty() ? nlohmann::json(nullptr) : json_number(v.correlation);
    c["align_note"] = v.align_note;
    c["overlap_s"] = {json_number(v.overlap_from_s), json_number(v.overlap_to_s)};
    nlohmann::json sig = nlohmann::json::array();
    for (const auto& x : v.signals)
      sig.push_back({{"name", x.tolerance.signal},
                     {"unit", x.tolerance.unit},
                     {"samples", x.samples},
                     {"samples_skipped", x.skipped},
                     {"rmse", json_number(x.rmse)},
                     {"max_abs", json_number(x.max_abs)},
                     {"t_max_s", json_number(x.t_max_s)},
                     {"final_abs", json_number(x.final_abs)},
                     {"tolerance", {{"rmse", json_number(x.tolerance.rmse)},
                                    {"max_abs", json_number(x.tolerance.max_abs)},
                                    {"final_abs", json_number(x.tolerance.final_abs)}}},
                     {"passed", x.passed},
                     {"why", x.tolerance.why}});
    c["signals"] = sig;
    c["only_in_trace"] = v.only_in_trace;
    c["only_in_reference"] = v.only_in_reference;
    c["not_compared"] = v.not_compared;
    c["not_computed"] = v.not_computed;
  } else {
    nlohmann::json fig = nlohmann::json::array();
    for (const auto& r : v.figures) {
      const auto& f = r.figure;
      fig.push_back({{"name", f.name},
                     {"signal", f.signal.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.signal)},
                     {"phase", f.phase.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.phase)},
                     {"statistic", std::string(models::to_string(f.statistic))},
                     {"window", {f.from.text(), f.to.text()}},
                     {"window_s", {json_number(r.t_from_s), json_number(r.t_to_s)}},
                     {"value", json_number(r.value)},
                     {"expected", opt(f.expected)},
                     {"tolerance", opt(f.tolerance)},
                     {"at_most", opt(f.at_most)},
                     {"at_least", opt(f.at_least)},
                     {"unit", f.unit},
                     {"passed", r.passed},
                     {"source", f.source},
                     {"why", f.why},
                     {"why_not", r.why_not.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.why_not)}});
    }
    c["figures"] = fig;
  }
  s["comparison"] = c;
  return s;
}

std::string validate_csv(const analysis::ValidateSummary& v) {
  std::string out;
  if (v.kind == models::Reference::Kind::Trace) {
    out = "signal,unit,samples,rmse,max_abs,t_max_s,final_abs,tolerance_rmse,tolerance_max_abs,tolerance_final_abs,passed\n";
    for (const auto& x : v.signals) {
      out += field(x.tolerance.signal) + "," + field(x.tolerance.unit) + "," + std::to_string(x.samples);
      for (double d : {x.rmse, x.max_abs, x.t_max_s, x.final_abs, x.tolerance.rmse, x.tolerance.max_abs, x.tolerance.final_abs}) {
        out += ',';
        put(out, d);
      }
      out += x.passed ? ",1\n" : ",0\n";
    }
  } else {
    out = "figure,signal,statistic,t_from_s,t_to_s,value,expected,tolerance,at_most,at_least,unit,passed,why_not\n";
    for (const auto& r : v.figures) {
      const auto& f = r.figure;
      out += field(f.name) + "," + field(f.signal.empty() ? "phase " + f.phase : f.signal) + "," +
             std::string(models::to_string(f.statistic));
      for (double d : {r.t_from_s, r.t_to_s, r.value}) {
        out += ',';
        put(out, d);
      }
      for (const auto& o : {f.expected, f.tolerance, f.at_most, f.at_least}) {
        out += ',';
        put(out, o);
      }
      out += "," + field(f.unit) + (r.passed ? ",1," : ",0,") + field(r.why_not) + "\n";
    }
  }
  return out;
}

Page validate_page(const models::Scenario& sc, const analysis::ValidateSummary& v, const nlohmann::json& summary) {
  Page page;
  page.title = "Validation — " + sc.name;
  page.view = "validate";
  page.needs_3d = false;
  page.data["summary"] = summary;
  if (v.kind == models::Reference::Kind::Trace && !v.signals.empty()) {
    const auto& ts = v.signals.front().t_s;
    const std::vector<std::size_t> rows = plot_rows(ts.size(), kMaxPlotSamples);
    nlohmann::json series = nlohmann::json::object();
    nlohmann::json t = nlohmann::json::array();
    for (std::size_t i : rows) t.push_back(ts[i]);
    series["t"] = t;
    for (const auto& x : v.signals) {
      if (x.t_s.size() != ts.size()) continue;  // every compared signal shares the trace's times
      nlohmann::json a = nlohmann::json::array(), b = nlohmann::json::array();
      for (std::size_t i : rows) a.push_back(json_number(x.trace[i])), b.push_back(json_number(x.reference[i]));
      series[x.tolerance.signal] = {{"trace", a}, {"reference", b}};
    }
    page.data["series"] = series;
  }
  return page;
}

}  // namespace pivotal::reports
