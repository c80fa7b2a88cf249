#include "pivotal/reports/margins_report.h"

#include "replay.h"
#include "pivotal/models/trace_schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace pivotal::reports {

namespace {

nlohmann::json num(double v) { return json_number(v); }

nlohmann::json extremum(const analysis::Extremum& e) {
  nlohmann::json j = {{"min_margin_N", num(e.value)}, {"t_min_s", num(e.t_s)}};
  j["first_negative_t_s"] = e.first_negative_t_s ? nlohmann::json(*e.first_negative_t_s) : nlohmann::json(nullptr);
  return j;
}

// The friction verdict: judged samples, the intervals at the cone, the least judged margin.
nlohmann::json cone(const analysis::Extremum& all, const analysis::FrictionVerdict& v) {
  nlohmann::json j = extremum(all);
  nlohmann::json iv = nlohmann::json::array();
  for (const auto& i : v.intervals)
    iv.push_back({{"t_start_s", i.t_first_s}, {"t_end_s", i.t_last_s}, {"samples", i.last - i.first + 1}});
  j["mu"] = v.mu;
  j["min_normal_N"] = v.min_normal_N;
  j["judged_samples"] = v.judged_samples;
  j["at_cone_samples"] = v.at_cone_samples;
  j["outside_samples"] = v.outside_samples;
  j["at_cone_s"] = v.at_cone_s;
  j["intervals"] = iv;
  j["min_judged_margin_N"] = num(v.judged_margin.value);
  j["t_min_judged_s"] = num(v.judged_margin.t_s);
  return j;
}

nlohmann::json polygon(const analysis::Polygon& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& v : p.vertices) a.push_back({v.x(), v.y()});
  return a;
}

void put(std::string& out, double v) { append_csv_number(out, v); }

}  // namespace

