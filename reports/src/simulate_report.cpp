#include "pivotal/reports/simulate_report.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pivotal/models/reference.h"
#include "pivotal/reports/margins_report.h"
#include "replay.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::reports {

namespace {

nlohmann::json xy(const Eigen::Vector2d& v) { return nlohmann::json::array({json_number(v.x()), json_number(v.y())}); }
nlohmann::json both(const std::array<double, 2>& a) { return nlohmann::json::array({json_number(a[0]), json_number(a[1])}); }

}  // namespace

// summary.json "paper": each of the paper's figures beside the simulation's, with the
// definition used (analysis/paper_figures.h).
nlohmann::json paper_block(const analysis::PaperFigures& p, bool balance_in_loop, const analysis::SteppingFigures& st) {
  if (!p.valid) return {{"why_not", p.why_not}};
  nlohmann::json j;
  const auto& d = p.displacement;
  j["displacement_x_m"] = {
      {"paper_simulated", models::paper_figure("displacement_x_simulated")},
      {"paper_hardware", models::paper_figure("displacement_x_hardware")},
      {"planned", json_number(d.planned_m.x())},
      {"simulated", json_number(d.simulated_m.x())},
      {"definition", "the object's CoM on the floor, x, end of the run minus its start (the paper: Fig. 8, 'displaced by "
                     "0.073 m in the x direction'; HRP-2: 'around 0.06 m')"}};
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& a : d.steps)
    steps.push_back({{"step", a.step},
                     {"type", a.type},
                     {"simulated_m", xy(a.simulated_m)},
                     {"planned_m", xy(a.planned_m)},
                     {"rotation_m", xy(a.rotation_m)},
                     {"start_pose_m", xy(a.start_pose_m)},
                     {"vertex_on_floor_m", xy(a.vertex_m)},
                     {"rotation_deg", json_number(a.rotation_deg)},
                     {"planned_rotation_deg", json_number(a.planned_rotation_deg)}});
  j["displacement_attribution_m"] = {
      {"difference", xy(d.simulated_m - d.planned_m)},
      {"rotation", xy(d.rotation_m)},
      {"start_pose", xy(d.start_pose_m)},
      {"vertex_on_floor", xy(d.vertex_m)},
      {"outside_steps", xy(d.outside_steps_m)},
      {"unexplained", xy(d.unexplained_m)},
      {"hand_slip_on_face_m", both(d.hand_slip_on_face_m)},
      {"hand_slip_measured_on", d.hand_slip_from_palm_frames ? "the palm frames (rh_palm_*, lh_palm_*)"
                                                             : "the hands' centres of pressure (no palm frames in the trace)"},
      {"steps", steps},
      {"definition",
       "simulated minus planned CoM displacement on the floor [x, y], taken apart per step by the rigid-body identity "
       "c_end - c_start = (R - I)(c - v)_start + (v_end - v_start) about the step's pivot vertex v: rotation = (R - R_plan)(c - v)_start "
       "(the hands turned the box by other angles: their slip on the faces, hand_slip_on_face_m [right, left], and the grip's "
       "compliance), start_pose = (R_plan - I)((c - v)_start - (c - v)_plan,start) (what earlier steps left), vertex_on_floor = the "
       "vertex's drift on the floor against the plan's, outside_steps = the motion while closing, settling and holding; "
       "unexplained = difference - their sum (the plan's and the trace's sampling)"}};
  j["grip_N"] = {{"paper", "both contact forces stabilise around f_d at the beginning of the manipulation and decrease during it (Fig. 9)"},
                 {"desired", p.grip_desired_N},
                 {"settled", both(p.grip.settled_N)},
                 {"min_during", both(p.grip.min_N)},
                 {"max_during", both(p.grip.max_N)},
                 {"mean_during", both(p.grip.mean_N)},
                 {"after", both(p.grip.after_N)},
                 {"definition", "each hand's normal force on its face [right, left]: settled = mean over the 0.5 s before the "
                                "sequence; min/max/mean during the sequence; after = mean over the hold"}};
  j["waist_shift_x_m"] = {{"paper", models::paper_figure("waist_shift_x")},
                          {"simulated", json_number(p.waist_shift_x_m)},
                          {"balance_in_loop", balance_in_loop},
                          {"definition", "the waist's x, its largest excursion (signed) during the sequence from where it was at "
                                         "the sequence's start (the paper: Fig. 10, with its balance control)"}};
  j["balancing_point_x_m"] = {
      {"paper", "with balance, p_s is kept at the centre of the feet; without, x_s 'would keep increasing' as the arms extend (Fig. 10)"},
      {"at_start", json_number(p.ps_x_at_start_m)},
      {"max_during", json_number(p.ps_x_max_m)},
      {"mean_during", json_number(p.ps_x_mean_m)},
      {"balance_in_loop", balance_in_loop},
      {"definition", "x_s (derived eqs. 4-5, from the simulated hand forces and CoM) minus the soles' centre, at the sequence's "
                     "start and over it"}};
  j["eqs_4_5_against_cop_m"] = {
      {"quasi_static_derived_max", json_number(p.quasi_static_derived_max_m)},
      {"quasi_static_printed_max", json_number(p.quasi_static_printed_max_m)},
      {"sequence_derived_rms", json_number(p.sequence_derived_rms_m)},
      {"sequence_printed_rms", json_number(p.sequence_printed_rms_m)},
      {"definition", "|p_s - CoP of the simulated sole forces|: largest over the last 0.9 s before the sequence (quasi-static), "
                     "rms over the sequence; derived form and the paper's as printed (opposite sign on the f^z term)"}};
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& b : p.by_phase)
    phases[b.phase] = {{"samples", b.samples},
                       {"static_rms", json_number(b.static_rms_m)},
                       {"static_max", json_number(b.static_max_m)},
                       {"dynamic_rms", json_number(b.dynamic_rms_m)},
                       {"dynamic_max", json_number(b.dynamic_max_m)}};
  j["balancing_point_against_cop_by_phase_m"] = {
      {"phases", phases},
      {"definition", "|p - CoP of the simulated sole forces| per phase of the trace's phase column: p the static balancing point "
                     "(derived eqs. 4-5) and the dynamic one (the same balance with the robot CoM's acceleration and the rate "
                     "of its angular momentum about the CoM, each from a local quadratic over +-50 ms)"}};
  if (st.steps.empty())
    j["stepping"] = {{"paper_step_m", models::paper_scenario().pivot.step_threshold_m},
                     {"simulated", nullptr},
                     {"why", "the robot did not step (pivot.stepping false, or the object never moved D)"}};
  else {
    nlohmann::json lengths = nlohmann::json::array();
    for (const auto& s : st.steps) lengths.push_back(json_number(s.simulated_m.norm()));
    j["stepping"] = {{"paper_step_m", models::paper_scenario().pivot.step_threshold_m},
                     {"simulated_steps_m", lengths},
                     {"hand_drift_on_face_m", both(st.hand_drift_on_face_m)},
                     {"definition", "each foot step's sole displacement on the floor (the paper: 'steps forward by 50 mm using "
                                    "alternative foot movements, by keeping the hand on the object', Fig. 11); the hands' "
                                    "largest drift on their faces while stepping [right, left]"}};
  }
  return j;
}

