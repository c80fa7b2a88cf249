#include "pivotal/reports/simulate_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "pivotal/reports/margins_report.h"

namespace pivotal::reports {

namespace {

// Where a point of the object (object frame) is on the floor at a row.
Eigen::Vector2d on_floor(const models::ObjectPoseColumns& pose, std::size_t i, const Eigen::Vector3d& p_O) {
  return (pose.p_WO(i) + pose.R_WO(i) * p_O).head<2>();
}

}  // namespace

SimulateFigures simulate_figures(const models::Scenario& sc, const models::Plan& plan, const sim::SimulationResult& r,
                                 const analysis::MarginsSummary& m) {
  SimulateFigures f;
  const models::Trace& t = r.trace;
  f.planned_displacement_m = plan.displacement_m;
  const std::size_t n = t.rows();
  const bool has_pose = n > 0 && models::has_column_group(t, models::kObjectPoseColumns, "object pose");
  std::optional<models::ObjectPoseColumns> pose;
  if (has_pose) {
    pose.emplace(t);
    f.displacement_m = on_floor(*pose, n - 1, sc.object.p_OOcm_O) - on_floor(*pose, 0, sc.object.p_OOcm_O);
  }
  // The tracked sequence: from the plan's start on.
  const auto& ts = t.column("t");
  const std::size_t i0 = static_cast<std::size_t>(std::lower_bound(ts.begin(), ts.end(), r.grasp_start_s) - ts.begin());
  for (std::size_t h = 0; h < 2; ++h) {
    double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::size_t k = 0;
    for (std::size_t i = i0; i < n && i < m.series.grip_normal_N[h].size(); ++i) {
      const double v = m.series.grip_normal_N[h][i];
      if (std::isnan(v)) continue;
      sum += v, lo = std::min(lo, v), hi = std::max(hi, v), ++k;
    }
    f.grip_mean_N[h] = k ? sum / static_cast<double>(k) : std::numeric_limits<double>::quiet_NaN();
    f.grip_min_N[h] = k ? lo : std::numeric_limits<double>::quiet_NaN();
    f.grip_max_N[h] = k ? hi : std::numeric_limits<double>::quiet_NaN();
  }
  if (i0 < n && t.find("waist_x") >= 0) {
    const auto& wx = t.column("waist_x");
    const auto& wy = t.column("waist_y");
    for (std::size_t i = i0; i < n; ++i) f.waist_shift_m = std::max(f.waist_shift_m, std::hypot(wx[i] - wx[i0], wy[i] - wy[i0]));
  }
  // The pivot vertex of each step, from the simulated pose, against where it was at the
  // step's start.
  if (has_pose) {
    for (const auto& st : plan.steps) {
      const Eigen::Vector3d v_O = models::vertex_position_O(sc.object, st.step.vertex);
      const auto at = [&](std::size_t i) { return on_floor(*pose, i, v_O); };
      const double a = r.grasp_start_s + st.t_start_s, b = r.grasp_start_s + st.t_end_s;
      const std::size_t k0 = static_cast<std::size_t>(std::lower_bound(ts.begin(), ts.end(), a) - ts.begin());
      if (k0 >= n) break;
      const Eigen::Vector2d v0 = at(k0);
      for (std::size_t k = k0; k < n && ts[k] <= b; ++k) {
        const double d = (at(k) - v0).norm();
        if (d > f.max_vertex_slip_m) f.max_vertex_slip_m = d, f.slip_step = st.index, f.t_max_slip_s = ts[k];
      }
    }
  }
  using R = Check::Relation;
  f.checks.push_back(make_check("robot stays up", r.fell ? 1.0 : 0.0, R::AtMost, 0.0, "falls",
                                r.fell ? "the robot fell at t = " + std::to_string(r.fell_t_s) + " s: " + r.fell_reason
                                       : "no fall: base upright, soles on the floor, base where the controller holds it"));
  f.checks.push_back(make_check("integration completed", r.failed ? 1.0 : 0.0, R::AtMost, 0.0, "failures",
                                r.failed ? r.failure : "the integrator reached the end of the sequence"));
  const double err = (f.displacement_m - f.planned_displacement_m).norm();
  f.checks.push_back(make_check("object ends where planned", err, R::AtMost, kDisplacementTolerance_m, "m",
                                "|simulated - planned| CoM displacement on the floor"));
  for (std::size_t h = 0; h < 2; ++h)
    f.checks.push_back(make_check(std::string(h == 0 ? "right" : "left") + " hand keeps its grip", f.grip_min_N[h], R::AtLeast,
                                  kMinGrip_N, "N", "least normal force on its face during the sequence"));
  f.checks.push_back(make_check("object does not slip on the floor", f.max_vertex_slip_m, R::AtMost, kMaxVertexSlip_m, "m",
                                "largest drift of the pivot vertex during its step: step " + std::to_string(f.slip_step) +
                                    " at t = " + std::to_string(f.t_max_slip_s) + " s"));
  // The margins' checks of the same trace, friction included: the same verdict as `pivotal
  // margins trace.csv` (the grip is judged once it presses, so the hands closing on the
  // faces before the sequence are not a slip).
  for (const Check& c : m.checks) {
    Check k = c;
    k.name = "margins: " + c.name;
    f.checks.push_back(k);
  }
  return f;
}

nlohmann::json simulate_summary(const models::Scenario& sc, const sim::SimulationResult& r,
                                const analysis::MarginsSummary& m, const SimulateFigures& f, const nlohmann::json& inputs,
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
                   const SimulateFigures& f, const nlohmann::json& summary) {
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