nlohmann::json margins_summary(const models::Scenario& sc, const analysis::MarginsSummary& m,
                               const nlohmann::json& inputs, double wall_s) {
  nlohmann::json s = summary_base("margins", sc.name, inputs, m.checks, wall_s);
  s["min_margin_m"] = num(m.margin.value);
  s["t_min_margin_s"] = num(m.margin.t_s);
  s["samples"] = m.samples;
  s["samples_outside"] = m.samples_outside;
  s["samples_without_support"] = m.samples_without_support;
  s["samples_lifting_feet"] = m.samples_lifting_feet;
  s["logged"] = {{"object_pose", m.has_pose}, {"floor_force", m.has_floor_force}, {"zmp", m.has_zmp}};
  const analysis::FrictionOptions& fo = m.friction_options;
  s["friction"] = {{"grip_right", cone(m.grip_right, m.grip_right_cone)},
                   {"grip_left", cone(m.grip_left, m.grip_left_cone)},
                   {"floor", cone(m.floor_friction, m.floor_cone)},
                   {"rule",
                    {{"min_grip_normal_N", fo.min_grip_normal_N},
                     {"min_floor_normal_N", fo.min_floor_normal_N},
                     {"min_measured_force_N", fo.min_measured_force_N},
                     {"at_cone_tolerance_N", fo.at_cone_tolerance_N},
                     {"at_cone_share", fo.at_cone_share},
                     {"min_duration_s", fo.min_duration_s},
                     {"note",
                      "a contact slides when its force is on the friction cone (mu f_n - |f_t| = 0); it is judged at "
                      "the cone where f_n >= the minimum and the margin is within max(tolerance, share x mu f_n) of "
                      "0, or outside it by more than that wherever |f| >= the least measured force, for at least "
                      "the least duration; the least margin is over every sample, judged or not"}}}};
  s["equilibrium"] = {
      {"max_force_residual_N", num(m.max_force_residual_N)},
      {"max_moment_residual_Nm", num(m.max_moment_residual_Nm)},
      {"moment_point", "the object's floor contact: the vertex (on an edge, the edge line; none on a face)"},
      {"printed_eq3_max_residual_Nm", num(m.max_printed_eq3_residual_Nm)},
      {"median_force_residual_share", num(m.median_force_residual_share)},
      {"median_moment_residual_share", num(m.median_moment_residual_share)},
      {"not_judged", m.equilibrium_not_judged.empty() ? nlohmann::json() : nlohmann::json(m.equilibrium_not_judged)},
      {"worst_window", {{"unbalanced_share", num(m.worst_window_unbalanced_share)},
                        {"t0_s", num(m.worst_window_t0_s)},
                        {"t1_s", num(m.worst_window_t1_s)}}},
      {"note",
       "Eq. (3) as printed omits the floor reaction's moment, so it holds only about the contact vertex; "
       "about the world origin it leaves a residual (the largest is in the table above)."}};
  {
    const auto tare = [&](std::size_t h) {
      const analysis::TareResult& t = m.tare[h];
      return nlohmann::json{{"applied", t.applied}, {"samples", t.samples},
                            {"offset_N", {num(t.offset_N.x()), num(t.offset_N.y()), num(t.offset_N.z())}},
                            {"noise_N", num(t.noise_N)}, {"contact_on_N", num(m.contact_on_N[h])}};
    };
    s["tare"] = {{"right", tare(0)}, {"left", tare(1)},
                 {"note", "the wrist sensors' offsets, the median of the samples where a hand is clear of the object "
                          "(identify's rule, analysis/tare.h), from the clear samples seen so far; a hand's friction is "
                          "judged while it is in contact: from contact_on_N of tared force until below half of it"}};
  }
  s["balancing_point"] = {
      {"printed_eq4_5_max_difference_m", m.max_printed_ps_difference_m},
      {"printed_eq4_5_t_max_difference_s", m.t_max_printed_ps_difference_s},
      {"max_ps_minus_cop_m", num(m.max_ps_minus_cop_m)},
      {"rms_ps_minus_cop_m", num(m.rms_ps_minus_cop_m)},
      {"max_dynamic_minus_cop_m", num(m.max_pdyn_minus_cop_m)},
      {"rms_dynamic_minus_cop_m", num(m.rms_pdyn_minus_cop_m)},
      {"p99_dynamic_minus_cop_m", num(m.p99_pdyn_minus_cop_m)},
      {"dynamic_cop_samples", m.pdyn_cop_samples},
      {"note",
       "p_s from the robot's moment balance with the hand reactions -f_i; the paper's eqs. (4)-(5) carry the "
       "opposite sign on the vertical-force term (a load held in front would move p_s backwards)."}};
  {
    nlohmann::json r = nlohmann::json::object();
    for (std::size_t h = 0; h < 2; ++h) {
      const analysis::MarginsSummary::Ripple& x = m.ripple[h];
      r[h == 0 ? "right" : "left"] = {{"p95_N", num(x.p95_N)}, {"max_N", num(x.max_N)}, {"t_max_s", num(x.t_max_s)}, {"pairs", x.pairs}};
    }
    r["definition"] =
        "the largest change of a component of a hand's force from one sample to the next, over the pairs of samples "
        "where the hand presses; its 95th percentile is the ripple check's figure (a loop cycling at the control rate)";
    s["hand_force_ripple"] = r;
  }
  s["widened"] = {
      {"min_margin_m", num(m.widened_margin.value)},
      {"t_min_margin_s", num(m.widened_margin.t_s)},
      {"assumption",
       "the combined CoM of robot and object against the hull of the soles and the object's floor contact; valid "
       "only while the grip holds the object rigidly (both hands pressing, no slip) and the object's contact can "
       "carry load without sliding"}};
  return s;
}