nlohmann::json stepping_block(const analysis::SteppingFigures& st) {
  if (st.steps.empty()) return nullptr;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : st.steps)
    steps.push_back({{"foot", s.foot},
                     {"t_start_s", s.t_start_s},
                     {"t_end_s", s.t_end_s},
                     {"planned_m", xy(s.planned_m)},
                     {"simulated_m", xy(s.simulated_m)},
                     {"placement_error_m", json_number(s.placement_error_m)},
                     {"min_swing_fz_N", json_number(s.min_swing_fz_N)}});
  return {{"steps", steps},
          {"count", st.steps.size()},
          {"time_stepping_s", st.time_stepping_s},
          {"max_placement_error_m", json_number(st.max_placement_error_m)},
          {"hand_drift_on_face_m", both(st.hand_drift_on_face_m)},
          {"min_margin_m", json_number(st.min_margin_m)}};
}

// What the joints were in this simulation (models::PlantKind), said where a reader of the
// figures cannot miss it: the high-gain plant is a different model of the robot.
nlohmann::json plant_block(const models::SimulationResult& r) {
  nlohmann::json j = {{"model", r.plant}};
  if (r.plant != "high-gain") {
    j["description"] = "each joint driven by its position servo's torque (PD with gravity feed-forward, saturated at the "
                       "URDF's effort limit): the joints give under load";
    return j;
  }
  j["description"] = "each joint follows its servo's reference exactly (prescribed motion); no joint compliance and no "
                     "effort limit in the dynamics: only the base, the object and the contacts are dynamic; the torques the "
                     "motion took are reported per joint, against the URDF's effort limits";
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& it : r.implied_torques)
    joints.push_back({{"joint", it.joint},
                      {"max_abs_Nm", json_number(it.max_abs_Nm)},
                      {"at_max_Nm", json_number(it.at_max_Nm)},
                      {"t_s", it.t_s},
                      {"effort_Nm", it.effort_Nm > 0 ? nlohmann::json(it.effort_Nm) : nlohmann::json(nullptr)},
                      {"ratio", it.effort_Nm > 0 ? json_number(it.ratio()) : nlohmann::json(nullptr)}});
  j["implied_torques"] = joints;
  const models::ImpliedTorque* worst = models::largest_effort_ratio(r.implied_torques);
  j["max_torque_effort_ratio"] = json_number(worst ? worst->ratio() : 0.0);
  j["max_torque_effort_joint"] = worst ? worst->joint : std::string();
  return j;
}

