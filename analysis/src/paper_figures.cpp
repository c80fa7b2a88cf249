#include "pivotal/analysis/paper_figures.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pivotal/models/phase.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double rotation_angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

}  // namespace

std::size_t row_at(const std::vector<double>& ts, double t) {
  const auto it = std::lower_bound(ts.begin(), ts.end(), t - 1e-9);
  return std::min<std::size_t>(static_cast<std::size_t>(it - ts.begin()), ts.size() - 1);
}

bool has_palm_frames(const models::Trace& t) {
  return models::has_column_group(t, models::trace_schema::kPalmFrames.columns, models::trace_schema::kPalmFrames.name);
}

double hand_drift_on_face_m(const models::Trace& t, const models::ObjectPoseColumns& pose, std::size_t hand, std::size_t from,
                            std::size_t to, const std::function<bool(std::size_t)>& counted, std::vector<double>* series) {
  const std::string p = std::string(hand == 0 ? "rh_" : "lh_") + (has_palm_frames(t) ? "palm_" : "");
  if (t.find(p + "x") < 0) return 0.0;
  const auto& x = t.column(p + "x");
  const auto& y = t.column(p + "y");
  const auto& z = t.column(p + "z");
  const auto in_O = [&](std::size_t i) -> Eigen::Vector3d {
    return pose.R_WO(i).transpose() * (Eigen::Vector3d(x[i], y[i], z[i]) - pose.p_WO(i));
  };
  const Eigen::Vector3d o0 = in_O(from);
  double worst = 0.0;
  for (std::size_t i = from; i <= to; ++i) {
    if (counted && !counted(i)) continue;
    const Eigen::Vector3d e = in_O(i) - o0;
    worst = std::max(worst, std::hypot(e.x(), e.z()));
    if (series && i < series->size()) (*series)[i] = std::hypot(e.x(), e.z());
  }
  return worst;
}