std::string margins_csv_header(bool has_zmp) {
  std::string out =
      "t,ps_x,ps_y,margin_m,support,nearest_edge,com_x,com_y,ps_printed_x,ps_printed_y,widened_margin_m,"
      "grip_margin_right_N,grip_margin_left_N,grip_normal_right_N,grip_normal_left_N,floor_margin_N,floor_normal_N,"
      "object_contact,moment_residual_Nm,force_residual_N,printed_eq3_residual_Nm,tipping_margin_m,"
      "floor_fx,floor_fy,floor_fz";
  if (has_zmp) out += ",cop_x,cop_y,ps_minus_cop_m";
  out += '\n';
  return out;
}

void append_margins_csv_row(std::string& out, const analysis::MarginsSample& s, bool has_pose, bool has_zmp) {
  const auto c = [&](double v) {
    out += ',';
    put(out, v);
  };
  put(out, s.t_s);
  c(s.p_s.x());
  c(s.p_s.y());
  c(s.margin_m);
  out += ',';
  out += analysis::to_string(s.support);
  out += ',';
  out += std::to_string(s.nearest_edge);
  c(s.com_xy.x());
  c(s.com_xy.y());
  c(s.p_s_printed.x());
  c(s.p_s_printed.y());
  c(s.widened_margin_m);
  c(s.grip_margin_N[0]);
  c(s.grip_margin_N[1]);
  c(s.grip_normal_N[0]);
  c(s.grip_normal_N[1]);
  c(s.floor_margin_N);
  c(s.floor_normal_N);
  out += ',';
  out += has_pose ? analysis::to_string(s.contact) : std::string_view("unknown");
  c(s.moment_residual_Nm);
  c(s.force_residual_N);
  c(s.printed_eq3_residual_Nm);
  c(s.tipping_margin_m);
  for (int k = 0; k < 3; ++k) c(s.f_floor_N[k]);
  if (has_zmp) {
    c(s.cop.x());
    c(s.cop.y());
    c((s.p_s - s.cop).norm());
  }
  out += '\n';
}

std::string margins_csv(const analysis::MarginsSummary& m) {
  std::string out = margins_csv_header(m.has_zmp);
  out.reserve(m.series.size() * 256);
  for (std::size_t i = 0; i < m.series.size(); ++i) append_margins_csv_row(out, m.series.at(i), m.has_pose, m.has_zmp);
  return out;
}

MarginsThinning::MarginsThinning(std::vector<std::string> names, std::size_t max_samples)
    : names_(std::move(names)), max_(std::max<std::size_t>(max_samples, 1)) {
  for (std::size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == models::kPhaseColumn) phase_ = static_cast<int>(c);
}

void MarginsThinning::add(const analysis::MarginsSample& x, const double* raw) {
  const auto copy = [&] { return Kept{x, std::vector<double>(raw, raw + names_.size())}; };
  // The least margin as analysis::MarginsStream tracks it: the first sample of the least value.
  if (!std::isnan(x.margin_m) && (!worst_ || x.margin_m < worst_->sample.margin_m)) worst_ = copy();
  if (phase_ >= 0) {
    const double ph = raw[phase_];
    if ((x.row == 0 || ph != last_phase_) && phase_starts_.size() < max_) phase_starts_.push_back(copy());
    last_phase_ = ph;
  }
  if (x.row % stride_ != 0) return;
  kept_.push_back(copy());
  if (kept_.size() <= 2 * max_) return;
  stride_ *= 2;
  std::erase_if(kept_, [&](const Kept& k) { return k.sample.row % stride_ != 0; });
}

void MarginsThinning::finish(analysis::MarginsSeries& series, models::Trace& trace) const {
  series = {};
  trace = {};
  trace.names = names_;
  trace.columns.assign(names_.size(), {});
  // The stride's rows, the phases' first rows and the worst, in row order, each once.
  std::vector<const Kept*> rows;
  for (const Kept& k : kept_) rows.push_back(&k);
  for (const Kept& k : phase_starts_) rows.push_back(&k);
  if (worst_) rows.push_back(&*worst_);
  std::sort(rows.begin(), rows.end(), [](const Kept* a, const Kept* b) { return a->sample.row < b->sample.row; });
  rows.erase(std::unique(rows.begin(), rows.end(), [](const Kept* a, const Kept* b) { return a->sample.row == b->sample.row; }),
             rows.end());
  for (const Kept* k : rows) {
    series.push(k->sample);
    for (std::size_t c = 0; c < names_.size(); ++c) trace.columns[c].push_back(k->raw[c]);
  }
}