nlohmann::json simulate_summary(const models::Scenario& sc, const models::SimulationResult& r,
                                const analysis::MarginsSummary& m, const analysis::SimulateFigures& f, const nlohmann::json& inputs,
                                double wall_s) {
  nlohmann::json s = summary_base("simulate", sc.name, inputs, f.checks, wall_s);
  const auto pair = [](const std::array<double, 2>& a) { return nlohmann::json::array({json_number(a[0]), json_number(a[1])}); };
  s["object"] = {{"displacement_m", {f.displacement_m.x(), f.displacement_m.y()}},
                 {"planned_displacement_m", {f.planned_displacement_m.x(), f.planned_displacement_m.y()}},
                 {"max_vertex_slip_m", f.max_vertex_slip_m},
                 {"slip_step", f.slip_step},
                 {"t_max_slip_s", f.t_max_slip_s},
                 {"max_vertex_lift_m", f.max_vertex_lift_m},
                 {"lift_step", f.lift_step},
                 {"t_max_lift_s", f.t_max_lift_s},
                 {"airborne_s", f.airborne_s}};
  s["robot"] = {{"fell", r.fell}};
  if (r.fell) s["robot"]["fell_reason"] = r.fell_reason, s["robot"]["fell_t_s"] = r.fell_t_s;
  s["grasp"] = {{"force_N", {{"mean", pair(f.grip_mean_N)}, {"min", pair(f.grip_min_N)}, {"max", pair(f.grip_max_N)}}},
                {"sequence_start_s", r.timeline.sequence_start_s}};
  s["balance"] = {{"min_margin_m", json_number(m.margin.value)},
                  {"t_min_margin_s", json_number(m.margin.t_s)},
                  {"waist_shift_m", f.waist_shift_m},
                  {"max_ps_minus_cop_m", json_number(m.max_ps_minus_cop_m)},
                  {"rms_ps_minus_cop_m", json_number(m.rms_ps_minus_cop_m)},
                  {"max_dynamic_minus_cop_m", json_number(m.max_pdyn_minus_cop_m)},
                  {"rms_dynamic_minus_cop_m", json_number(m.rms_pdyn_minus_cop_m)}};
  s["equilibrium"] = {{"max_force_residual_N", json_number(m.max_force_residual_N)},
                      {"max_moment_residual_Nm", json_number(m.max_moment_residual_Nm)},
                      {"median_force_residual_share", json_number(m.median_force_residual_share)},
                      {"median_moment_residual_share", json_number(m.median_moment_residual_share)}};
  s["performance"] = {{"sim_s", r.sim_s},
                      {"wall_s", r.wall_s},
                      {"realtime_factor", json_number(r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0)},
                      {"integrator", r.integrator.empty() ? std::string(models::to_string(sc.simulation.integrator)) : r.integrator},
                      {"accuracy", r.accuracy > 0 ? r.accuracy : sc.simulation.accuracy},
                      {"steps", r.steps},
                      {"rhs_evaluations", r.rhs_evaluations},
                      {"jacobian_evaluations", r.jacobian_evaluations},
                      {"linear_setups", r.linear_setups},
                      {"steps_per_simulated_s", json_number(r.sim_s > 0 ? static_cast<double>(r.steps) / r.sim_s : 0.0)},
                      {"rhs_evaluations_per_step",
                       json_number(r.steps > 0 ? static_cast<double>(r.rhs_evaluations) / static_cast<double>(r.steps) : 0.0)}};
  {
    nlohmann::json w = nlohmann::json::object();
    for (const auto& [name, wall] : r.phase_wall_s) w[name] = wall;
    s["performance"]["wall_s_by_phase"] = w;
  }
  if (r.failed) s["numerical_failure"] = {{"what", r.failure}, {"t_s", r.failure_t_s}};
  // The pivot task's phases (approach, close, settle, sequence, hold): when each began.
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& [name, t] : r.phase_start_s) phases[name] = t;
  s["phases"] = phases;
  s["robot_profile"] = r.robot_profile;
  s["plant"] = plant_block(r);
  // Scenario keys the simulation does not honour yet (models::simulation_ignored_inputs).
  nlohmann::json ignored = nlohmann::json::array();
  for (const models::IgnoredInput& in : models::simulation_ignored_inputs(sc))
    ignored.push_back({{"key", in.key}, {"file", in.file}, {"line", in.line}, {"value", in.value}, {"why", in.why}});
  s["ignored_inputs"] = ignored;
  if (!r.warnings.empty()) s["warnings"] = r.warnings;
  s["stepping"] = stepping_block(f.stepping);
  s["paper"] = paper_block(f.paper, r.balance_in_loop, f.stepping);
  return s;
}