PaperFigures paper_figures(const models::Scenario& sc, const models::Plan& plan, const models::Trace& t,
                           const MarginsSummary& m, const models::PlanTimeline& tl) {
  const double seq0 = tl.sequence_start_s;
  PaperFigures f;
  f.grip_desired_N = sc.grasp.impedance.force_N;
  namespace schema = models::trace_schema;
  for (const char* c : {"t", "rh_x", "rh_y", "rh_z", "lh_x", "lh_y", "lh_z", "lf_x", "lf_y", "rf_x", "rf_y", "waist_x"})
    if (!t.has(schema::column(c))) {
      f.why_not = std::string("the trace has no ") + c + " column";
      return f;
    }
  if (t.rows() < 2 || !models::has_column_group(t, models::kObjectPoseColumns, "object pose") || plan.t_s.size() < 2) {
    f.why_not = "the trace has no object pose (or too few rows)";
    return f;
  }
  const std::size_t n = t.rows();
  const auto& ts = t.column("t");
  if (!(seq0 > ts.front() && seq0 < ts.back())) {
    f.why_not = "the sequence does not start inside the trace";
    return f;
  }
  f.valid = true;
  const models::ObjectPoseColumns pose(t);
  const Eigen::Vector3d c_O = sc.object.p_OOcm_O;
  const auto com = [&](std::size_t i) -> Eigen::Vector3d { return pose.p_WO(i) + pose.R_WO(i) * c_O; };
  const std::size_t i_seq = row_at(ts, seq0);
  const std::size_t i_end_plan = row_at(ts, tl.run_time(plan.duration_s, false));  // the plan's last motion ends
  const std::size_t i_after = row_at(ts, tl.run_time(plan.duration_s, true));      // and any step after it
  // A row of the sequence's motion: the plan's clock running (the robot not stepping).
  const auto in_sequence = [&](std::size_t i) { return i >= i_seq && i <= i_end_plan && tl.pause_at(ts[i]) < 0; };

  // ---- displacement, step by step ----
  DisplacementAttribution& d = f.displacement;
  d.simulated_m = (com(n - 1) - com(0)).head<2>();
  d.planned_m = plan.displacement_m;
  for (const models::PlannedStep& st : plan.steps) {
    StepAttribution a;
    a.step = st.index;
    a.type = std::string(models::to_string(st.step.type));
    const std::size_t i0 = row_at(ts, tl.run_time(st.t_start_s, true)), i1 = row_at(ts, tl.run_time(st.t_end_s, false));
    const Eigen::Vector3d v_O = models::vertex_position_O(sc.object, st.step.vertex);
    const Eigen::Matrix3d R0 = pose.R_WO(i0), R1 = pose.R_WO(i1);
    const Eigen::Vector3d c0 = com(i0), c1 = com(i1), v0 = pose.p_WO(i0) + R0 * v_O, v1 = pose.p_WO(i1) + R1 * v_O;
    const std::size_t k0 = st.first_sample, k1 = st.last_sample;
    const Eigen::Matrix3d P0 = plan.R_WO[k0], P1 = plan.R_WO[k1];
    const Eigen::Vector3d cp0 = plan.p_WOcm[k0], cp1 = plan.p_WOcm[k1], vp0 = plan.p_WO[k0] + P0 * v_O,
                          vp1 = plan.p_WO[k1] + P1 * v_O;
    const Eigen::Matrix3d Rk = R1 * R0.transpose(), Rp = P1 * P0.transpose();
    a.simulated_m = (c1 - c0).head<2>();
    a.planned_m = (cp1 - cp0).head<2>();
    a.rotation_m = ((Rk - Rp) * (c0 - v0)).head<2>();
    a.start_pose_m = ((Rp - Eigen::Matrix3d::Identity()) * ((c0 - v0) - (cp0 - vp0))).head<2>();
    a.vertex_m = ((v1 - v0) - (vp1 - vp0)).head<2>();
    a.rotation_deg = rotation_angle_deg(Rk);
    a.planned_rotation_deg = rotation_angle_deg(Rp);
    d.rotation_m += a.rotation_m;
    d.start_pose_m += a.start_pose_m;
    d.vertex_m += a.vertex_m;
    d.steps.push_back(a);
  }
  // Outside the steps: from the start to the sequence, while the robot steps, and from its
  // end on (the plan holds the object still there): all but the steps' own motion.
  d.outside_steps_m = d.simulated_m;
  for (const StepAttribution& a : d.steps) d.outside_steps_m -= a.simulated_m;
  d.unexplained_m = (d.simulated_m - d.planned_m) - (d.rotation_m + d.start_pose_m + d.vertex_m + d.outside_steps_m);
  // Each hand on its face: its largest drift from where it was at the sequence's start,
  // during the sequence.
  d.hand_slip_from_palm_frames = has_palm_frames(t);
  for (std::size_t h = 0; h < 2; ++h) {
    f.hand_drift_m[h].assign(n, std::numeric_limits<double>::quiet_NaN());
    d.hand_slip_on_face_m[h] = hand_drift_on_face_m(t, pose, h, i_seq, i_end_plan, in_sequence, &f.hand_drift_m[h]);
  }

  // ---- Fig. 8's series ----
  f.simulated_com_m.resize(n);
  f.planned_com_m.resize(n);
  f.simulated_yaw_deg.resize(n);
  f.planned_yaw_deg.resize(n);
  // Headings (the object's x axis on the floor), unwrapped, from where each started.
  const auto heading = [](const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI; };
  const auto unwrap = [](double prev, double now) { return prev + std::remainder(now - prev, 360.0); };
  const Eigen::Vector2d c_start = com(0).head<2>(), cp_start = plan.p_WOcm.front().head<2>();
  for (std::size_t i = 0; i < n; ++i) {
    f.simulated_com_m[i] = com(i).head<2>() - c_start;
    const double tau = std::clamp(tl.plan_time(ts[i]), 0.0, plan.t_s.back());
    std::size_t k = static_cast<std::size_t>(std::upper_bound(plan.t_s.begin(), plan.t_s.end(), tau) - plan.t_s.begin());
    k = std::clamp<std::size_t>(k, 1, plan.t_s.size() - 1);
    const double a = (tau - plan.t_s[k - 1]) / (plan.t_s[k] - plan.t_s[k - 1]);
    f.planned_com_m[i] = ((1 - a) * plan.p_WOcm[k - 1] + a * plan.p_WOcm[k]).head<2>() - cp_start;
    const double ys = heading(pose.R_WO(i)), yp = heading(a < 0.5 ? plan.R_WO[k - 1] : plan.R_WO[k]);
    f.simulated_yaw_deg[i] = i == 0 ? ys : unwrap(f.simulated_yaw_deg[i - 1], ys);
    f.planned_yaw_deg[i] = i == 0 ? yp : unwrap(f.planned_yaw_deg[i - 1], yp);
  }
  for (std::size_t i = n; i-- > 0;) {
    f.simulated_yaw_deg[i] -= f.simulated_yaw_deg[0];
    f.planned_yaw_deg[i] -= f.planned_yaw_deg[0];
  }

  // ---- grip ----
  for (std::size_t h = 0; h < 2; ++h) {
    const auto& g = m.series.grip_normal_N[h];
    double s = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0, after = 0;
    std::size_t ns = 0, nq = 0, na = 0;
    for (std::size_t i = 0; i < n && i < g.size(); ++i) {
      if (std::isnan(g[i])) continue;
      if (ts[i] >= seq0 - kSettledWindow_s && ts[i] < seq0) s += g[i], ++ns;
      if (in_sequence(i)) lo = std::min(lo, g[i]), hi = std::max(hi, g[i]), sum += g[i], ++nq;
      if (i > i_after) after += g[i], ++na;
    }
    f.grip.settled_N[h] = ns ? s / static_cast<double>(ns) : kNaN;
    f.grip.min_N[h] = nq ? lo : kNaN;
    f.grip.max_N[h] = nq ? hi : kNaN;
    f.grip.mean_N[h] = nq ? sum / static_cast<double>(nq) : kNaN;
    f.grip.after_N[h] = na ? after / static_cast<double>(na) : kNaN;
  }

  // ---- balance (Fig. 10) ----
  const auto& lfx = t.column(schema::column("lf_x"));
  const auto& rfx = t.column(schema::column("rf_x"));
  const auto& wx = t.column(schema::column("waist_x"));
  const auto centre_x = [&](std::size_t i) { return 0.5 * (lfx[i] + rfx[i]); };
  if (m.series.p_s.size() == n) {
    f.ps_x_at_start_m = m.series.p_s[i_seq].x() - centre_x(i_seq);
    f.ps_x_max_m = -std::numeric_limits<double>::infinity();
    double sum = 0;
    std::size_t k = 0;
    for (std::size_t i = i_seq; i <= i_end_plan; ++i) {
      if (!in_sequence(i)) continue;
      const double e = m.series.p_s[i].x() - centre_x(i);
      f.ps_x_max_m = std::max(f.ps_x_max_m, e);
      sum += e, ++k;
    }
    f.ps_x_mean_m = k ? sum / static_cast<double>(k) : kNaN;
  }
  // The waist relative to the soles' centre (the robot may have stepped since).
  for (std::size_t i = i_seq; i <= i_end_plan; ++i) {
    if (!in_sequence(i)) continue;
    const double e = (wx[i] - centre_x(i)) - (wx[i_seq] - centre_x(i_seq));
    if (std::abs(e) > std::abs(f.waist_shift_x_m)) f.waist_shift_x_m = e;
  }

  // ---- eqs. 4-5 against the simulated CoP ----
  if (m.series.cop.size() == n && m.series.p_s.size() == n && m.series.p_s_printed.size() == n) {
    double ssd = 0, ssp = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double dd = (m.series.p_s[i] - m.series.cop[i]).norm(), dp = (m.series.p_s_printed[i] - m.series.cop[i]).norm();
      if (ts[i] >= seq0 - kQuasiStaticWindow_s && ts[i] <= seq0) {
        f.quasi_static_derived_max_m = std::max(f.quasi_static_derived_max_m, dd);
        f.quasi_static_printed_max_m = std::max(f.quasi_static_printed_max_m, dp);
      }
      if (in_sequence(i)) ssd += dd * dd, ssp += dp * dp, ++k;
    }
    f.sequence_derived_rms_m = k ? std::sqrt(ssd / static_cast<double>(k)) : kNaN;
    f.sequence_printed_rms_m = k ? std::sqrt(ssp / static_cast<double>(k)) : kNaN;
  }
  if (t.has(models::kPhaseColumn) && m.series.cop.size() == n && m.series.p_dyn.size() == n) {
    const auto& ph = t.column(models::kPhaseColumn);
    for (int p = 0; p < static_cast<int>(models::kPhaseNames.size()); ++p) {
      PaperFigures::PhaseBalance b;
      b.phase = models::kPhaseNames[static_cast<std::size_t>(p)];
      double ss = 0, sd = 0;
      std::size_t nd = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (ph[i] != p || !m.series.p_s[i].allFinite()) continue;
        const double e = (m.series.p_s[i] - m.series.cop[i]).norm();
        ss += e * e, b.static_max_m = std::max(b.static_max_m, e), ++b.samples;
        if (m.series.p_dyn[i].allFinite()) {
          const double e2 = (m.series.p_dyn[i] - m.series.cop[i]).norm();
          sd += e2 * e2, b.dynamic_max_m = std::max(b.dynamic_max_m, e2), ++nd;
        }
      }
      if (!b.samples) continue;
      b.static_rms_m = std::sqrt(ss / static_cast<double>(b.samples));
      b.dynamic_rms_m = nd ? std::sqrt(sd / static_cast<double>(nd)) : kNaN;
      f.by_phase.push_back(b);
    }
  }
  return f;
}

}  // namespace pivotal::analysis
