#include "pivotal/reports/identify_report.h"

#include <algorithm>

#include <charconv>
#include <cmath>

namespace pivotal::reports {

namespace {

constexpr double kZ95 = 1.959964;  // two-sided 95 % normal quantile

nlohmann::json num(double v) { return json_number(v); }
nlohmann::json opt(const std::optional<double>& v) { return v ? num(*v) : nlohmann::json(nullptr); }

nlohmann::json scalar(const estimation::ScalarEstimate& e) {
  nlohmann::json j = {{"value", opt(e.value)},
                      {"std", e.value ? num(e.std) : nlohmann::json(nullptr)},
                      {"identifiable", e.identifiable},
                      {"precise", e.precise},
                      {"reason", e.reason}};
  j["interval_95"] = e.value ? nlohmann::json{*e.value - kZ95 * e.std, *e.value + kZ95 * e.std} : nlohmann::json(nullptr);
  return j;
}

nlohmann::json vector(const estimation::VectorEstimate& e) {
  nlohmann::json v = nlohmann::json::array(), s = v, ok = v, pr = v, lo = v, hi = v;
  for (std::size_t k = 0; k < 3; ++k) {
    v.push_back(opt(e.value[k]));
    s.push_back(e.value[k] ? num(e.std[k]) : nlohmann::json(nullptr));
    ok.push_back(e.component_identifiable[k]);
    pr.push_back(e.component_precise[k]);
    lo.push_back(e.value[k] ? num(*e.value[k] - kZ95 * e.std[k]) : nlohmann::json(nullptr));
    hi.push_back(e.value[k] ? num(*e.value[k] + kZ95 * e.std[k]) : nlohmann::json(nullptr));
  }
  return {{"value", v},         {"std", s},          {"identifiable", e.identifiable}, {"components_identifiable", ok},
          {"components_precise", pr},
          {"interval_95_low", lo}, {"interval_95_high", hi}, {"reason", e.reason}};
}

nlohmann::json solution(const estimation::Solution& s) {
  nlohmann::json fm = nlohmann::json::array();
  for (const auto& f : s.first_moments) {
    nlohmann::json j = vector(f.value);
    j["vertex"] = models::to_string(f.vertex);
    j["samples"] = f.samples;
    fm.push_back(j);
  }
  nlohmann::json j = {{"mass_kg", scalar(s.mass)}, {"com_m", vector(s.com)}, {"first_moment_kgm", fm}};
  if (s.bias_right) j["hand_bias_N"] = {{"right", vector(*s.bias_right)}, {"left", vector(*s.bias_left)}};
  if (s.diagnostic) j["diagnostic"] = true;
  return j;
}

void put(std::string& out, double v) { append_csv_number(out, v); }

}  // namespace

nlohmann::json identify_summary(const models::Scenario& sc, const estimation::IdentifySummary& r,
                                const estimation::IdentifyOptions& options, const nlohmann::json& inputs, double wall_s) {
  nlohmann::json s = summary_base("identify", sc.name, inputs, r.checks, wall_s);
  const nlohmann::json robust = solution(r.robust);
  for (const auto& [k, v] : robust.items()) s[k] = v;  // mass_kg, com_m, first_moment_kgm (SPEC.md)
  s["samples_used"] = r.samples_used;
  s["residual_rms"] = r.residual_rms;
  s["residual_rms_unit"] = "N (moment residuals whitened by the lever arms: a hand-force equivalent)";
  s["closed_form"] = solution(r.closed_form);
  s["nominal"] = {{"mass_kg", sc.object.mass_kg},
                  {"com_m", {sc.object.p_OOcm_O.x(), sc.object.p_OOcm_O.y(), sc.object.p_OOcm_O.z()}}};
  s["samples"] = {{"total", r.samples_total},          {"used", r.samples_used},
                  {"vertex_contact", r.samples_vertex}, {"edge_contact", r.samples_edge},
                  {"excluded_face_contact", r.excluded_face}, {"excluded_airborne", r.excluded_airborne},
                  {"excluded_below_floor", r.excluded_penetrating},
                  {"excluded_accelerating", r.excluded_dynamic}, {"outliers", r.outliers},
                  {"face_contact", r.samples_face}, {"airborne", r.samples_airborne},
                  {"excluded_contact_changing", r.excluded_transition}, {"excluded_log_ends_or_gaps", r.excluded_motion},
                  {"excluded_spikes", r.excluded_spikes}, {"excluded_unlogged_couples", r.excluded_unlogged_couples},
                  {"fit_stride", r.fit_stride},
                  {"fitted", r.t_s.size()}};
  const auto tare = [](const estimation::IdentifySummary::Tare& t) {
    return nlohmann::json{{"applied", t.applied}, {"samples", t.samples},
                          {"offset_N", {num(t.offset_N.x()), num(t.offset_N.y()), num(t.offset_N.z())}},
                          {"noise_N", num(t.noise_N)}};
  };
  s["tare"] = {{"right", tare(r.tare_right)}, {"left", tare(r.tare_left)}};
  s["model"] = {{"dynamics", r.dynamics},
                {"orientation_noise_rad", num(r.orientation_noise_rad)},
                {"max_orientation_noise_rad", num(r.instruments ? options.max_orientation_noise_rad
                                                                : options.max_orientation_noise_plain_rad)},
                {"errors_in_variables", r.instruments ? "split-sample instruments (even / odd rows' pose fits): the log's "
                                                        "orientation noise is above max_orientation_noise_plain_rad"
                                                      : options.errors_in_variables
                                                            ? "none (plain least squares): the log's orientation noise is "
                                                              "below max_orientation_noise_plain_rad, where its bias is "
                                                              "under a quarter of sigma"
                                                            : "none (plain least squares): errors_in_variables off"},
                {"max_orientation_noise_plain_rad", num(options.max_orientation_noise_plain_rad)},
                {"motion_half_window_s", options.motion.half_window_s},
                {"rate_half_window_s", options.motion.rate_half_window_s}};
  s["fit"] = {{"chi2_per_dof", num(r.chi2_per_dof)},
              {"residual_lag1_autocorrelation", num(r.residual_lag1_autocorrelation)},
              {"autocorrelation_time_samples", num(r.autocorrelation_time)},
              {"sandwich_blocks", r.sandwich_blocks},
              {"block_s", options.block_s},
              {"sigma_inflation", num(r.sigma_inflation)},
              {"sigma_small_sample_factor", num(r.sigma_small_sample_factor)},
              {"sigma_rule", "the larger of the least-squares sigma inflated by the residuals' autocorrelation time and "
                             "the block sandwich over block_s blocks, times t_0.975(blocks - 1) / 1.96 (the sandwich is estimated "
                             "from that many blocks)"}};
  {
    nlohmann::json co = nlohmann::json::array();
    for (const auto& c : r.robust.contact_offsets)
      co.push_back({{"feature", c.feature}, {"samples", c.samples},
                    {"value_m", {num(c.value_m.x()), num(c.value_m.y()), num(c.value_m.z())}},
                    {"std_m", {num(c.std_m.x()), num(c.std_m.y()), num(c.std_m.z())}}});
    s["contact_offsets"] = co;
  }
  {
    const auto arr4 = [](const std::array<double, 4>& a) {
      return nlohmann::json{{"mass_kg", num(a[0])}, {"com_m", {num(a[1]), num(a[2]), num(a[3])}}};
    };
    nlohmann::json cp = {{"logged", r.hand_couples_logged}};
    if (!r.hand_couples_logged) {
      cp["samples_left_out"] = r.couples.samples_left_out;
      cp["excluded_samples"] = r.excluded_unlogged_couples;
      if (!r.couples.warning.empty()) {
        cp["sigma"] = arr4(r.couples.sigma);
        cp["sigma_if_logged"] = arr4(r.couples.sigma_if_logged);
      }
    }
    s["palm_couples"] = cp;
    nlohmann::json adv = nlohmann::json::array();
    for (const auto& a : r.advice)
      adv.push_back({{"addition", a.addition}, {"sigma_now", arr4(a.sigma_now)}, {"sigma_with_it", arr4(a.sigma)}});
    s["advice"] = adv;
    nlohmann::json w = nlohmann::json::array();
    if (!r.couples.warning.empty()) w.push_back(r.couples.warning);
    s["warnings"] = w;
  }
  s["noise_hand_force_N"] = r.noise_hand_force_N;
  if (r.floor_force_logged) s["noise_floor_force_N"] = r.noise_force_N;
  s["identifiability"] = {{"singular_values", r.singular_values},
                          {"null_space_dimension", r.null_space_dimension},
                          {"null_space", r.null_space_note},
                          {"floor_force_logged", r.floor_force_logged},
                          {"hand_couples_logged", r.hand_couples_logged},
                          {"contact_point_logged", r.contact_point_logged},
                          {"mass_prior", options.mass_prior ? nlohmann::json{options.mass_prior->mass_kg,
                                                                             options.mass_prior->sigma_kg}
                                                            : nlohmann::json(nullptr)},
                          {"hand_bias_estimated", options.estimate_hand_bias},
                          {"max_angular_acceleration_radps2", options.max_angular_acceleration_radps2}};
  s["timing_s"] = {{"select", r.timing.select_s}, {"closed_form", r.timing.closed_form_s},
                   {"robust", r.timing.robust_s}, {"covariance", r.timing.covariance_s}};
  s["solver"] = {{"iterations", r.iterations}, {"converged", r.converged}, {"message", r.solver_message},
                 {"loss", "Hampel spike filter, then IRLS: Huber (k = " + std::to_string(options.huber_k) +
                           "), then Tukey (c = " + std::to_string(options.tukey_c) + ") noise scales (MAD)"}};
  return s;
}

std::string identify_residuals_csv(const estimation::IdentifySummary& r) {
  std::string out = "t,object_contact,used,outlier,residual,residual_closed_form\n";
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    put(out, r.t_s[i]);
    out += ',';
    out += analysis::to_string(static_cast<analysis::ContactMode>(r.contact[i]));
    out += r.used[i] ? ",1," : ",0,";
    out += r.outlier[i] ? "1," : "0,";
    put(out, r.residual[i]);
    out += ',';
    put(out, r.residual_closed_form[i]);
    out += '\n';
  }
  return out;
}