Page margins_page(const models::Scenario& sc, const analysis::MarginsSummary& m, const nlohmann::json& summary,
                  const models::Trace* trace) {
  Page page;
  if (trace) {
    page.data["replay"] = replay_json(*trace, sc, &m);
    page.data["marks"] = phase_marks(*trace);
  }
  page.title = "Stability margins — " + sc.name;
  page.view = "margins";
  nlohmann::json& d = page.data;
  d["summary"] = summary;
  const auto& s = m.series;
  const std::size_t n = s.t_s.size();
  // The worst instant stays in the plot even when thinning would skip it.
  std::vector<std::size_t> keep;
  if (m.worst) {
    const auto it = std::lower_bound(s.row.begin(), s.row.end(), m.worst->row);
    if (it != s.row.end() && *it == m.worst->row) keep.push_back(static_cast<std::size_t>(it - s.row.begin()));
  }
  const std::vector<std::size_t> rows = plot_rows(n, kMaxPlotSamples, keep);
  nlohmann::json ts = nlohmann::json::object();
  const auto series = [&](const char* name, auto get) {
    nlohmann::json a = nlohmann::json::array();
    for (std::size_t i : rows) a.push_back(num(get(i)));
    ts[name] = a;
  };
  series("t", [&](std::size_t i) { return s.t_s[i]; });
  series("ps_x", [&](std::size_t i) { return s.p_s[i].x(); });
  series("ps_y", [&](std::size_t i) { return s.p_s[i].y(); });
  series("ps_printed_x", [&](std::size_t i) { return s.p_s_printed[i].x(); });
  series("ps_printed_y", [&](std::size_t i) { return s.p_s_printed[i].y(); });
  series("com_x", [&](std::size_t i) { return s.com_xy[i].x(); });
  series("com_y", [&](std::size_t i) { return s.com_xy[i].y(); });
  series("margin_m", [&](std::size_t i) { return s.margin_m[i]; });
  series("widened_margin_m", [&](std::size_t i) { return s.widened_margin_m[i]; });
  series("grip_right_N", [&](std::size_t i) { return s.grip_margin_N[0][i]; });
  series("grip_left_N", [&](std::size_t i) { return s.grip_margin_N[1][i]; });
  series("floor_N", [&](std::size_t i) { return s.floor_margin_N[i]; });
  series("moment_residual_Nm", [&](std::size_t i) { return s.moment_residual_Nm[i]; });
  series("printed_eq3_residual_Nm", [&](std::size_t i) { return s.printed_eq3_residual_Nm[i]; });
  if (m.has_zmp) {
    series("cop_x", [&](std::size_t i) { return s.cop[i].x(); });
    series("cop_y", [&](std::size_t i) { return s.cop[i].y(); });
  }
  d["series"] = ts;
  d["has_pose"] = m.has_pose;
  d["has_zmp"] = m.has_zmp;
  nlohmann::json worst = {{"polygon", polygon(m.worst_polygon)}, {"widened", polygon(m.worst_widened_polygon)}};
  if (m.worst) {
    worst["t_s"] = m.worst->t_s;
    worst["ps"] = {m.worst->p_s.x(), m.worst->p_s.y()};
    worst["com"] = {m.worst->com_xy.x(), m.worst->com_xy.y()};
    worst["nearest_edge"] = m.worst->nearest_edge;
    worst["margin_m"] = json_number(m.worst->margin_m);  // the analysis' signed distance: the page computes none
  }
  d["worst"] = worst;
  return page;
}

}  // namespace pivotal::reports