Page simulate_page(const models::Scenario& sc, const models::Plan& plan, const models::SimulationResult& r,
                   const analysis::MarginsSummary& m, const analysis::SimulateFigures& f, const nlohmann::json& summary) {
  // The margins view of the simulated trace (its own summary beside the simulation's).
  Page page = margins_page(sc, m, margins_summary(sc, m, summary["inputs"], 0.0), &r.trace);
  // The bands on every time axis: the phases, the plan's steps (in the run's time: the
  // plan's clock stops while the robot steps) and the foot steps.
  {
    nlohmann::json& marks = page.data["marks"];
    const models::PlanTimeline& tl = r.timeline;
    for (const auto& st : plan.steps)
      marks.push_back({{"kind", "step"},
                       {"label", "step " + std::to_string(st.index) + " " + std::string(models::to_string(st.step.type)) + " " +
                                     std::string(models::to_string(st.step.vertex))},
                       {"t_start_s", tl.run_time(st.t_start_s, true)},
                       {"t_end_s", tl.run_time(st.t_end_s, false)}});
    for (const auto& fs : r.foot_steps)
      marks.push_back({{"kind", "foot_step"}, {"label", fs.foot + " foot"}, {"t_start_s", fs.t_start_s}, {"t_end_s", fs.t_end_s}});
  }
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
  for (const char* c : {"t", "lf_fz", "rf_fz", "waist_z", "waist_tilt_deg", "obj_x", "obj_y", "obj_z"})
    series(c, t.column(models::trace_schema::column(c)));
  series("grip_right_N", m.series.grip_normal_N[0]);
  series("grip_left_N", m.series.grip_normal_N[1]);
  {  // the tangential part of each hand's force on its face: sqrt(|f|^2 - f_n^2)
    for (std::size_t h = 0; h < 2; ++h) {
      std::vector<double> ft(t.rows(), std::numeric_limits<double>::quiet_NaN());
      for (std::size_t i = 0; i < t.rows() && i < m.series.grip_force_N[h].size(); ++i) {
        const double a = m.series.grip_force_N[h][i], b = m.series.grip_normal_N[h][i];
        if (std::isfinite(a) && std::isfinite(b)) ft[i] = std::sqrt(std::max(0.0, a * a - b * b));
      }
      series(h == 0 ? "grip_right_tangential_N" : "grip_left_tangential_N", ft);
    }
  }
  series("floor_normal_N", m.series.floor_normal_N);
  // The high-gain plant: the largest |implied joint torque| / effort limit at each sample.
  if (t.has(models::kTorqueEffortColumn)) series(models::kTorqueEffortColumn.c_str(), t.column(models::kTorqueEffortColumn));
  if (f.vertex_drift_m.size() == t.rows()) series("vertex_drift_m", f.vertex_drift_m);
  if (t.has(models::kZmpColumns[0])) series("cop_x", t.column(models::kZmpColumns[0])), series("cop_y", t.column(models::kZmpColumns[1]));
  // Figs. 8 and 10's analogues: the object's CoM displacement, simulated and planned; p_s
  // and the robot's CoM along x with the soles' front and back.
  if (f.paper.valid) {
    std::vector<double> sx, sy, px, py;
    for (std::size_t i = 0; i < t.rows(); ++i) {
      sx.push_back(f.paper.simulated_com_m[i].x()), sy.push_back(f.paper.simulated_com_m[i].y());
      px.push_back(f.paper.planned_com_m[i].x()), py.push_back(f.paper.planned_com_m[i].y());
    }
    series("obj_com_dx", sx);
    series("obj_com_dy", sy);
    series("plan_com_dx", px);
    series("plan_com_dy", py);
    series("obj_yaw_deg", f.paper.simulated_yaw_deg);
    if (f.paper.hand_drift_m[0].size() == t.rows()) series("hand_drift_right_m", f.paper.hand_drift_m[0]);
    if (f.paper.hand_drift_m[1].size() == t.rows()) series("hand_drift_left_m", f.paper.hand_drift_m[1]);
    series("plan_yaw_deg", f.paper.planned_yaw_deg);
  }
  if (m.series.p_s.size() == t.rows()) {
    std::vector<double> psx;
    for (std::size_t i = 0; i < t.rows(); ++i) psx.push_back(m.series.p_s[i].x());
    series("ps_x", psx);
    series("com_x", t.column(models::kRobotComColumns[0]));
    // The support polygon's front and back, as the margins computed it.
    series("sole_front_x", m.series.support_front_x_m);
    series("sole_back_x", m.series.support_back_x_m);
  }
  page.data["sim_series"] = ts;
  return page;
}

}  // namespace pivotal::reports