Page identify_page(const models::Scenario& sc, const estimation::IdentifySummary& r, const nlohmann::json& summary) {
  Page page;
  page.title = "Object identification — " + sc.name;
  page.view = "identify";
  page.needs_3d = false;  // residual plots only
  page.data["summary"] = summary;
  const std::size_t n = r.t_s.size();
  std::vector<std::size_t> outliers;
  for (std::size_t i = 0; i < n; ++i)
    if (r.outlier[i]) outliers.push_back(i);
  // At most as many outliers as plotted samples, the largest residuals: a long log's
  // outliers (1 % of 7.2 M rows) would otherwise make the page tens of megabytes (issue 14).
  if (outliers.size() > kMaxPlotSamples) {
    std::nth_element(outliers.begin(), outliers.begin() + static_cast<std::ptrdiff_t>(kMaxPlotSamples), outliers.end(),
                     [&](std::size_t a, std::size_t b) { return r.residual[a] > r.residual[b]; });
    outliers.resize(kMaxPlotSamples);
    std::sort(outliers.begin(), outliers.end());
  }
  nlohmann::json t = nlohmann::json::array(), res = t, out = t, cf = t;
  for (const std::size_t i : plot_rows(n, kMaxPlotSamples, outliers)) {  // thinned, every outlier kept
    t.push_back(r.t_s[i]);
    res.push_back(num(r.residual[i]));
    cf.push_back(num(r.residual_closed_form[i]));
    out.push_back(r.outlier[i] ? num(r.residual[i]) : nlohmann::json(nullptr));
  }
  page.data["series"] = {{"t", t}, {"residual", res}, {"residual_closed_form", cf}, {"outlier", out}};
  return page;
}

}  // namespace pivotal::reports
