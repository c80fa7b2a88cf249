#include "pivotal/analysis/simulate_checks.h"
#include "pivotal/models/trace_schema.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace pivotal::analysis {

namespace {

// Where a point of the object (object frame) is on the floor at a row.
Eigen::Vector2d on_floor(const models::ObjectPoseColumns& pose, std::size_t i, const Eigen::Vector3d& p_O) {
  return (pose.p_WO(i) + pose.R_WO(i) * p_O).head<2>();
}

}  // namespace

SimulateFigures simulate_figures(const models::Scenario& sc, const models::Plan& plan, const models::Trace& t,
                                 const models::SimulationRecord& r, const MarginsSummary& m) {
  SimulateFigures f;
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
  const std::size_t i0 = static_cast<std::size_t>(std::lower_bound(ts.begin(), ts.end(), r.timeline.sequence_start_s) - ts.begin());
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
  namespace schema = models::trace_schema;
  if (i0 < n && t.has(schema::column("waist_x"))) {
    const auto& wx = t.column(schema::column("waist_x"));
    const auto& wy = t.column(schema::column("waist_y"));
    for (std::size_t i = i0; i < n; ++i) f.waist_shift_m = std::max(f.waist_shift_m, std::hypot(wx[i] - wx[i0], wy[i] - wy[i0]));
  }
  // The pivot vertex of each step, from the simulated pose, against where it was at the
  // step's start: where the box touches the floor there, its rounded corner's centre
  // (models::BoxObject::corner_radius_m), which stays over the contact while the box turns
  // about it; the sharp corner turns about that point (0.7 mm in a 15 deg rotation).
  if (has_pose) {
    f.vertex_drift_m.assign(n, std::numeric_limits<double>::quiet_NaN());
    for (const auto& st : plan.steps) {
      const Eigen::Vector3d v_O = models::vertex_position_O(sc.object, st.step.vertex);
      const Eigen::Vector3d c_O = models::corner_centre_O(sc.object, v_O.x() > 0 ? 1 : -1, v_O.y() > 0 ? 1 : -1, false);
      const auto at = [&](std::size_t i) { return on_floor(*pose, i, c_O); };
      const models::PlanTimeline tl = r.timeline;
      const double a = tl.run_time(st.t_start_s, true), b = tl.run_time(st.t_end_s, false);
      const std::size_t k0 = static_cast<std::size_t>(std::lower_bound(ts.begin(), ts.end(), a) - ts.begin());
      if (k0 >= n) break;
      const Eigen::Vector2d v0 = at(k0);
      for (std::size_t k = k0; k < n && ts[k] <= b; ++k) {
        const double d = (at(k) - v0).norm();
        f.vertex_drift_m[k] = d;
        if (d > f.max_vertex_slip_m) f.max_vertex_slip_m = d, f.slip_step = st.index, f.t_max_slip_s = ts[k];
        const double z = (pose->p_WO(k) + pose->R_WO(k) * v_O).z();  // the sharp corner's height
        if (z > f.max_vertex_lift_m) f.max_vertex_lift_m = z, f.lift_step = st.index, f.t_max_lift_s = ts[k];
      }
    }
  }
  using R = Check::Relation;
  f.checks.push_back(make_check("robot stays up", r.fell ? 1.0 : 0.0, R::AtMost, 0.0, "falls",
                                r.fell ? "the robot fell at t = " + std::to_string(r.fell_t_s) + " s: " + r.fell_reason
                                       : "no fall: base upright, soles on the floor, base where the controller holds it"));
  if (r.fell) f.checks.back().t_s = r.fell_t_s;
  f.checks.back().signal = "margin_m";
  f.checks.push_back(make_check("integration completed", r.failed ? 1.0 : 0.0, R::AtMost, 0.0, "failures",
                                r.failed ? r.failure : "the integrator reached the end of the sequence"));
  if (r.plant == "high-gain") {
    // The high-gain plant's joints follow their references whatever it takes: the torques
    // that took are the model's claim to check against what the motors can give.
    const models::ImpliedTorque* w = models::largest_effort_ratio(r.implied_torques);
    const double worst = w ? w->ratio() : 0.0, t_worst = w ? w->t_s : 0.0;
    const std::string joint = w ? w->joint : "no joint with an effort limit";
    f.checks.push_back(make_check("joint torques within the effort limits (high-gain plant)", worst, R::AtMost, 1.0,
                                  "of the limit",
                                  "the largest |torque| / effort limit the prescribed joint motion took: " + joint +
                                      " at t = " + std::to_string(t_worst) +
                                      " s (the URDF's limits; at the recorded samples, every control period)"));
    f.checks.back().t_s = t_worst;
    f.checks.back().signal = models::kTorqueEffortColumn;
  }
  const double err = (f.displacement_m - f.planned_displacement_m).norm();
  f.checks.push_back(make_check("object ends where planned", err, R::AtMost, kDisplacementTolerance_m, "m",
                                "|simulated - planned| CoM displacement on the floor"));
  for (std::size_t h = 0; h < 2; ++h)
    f.checks.push_back(make_check(std::string(h == 0 ? "right" : "left") + " hand keeps its grip", f.grip_min_N[h], R::AtLeast,
                                  kMinGrip_N, "N", "least normal force on its face during the sequence"));
  for (std::size_t h = 0; h < 2; ++h) f.checks[f.checks.size() - 2 + h].signal = h == 0 ? "grip_right_N" : "grip_left_N";
  // The floor's force on the object over the sequence, scanned once: whether it ever lets
  // go (the slip check's detail says so) and for how long (the next check).
  const bool has_floor_force = t.has(schema::column("fo_fz")) && i0 < n;
  bool lifted = false;
  if (has_floor_force) {
    const auto& fz = t.column(schema::column("fo_fz"));
    const double t_end = r.timeline.run_time(plan.duration_s, true);
    for (std::size_t i = i0; i < n && ts[i] <= t_end; ++i) {
      if (fz[i] > kLiftOff_N) continue;
      lifted = true;
      if (i == i0) continue;
      f.airborne_s += ts[i] - ts[i - 1];
      if (f.first_airborne_t_s < 0) f.first_airborne_t_s = ts[i];
    }
  }
  f.checks.push_back(make_check("object does not slip on the floor", f.max_vertex_slip_m, R::AtMost, kMaxVertexSlip_m, "m",
                                "largest drift of the pivot vertex during its step: step " + std::to_string(f.slip_step) +
                                    " at t = " + std::to_string(f.t_max_slip_s) + " s" +
                                    (lifted ? " (the box was lifted off the floor: see 'object stays on the floor'; a lifted box "
                                              "drifts without sliding)"
                                            : "")));
  f.checks.back().t_s = f.max_vertex_slip_m > 0 ? f.t_max_slip_s : std::numeric_limits<double>::quiet_NaN();
  f.checks.back().signal = "vertex_drift_m";
  if (has_floor_force)
    f.checks.push_back(make_check(
        "object stays on the floor", f.airborne_s, R::AtMost, kMaxAirborne_s, "s",
        std::string("time in the sequence with the floor's normal force on the object <= 0.5 N") +
            (f.first_airborne_t_s >= 0 ? ", first at t = " + std::to_string(f.first_airborne_t_s) + " s (the hands carry the box)" : "") +
            "; the pivot vertex rose at most " + std::to_string(f.max_vertex_lift_m * 1000) + " mm above the floor (step " +
            std::to_string(f.lift_step) + ", t = " + std::to_string(f.t_max_lift_s) + " s)"));
  // The margins' checks of the same trace, friction included: the same verdict as `pivotal
  // margins trace.csv` (the grip is judged once it presses, so the hands closing on the
  // faces before the sequence are not a slip).
  for (const Check& c : m.checks) {
    Check k = c;
    k.name = "margins: " + c.name;
    f.checks.push_back(k);
  }
  // The robot's steps.
  if (!r.foot_steps.empty() && has_pose) {
    SteppingFigures& sf = f.stepping;
    const bool soles = t.has(schema::column("lf_x")) && t.has(schema::column("rf_x")) && t.has(schema::column("lf_fz")) && t.has(schema::column("rf_fz"));
    for (const auto& fs : r.foot_steps) {
      SteppingFigures::Step st;
      st.foot = fs.foot;
      st.t_start_s = fs.t_start_s;
      st.t_end_s = fs.t_end_s;
      st.planned_m = (fs.to_W - fs.from_W).head<2>();
      if (soles) {
        const std::string p = fs.foot == "left" ? "lf_" : "rf_";
        const auto& x = t.column(p + "x");
        const auto& y = t.column(p + "y");
        const auto& fz = t.column(p + "fz");
        const std::size_t i0 = row_at(ts, fs.t_start_s), i1 = row_at(ts, fs.t_end_s);
        st.simulated_m = Eigen::Vector2d(x[i1] - x[i0], y[i1] - y[i0]);
        st.placement_error_m = (st.simulated_m - st.planned_m).norm();
        st.min_swing_fz_N = std::numeric_limits<double>::infinity();
        for (std::size_t i = row_at(ts, fs.t_start_s + 0.4 * (fs.t_end_s - fs.t_start_s)); i <= row_at(ts, fs.t_start_s + 0.6 * (fs.t_end_s - fs.t_start_s)); ++i)
          st.min_swing_fz_N = std::min(st.min_swing_fz_N, fz[i]);
      }
      sf.max_placement_error_m = std::max(sf.max_placement_error_m, st.placement_error_m);
      sf.steps.push_back(st);
    }
    // The hands on their faces over each pause.
    const models::PlanTimeline tl = r.timeline;
    for (std::size_t k = 0; k < tl.pauses.size(); ++k) {
      const double a = tl.pause_start_s(k), b = a + tl.pauses[k].duration_s;
      sf.time_stepping_s += tl.pauses[k].duration_s;
      const std::size_t i0 = row_at(ts, a), i1 = row_at(ts, b);
      for (std::size_t h = 0; h < 2; ++h)
        sf.hand_drift_on_face_m[h] = std::max(sf.hand_drift_on_face_m[h], hand_drift_on_face_m(t, *pose, h, i0, i1));
      for (std::size_t i = i0; i <= i1 && i < m.series.margin_m.size(); ++i)
        if (!std::isnan(m.series.margin_m[i]) && !(sf.min_margin_m <= m.series.margin_m[i])) sf.min_margin_m = m.series.margin_m[i];
    }
    f.checks.push_back(make_check("robot steps where it was sent", sf.max_placement_error_m, R::AtMost, kMaxFootPlacementError_m,
                                  "m",
                                  std::to_string(sf.steps.size()) +
                                      " foot steps; the largest |landed - commanded| sole displacement on the floor"));
    const double drift = std::max(sf.hand_drift_on_face_m[0], sf.hand_drift_on_face_m[1]);
    f.checks.push_back(make_check("hands stay on the object while stepping", drift, R::AtMost, kMaxHandDriftWhileStepping_m, "m",
                                  "the hands' largest drift on their faces (object frame) while the robot steps: right " +
                                      std::to_string(sf.hand_drift_on_face_m[0] * 1000) + " mm, left " +
                                      std::to_string(sf.hand_drift_on_face_m[1] * 1000) + " mm"));
  }
  f.paper = paper_figures(sc, plan, t, m, r.timeline);
  return f;
}

}  // namespace pivotal::analysis
