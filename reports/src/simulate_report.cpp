#include "pivotal/reports/simulate_report.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pivotal/reports/margins_report.h"

namespace pivotal::reports {

nlohmann::json simulate_summary(const models::Scenario& sc, const sim::SimulationResult& r,
                                const analysis::MarginsSummary& m, const analysis::SimulateFigures& f, const nlohmann::json& inputs,
                                double wall_s) {
  nlohmann::json s = summary_base("simulate", sc.name, inputs, f.checks, wall_s);
  const auto pair = [](const std::array<double, 2>& a) { return nlohmann::json::array({json_number(a[0]), json_number(a[1])}); };
  s["object"] = {{"displacement_m", {f.displacement_m.x(), f.displacement_m.y()}},
                 {"planned_displacement_m", {f.planned_displacement_m.x(), f.planned_displacement_m.y()}},
                 {"max_vertex_slip_m", f.max_vertex_slip_m},
                 {"slip_step", f.slip_step},
                 {"t_max_slip_s", f.t_max_slip_s}};
  s["robot"] = {{"fell", r.fell}};
  if (r.fell) s["robot"]["fell_reason"] = r.fell_reason, s["robot"]["fell_t_s"] = r.fell_t_s;
  s["grasp"] = {{"force_N", {{"mean", pair(f.grip_mean_N)}, {"min", pair(f.grip_min_N)}, {"max", pair(f.grip_max_N)}}},
                {"sequence_start_s", r.grasp_start_s}};
  s["balance"] = {{"min_margin_m", json_number(m.margin.value)},
                  {"t_min_margin_s", json_number(m.margin.t_s)},
                  {"waist_shift_m", f.waist_shift_m},
                  {"max_ps_minus_cop_m", json_number(m.max_ps_minus_cop_m)},
                  {"rms_ps_minus_cop_m", json_number(m.rms_ps_minus_cop_m)}};
  s["equilibrium"] = {{"max_force_residual_N", json_number(m.max_force_residual_N)},
                      {"max_moment_residual_Nm", json_number(m.max_moment_residual_Nm)}};
  s["performance"] = {{"sim_s", r.sim_s},
                      {"wall_s", r.wall_s},
                      {"realtime_factor", json_number(r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0)},
                      {"integrator", std::string(models::to_string(sc.simulation.integrator))},
                      {"accuracy", sc.simulation.accuracy},
                      {"steps", r.steps},
                      {"rhs_evaluations", r.rhs_evaluations}};
  if (r.failed) s["numerical_failure"] = {{"what", r.failure}, {"t_s", r.failure_t_s}};
  // The pivot task's phases (approach, close, settle, sequence, hold): when each began.
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& [name, t] : r.phase_start_s) phases[name] = t;
  s["phases"] = phases;
  s["robot_profile"] = r.robot_profile;
  // Scenario keys the simulation does not honour yet (models::simulation_ignored_inputs).
  nlohmann::json ignored = nlohmann::json::array();
  for (const models::IgnoredInput& in : models::simulation_ignored_inputs(sc))
    ignored.push_back({{"key", in.key}, {"file", in.file}, {"line", in.line}, {"value", in.value}, {"why", in.why}});
  s["ignored_inputs"] = ignored;
  if (!r.warnings.empty()) s["warnings"] = r.warnings;
  return s;
}

Page simulate_page(const models::Scenario& sc, const sim::SimulationResult& r, const analysis::MarginsSummary& m,
                   const analysis::SimulateFigures& f, const nlohmann::json& summary) {
  // The margins view of the simulated trace (its own summary beside the simulation's).
  Page page = margins_page(sc, m, margins_summary(sc, m, summary["inputs"], 0.0));
  page.title = "Simulation — " + sc.name;
  page.view = "simulate";
  page.data["margins_summary"] = page.data["summary"];
  page.data["summary"] = summary;
  page.data["figures"] = {{"vertex_slip_step", f.slip_step}};
  // What the simulation knows besides: forces, the object's motion, the waist.
  const models::Trace& t = r.trace;
  const std::vector<std::size_t> rows = plot_rows(t.rows(), kMaxPlotSamples);
  nlohmann::json ts = nlohmann::json::object();
  const auto series = [&](const char* name, const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (std::size_t i : rows) a.push_back(json_number(v[i]));
    ts[name] = a;
  };
  for (const char* c : {"t", "lf_fz", "rf_fz", "waist_z", "waist_tilt_deg", "obj_x", "obj_y", "obj_z"}) series(c, t.column(c));
  series("grip_right_N", m.series.grip_normal_N[0]);
  series("grip_left_N", m.series.grip_normal_N[1]);
  series("floor_normal_N", m.series.floor_normal_N);
  page.data["sim_series"] = ts;
  return page;
}

}  // namespace pivotal::reports
