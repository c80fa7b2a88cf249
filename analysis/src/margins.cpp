#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/motion.h"

#include "pivotal/models/check_macros.h"
#include "pivotal/models/error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <optional>
#include <sstream>

#include "pivotal/models/error.h"

namespace pivotal::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void track(Extremum& e, double v, double t, std::size_t i) {
  if (std::isnan(v)) return;
  if (!e.valid() || v < e.value) {
    e.value = v;
    e.t_s = t;
    e.index = i;
  }
  if (v < 0.0 && !e.first_negative_t_s) {
    e.first_negative_t_s = t;
    e.first_negative_index = i;
  }
}

std::string at(const models::Trace& tr, double t, std::size_t i) {
  std::ostringstream s;
  s << "t = " << t << " s";
  // A trace read from a file names its line; one built in memory (a simulation before its
  // trace is written) has no file to name.
  if (!tr.source.empty()) s << " (" << tr.source << " line " << tr.line_of_row(i) << ")";
  return s.str();
}

Check extremum_check(const models::Trace& tr, const std::string& name, const Extremum& e, const char* unit,
                     const std::string& what) {
  std::string detail = what + "; minimum " + (e.valid() ? "at " + at(tr, e.t_s, e.index) : "undefined");
  if (e.first_negative_t_s) detail += "; first below zero at " + at(tr, *e.first_negative_t_s, e.first_negative_index);
  Check c = make_check(name, e.value, Check::Relation::AtLeast, 0.0, unit, detail);
  if (!e.valid()) c.passed = false;
  c.t_s = e.first_negative_t_s ? *e.first_negative_t_s : e.t_s;  // where it first failed, else the least
  return c;
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double median(std::vector<double>& v) {
  if (v.empty()) return kNaN;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// The object's equilibrium (eqs. 2-3): can the logged forces hold it? The larger of the
// two median residual shares against MarginsOptions::max_median_equilibrium_share. When
// neither residual is defined (no floor force and no pose logged) there is no check: the
// floor's reaction implied by eq. (2) balances any hand forces, and the summary says why
// (MarginsSummary::equilibrium_not_judged).
std::optional<Check> equilibrium_check(MarginsSummary& out, std::vector<double>& force_share, std::vector<double>& moment_share,
                        const MarginsOptions& opt) {
  out.force_residual_samples = force_share.size();
  out.moment_residual_samples = moment_share.size();
  out.median_force_residual_share = median(force_share);
  out.median_moment_residual_share = median(moment_share);
  const double f = out.median_force_residual_share, m = out.median_moment_residual_share;
  const double value = std::isnan(f) ? m : std::isnan(m) ? f : std::max(f, m);
  if (std::isnan(value)) {
    out.equilibrium_not_judged = out.has_pose ? "no floor force fo_* logged and the object never on a vertex or an edge"
                                              : "no floor force fo_* and no object pose logged: the floor's reaction "
                                                "implied by eq. (2) balances any hand forces";
    return std::nullopt;
  }
  std::string detail = "the median residual as a share of what it balances: eq. (2) |f_r + f_l + f_o + M g| / (M g) ";
  detail += std::isnan(f) ? std::string("not judged (no floor force fo_* logged)")
                          : num(f) + " over " + std::to_string(force_share.size()) + " samples";
  detail += "; eq. (3) about the floor contact / the weight's moment about it ";
  detail += std::isnan(m) ? std::string(out.has_pose ? "not judged (the object never on a vertex or an edge)"
                                                     : "not judged (no object pose logged)")
                          : num(m) + " over " + std::to_string(moment_share.size()) + " samples";
  Check c = make_check("object equilibrium: the logged forces hold the object", value, Check::Relation::AtMost,
                       opt.max_median_equilibrium_share, "", detail);
  c.signal = std::isnan(f) ? "moment_residual_Nm" : "force_residual_N";
  return c;
}

// A friction check: the time spent at (or outside) the cone, limit 0 s.
Check friction_check(const models::Trace& tr, const std::string& name, const FrictionVerdict& v,
                     const FrictionOptions& o, const std::string& what) {
  const std::string rule = "judged where f_n >= " + num(v.min_normal_N) + " N (" + std::to_string(v.judged_samples) +
                           " samples), and outside the cone wherever |f| >= " + num(o.min_measured_force_N) +
                           " N; at the cone: mu f_n - |f_t| <= max(" + num(o.at_cone_tolerance_N) + " N, " +
                           num(100.0 * o.at_cone_share) + " % of mu f_n) for >= " + num(o.min_duration_s) + " s; " + what;
  std::string detail;
  if (!v.intervals.empty()) {
    const ConeInterval first = v.intervals.front(), last = v.intervals.back(), longest = *v.longest();
    const std::string where = v.outside_samples == v.at_cone_samples ? "outside the friction cone"
                              : v.outside_samples                  ? "at or outside the friction cone (sliding)"
                                                                   : "at the friction cone (sliding)";
    detail = where + " for " + std::to_string(v.at_cone_samples) + " samples, from t = " +
             num(first.t_first_s) + " to " + num(last.t_last_s) + " s (" + std::to_string(v.intervals.size()) +
             (v.intervals.size() == 1 ? " interval" : " intervals") + "; longest " + num(longest.duration_s()) +
             " s, from t = " + num(longest.t_first_s) + " to " + num(longest.t_last_s) + " s); first at " +
             at(tr, first.t_first_s, first.first);
    if (v.outside_samples && v.outside_samples < v.at_cone_samples)
      detail += "; " + std::to_string(v.outside_samples) + " of them outside the cone by more than the tolerance";
  } else if (v.margin_samples == 0) {
    detail = "no margin at any sample (no contact, or its normal undetermined)";
  } else if (v.judged_samples == 0) {
    detail = "not judged: no sample carries f_n >= " + num(v.min_normal_N) + " N, and none is outside the cone";
  } else {
    detail = "inside the friction cone (sticking): no run at the cone lasts " + num(o.min_duration_s) +
             " s; least judged margin " + num(v.judged_margin.value) + " N at " +
             at(tr, v.judged_margin.t_s, v.judged_margin.index);
  }
  Check c = make_check(name, v.at_cone_s, Check::Relation::AtMost, 0.0, "s", detail + "; " + rule);
  // Decided by the intervals, not by their total (a one-sample run lasts 0 s), and no
  // margin at all is no verdict.
  c.passed = v.intervals.empty() && v.margin_samples > 0;
  if (!v.intervals.empty()) c.t_s = v.intervals.front().t_first_s;
  return c;
}

}  // namespace

std::string FrictionOptions::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(min_grip_normal_N)) return "friction.min_grip_normal_N must be positive and finite";
  if (!positive(min_floor_normal_N)) return "friction.min_floor_normal_N must be positive and finite";
  if (!positive(min_measured_force_N)) return "friction.min_measured_force_N must be positive and finite";
  if (!positive(at_cone_tolerance_N)) return "friction.at_cone_tolerance_N must be positive and finite";
  if (!(at_cone_share >= 0.0 && at_cone_share < 1.0)) return "friction.at_cone_share must be in [0, 1)";
  if (!(std::isfinite(min_duration_s) && min_duration_s >= 0.0)) return "friction.min_duration_s must be non-negative";
  return {};
}

std::string MarginsOptions::validate() const {
  if (const std::string e = statics.validate(); !e.empty()) return e;
  if (!(com_acceleration_half_window_s > 0.0 && std::isfinite(com_acceleration_half_window_s)))
    return "the CoM acceleration window must be positive";
  if (!(max_median_equilibrium_share > 0.0 && max_median_equilibrium_share < 1.0))
    return "the equilibrium check's limit must be a share between 0 and 1";
  if (!(min_equilibrium_lever_m > 0.0 && std::isfinite(min_equilibrium_lever_m)))
    return "the equilibrium check's least lever must be positive";
  return friction.validate();
}

std::optional<ConeInterval> FrictionVerdict::longest() const {
  if (intervals.empty()) return std::nullopt;
  return *std::max_element(intervals.begin(), intervals.end(),
                           [](const ConeInterval& a, const ConeInterval& b) { return a.duration_s() < b.duration_s(); });
}

FrictionVerdict friction_verdict(const std::vector<double>& t, const std::vector<double>& margin,
                                 const std::vector<double>& normal, const std::vector<double>& force, double mu,
                                 double min_normal_N, const FrictionOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("friction options", 0, 0, why);
  PIVOTAL_DEMAND(margin.size() == t.size() && normal.size() == t.size() && force.size() == t.size());
  FrictionVerdict v;
  v.mu = mu;
  v.min_normal_N = min_normal_N;
  std::optional<ConeInterval> run;
  std::size_t run_outside = 0;
  const auto close = [&] {
    if (run && run->duration_s() >= o.min_duration_s) {
      v.intervals.push_back(*run);
      v.at_cone_samples += run->last - run->first + 1;
      v.outside_samples += run_outside;
      v.at_cone_s += run->duration_s();
    }
    run.reset();
    run_outside = 0;
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double m = margin[i], fn = normal[i];
    bool at_cone = false, outside = false;
    if (!std::isnan(m)) {
      ++v.margin_samples;
      const double tol = std::max(o.at_cone_tolerance_N, o.at_cone_share * mu * std::max(fn, 0.0));
      const bool judged = fn >= min_normal_N;
      if (judged) {
        ++v.judged_samples;
        track(v.judged_margin, m, t[i], i);
      }
      outside = force[i] >= o.min_measured_force_N && m < -tol;
      at_cone = (judged && m <= tol) || outside;
    }
    if (!at_cone) {
      close();
      continue;
    }
    if (!run) run = ConeInterval{i, i, t[i], t[i]};
    run->last = i;
    run->t_last_s = t[i];
    if (outside) ++run_outside;
  }
  close();
  return v;
}

std::string_view to_string(Support s) {
  switch (s) {
    case Support::None: return "none";
    case Support::Left: return "left";
    case Support::Right: return "right";
    case Support::Double: return "double";
  }
  return "?";
}

std::vector<std::string> margins_required_columns() {
  std::vector<std::string> r;
  for (const auto* g : {&models::kHandPointColumns, &models::kHandForceColumns, &models::kRobotComColumns,
                        &models::kFootColumns})
    r.insert(r.end(), g->begin(), g->end());
  return r;
}

MarginsSummary compute_margins(const models::Trace& tr, const models::Scenario& sc, const MarginsOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError("margins options", 0, 0, why);
  models::check_positions(tr, models::position_columns());
  MarginsSummary out;
  out.has_pose = models::has_column_group(tr, models::kObjectPoseColumns, "object pose");
  out.has_floor_force = models::has_column_group(tr, models::kFloorForceColumns, "floor force");
  out.has_zmp = models::has_column_group(tr, models::kZmpColumns, "centre of pressure");
  out.has_angular_momentum = models::has_column_group(tr, models::kAngularMomentumColumns, "angular momentum");
  const std::size_t n = tr.rows();
  out.samples = n;
  // Every column once, outside the per-sample loop.
  const auto col = [&](const char* name) -> const double* { return tr.column(name).data(); };
  const auto& t = tr.column("t");
  const double *lfx = col("lf_x"), *lfy = col("lf_y"), *lfyaw = col("lf_yaw"), *rfx = col("rf_x"), *rfy = col("rf_y"),
               *rfyaw = col("rf_yaw");
  const double *rhx = col("rh_x"), *rhy = col("rh_y"), *rhz = col("rh_z"), *lhx = col("lh_x"), *lhy = col("lh_y"),
               *lhz = col("lh_z");
  const double *rhfx = col("rh_fx"), *rhfy = col("rh_fy"), *rhfz = col("rh_fz"), *lhfx = col("lh_fx"),
               *lhfy = col("lh_fy"), *lhfz = col("lh_fz");
  const double *comx = col("com_x"), *comy = col("com_y"), *comz = col("com_z");
  const double* zmp[2] = {out.has_zmp ? col("zmp_x") : nullptr, out.has_zmp ? col("zmp_y") : nullptr};
  const double* fo[3] = {nullptr, nullptr, nullptr};
  if (out.has_floor_force) {
    fo[0] = col("fo_fx");
    fo[1] = col("fo_fy");
    fo[2] = col("fo_fz");
  }
  std::optional<models::ObjectPoseColumns> pose;
  if (out.has_pose) pose.emplace(tr);
  const auto& lfc = tr.column("lf_contact");
  const auto& rfc = tr.column("rf_contact");
  for (std::size_t i = 0; i < n; ++i)
    for (const auto* c : {&lfc, &rfc})
      if ((*c)[i] != 0.0 && (*c)[i] != 1.0)
        throw InputError(tr.source, tr.line_of_row(i), 0,
                         std::string("column '") + (c == &lfc ? "lf_contact" : "rf_contact") +
                             "': expected 0 or 1, found " + std::to_string((*c)[i]));

  MarginsSeries& s = out.series;
  s.t_s = t;
  for (auto* v : {&s.margin_m, &s.widened_margin_m, &s.floor_margin_N, &s.floor_normal_N, &s.moment_residual_Nm,
                  &s.force_residual_N, &s.printed_eq3_residual_Nm, &s.tipping_margin_m, &s.grip_margin_N[0],
                  &s.grip_margin_N[1], &s.grip_normal_N[0], &s.grip_normal_N[1], &s.grip_force_N[0],
                  &s.grip_force_N[1], &s.floor_force_N})
    v->assign(n, kNaN);
  s.p_s.assign(n, Eigen::Vector2d::Constant(kNaN));
  s.p_s_printed = s.p_s;
  s.p_dyn = s.p_s;
  s.com_xy = s.p_s;
  s.cop = s.p_s;
  s.f_floor_N.assign(n, Eigen::Vector3d::Constant(kNaN));
  s.nearest_edge.assign(n, -1);
  s.support.assign(n, Support::None);
  s.contact.assign(n, ContactMode::Airborne);

  const double M_R = sc.robot.mass_kg, M = sc.object.mass_kg, g = opt.statics.gravity_mps2;
  const Eigen::Vector2d sole = sc.robot.sole_m;
  std::array<SolePlacement, 2> feet;  // left, right
  std::array<double, 8> cached_feet{};
  bool have_cache = false;
  Polygon poly;
  std::vector<Eigen::Vector2d> wide_points;
  double ss_cop = 0.0, ss_dyn = 0.0;
  std::size_t n_cop = 0, n_dyn = 0;
  std::vector<double> force_share, moment_share;  // the equilibrium residuals as shares (MarginsOptions)
  const PointAcceleration a_com =
      point_acceleration(t, tr.column("com_x"), tr.column("com_y"), tr.column("com_z"), opt.com_acceleration_half_window_s);
  // The robot's angular momentum about its CoM, when the log has it (a simulator does; a
  // robot's log rarely): its rate enters the dynamic balancing point.
  std::optional<PointAcceleration> L;
  if (out.has_angular_momentum)
    L = point_acceleration(t, tr.column("com_Lx"), tr.column("com_Ly"), tr.column("com_Lz"), opt.com_acceleration_half_window_s);
  // Every term of the dynamic balance at the same bandwidth: the CoM's acceleration and the
  // momentum's rate are known only as well as the +-w quadratic resolves them, so the hand
  // forces enter fitted by the same quadratic. Faster force ripple (a box chattering on
  // its corners, measured 3-9 N sample to sample at 200 Hz) is taken up by the arms'
  // inertia, which the window cannot see; unsmoothed it would move p_dyn by millimetres the
  // CoP never shows (rh_fz 5 N x 0.5 m / 570 N = 4 mm).
  const PointAcceleration f_right = point_acceleration(t, tr.column("rh_fx"), tr.column("rh_fy"), tr.column("rh_fz"),
                                                      opt.com_acceleration_half_window_s);
  const PointAcceleration f_left = point_acceleration(t, tr.column("lh_fx"), tr.column("lh_fy"), tr.column("lh_fz"),
                                                     opt.com_acceleration_half_window_s);

  for (std::size_t i = 0; i < n; ++i) {
    const std::array<double, 8> fk = {lfx[i], lfy[i], lfyaw[i], lfc[i], rfx[i], rfy[i], rfyaw[i], rfc[i]};
    if (!have_cache || fk != cached_feet) {  // the feet rarely move: reuse the hull while they stay
      feet[0] = {{fk[0], fk[1]}, fk[2], fk[3] == 1.0};
      feet[1] = {{fk[4], fk[5]}, fk[6], fk[7] == 1.0};
      poly = support_polygon(feet, sole);
      cached_feet = fk;
      have_cache = true;
    }
    s.support[i] = feet[0].in_contact ? (feet[1].in_contact ? Support::Double : Support::Left)
                                      : (feet[1].in_contact ? Support::Right : Support::None);
    const std::array<HandForce, 2> hands = {
        HandForce{{rhx[i], rhy[i], rhz[i]}, {rhfx[i], rhfy[i], rhfz[i]}},
        HandForce{{lhx[i], lhy[i], lhz[i]}, {lhfx[i], lhfy[i], lhfz[i]}}};
    const Eigen::Vector3d com(comx[i], comy[i], comz[i]);
    s.com_xy[i] = com.head<2>();
    const BalancePoint bp = static_balancing_point(com, M_R, hands, g);
    const BalancePoint printed = static_balancing_point_as_printed(com, M_R, hands, g);
    s.p_s_printed[i] = printed.p_W;
    if (out.has_zmp) s.cop[i] = {zmp[0][i], zmp[1][i]};

    bool outside = false;
    if (s.support[i] == Support::None) {
      ++out.samples_without_support;
      if (!out.first_without_support_t_s) {
        out.first_without_support_t_s = t[i];
        out.first_without_support_index = i;
      }
      outside = true;
    }
    if (!bp.valid) {
      ++out.samples_lifting_feet;
      outside = true;
    } else {
      s.p_s[i] = bp.p_W;
      if (printed.valid) {
        const double d = (printed.p_W - bp.p_W).norm();
        if (d > out.max_printed_ps_difference_m) {
          out.max_printed_ps_difference_m = d;
          out.t_max_printed_ps_difference_s = t[i];
        }
      }
      if (out.has_zmp) {
        const double d = (bp.p_W - s.cop[i]).norm();
        out.max_ps_minus_cop_m = std::isnan(out.max_ps_minus_cop_m) ? d : std::max(out.max_ps_minus_cop_m, d);
        ss_cop += d * d;
        ++n_cop;
      }
      if (a_com.valid[i] && (!L || L->valid[i]) && f_right.valid[i] && f_left.valid[i]) {
        const std::array<HandForce, 2> hands_w = {HandForce{{rhx[i], rhy[i], rhz[i]}, f_right.p[i]},
                                                  HandForce{{lhx[i], lhy[i], lhz[i]}, f_left.p[i]}};
        const BalancePoint dyn = dynamic_balancing_point(com, a_com.a[i], L ? L->v[i] : Eigen::Vector3d::Zero(), M_R, hands_w, g);
        if (dyn.valid) {
          s.p_dyn[i] = dyn.p_W;
          if (out.has_zmp) {
            const double d = (dyn.p_W - s.cop[i]).norm();
            out.max_pdyn_minus_cop_m = std::isnan(out.max_pdyn_minus_cop_m) ? d : std::max(out.max_pdyn_minus_cop_m, d);
            ss_dyn += d * d;
            ++n_dyn;
          }
        }
      }
      if (!poly.empty()) {
        const Margin m = signed_margin(poly, bp.p_W);
        s.margin_m[i] = m.signed_distance_m;
        s.nearest_edge[i] = m.nearest_edge;
        if (m.signed_distance_m < 0.0) outside = true;
        const double before = out.margin.value;
        track(out.margin, m.signed_distance_m, t[i], i);
        if (out.margin.value != before || out.worst_polygon.empty()) out.worst_polygon = poly;
      }
    }
    if (outside) ++out.samples_outside;

    std::optional<Eigen::Vector3d> f_floor;
    if (out.has_floor_force) f_floor = Eigen::Vector3d(fo[0][i], fo[1][i], fo[2][i]);
    if (out.has_pose) {
      const Eigen::Matrix3d R = pose->R_WO(i);
      const Eigen::Vector3d p = pose->p_WO(i);
      const ObjectStatics st = object_statics(sc, R, p, hands, f_floor, opt.statics);
      s.contact[i] = st.contact.mode;
      s.floor_margin_N[i] = st.floor_friction_margin_N;
      s.floor_normal_N[i] = st.floor_normal_N;
      s.f_floor_N[i] = st.f_floor_W;
      s.floor_force_N[i] = st.f_floor_W.norm();
      s.moment_residual_Nm[i] = st.moment_residual_Nm;
      s.force_residual_N[i] = st.force_residual_N;
      s.printed_eq3_residual_Nm[i] = st.printed_eq3_residual_Nm;
      s.tipping_margin_m[i] = st.tipping_margin_m;
      if (!std::isnan(st.force_residual_N)) force_share.push_back(st.force_residual_N / (M * g));
      if (!std::isnan(st.moment_residual_Nm))
        moment_share.push_back(st.moment_residual_Nm / std::max(st.weight_moment_Nm, M * g * opt.min_equilibrium_lever_m));
      for (int h = 0; h < 2; ++h) {
        s.grip_margin_N[h][i] = st.grip_friction_margin_N[static_cast<std::size_t>(h)];
        s.grip_normal_N[h][i] = st.grip_normal_N[static_cast<std::size_t>(h)];
      }
      // Widened support: soles and the object's floor contact, judged for the combined
      // CoM of robot and object (valid while the grip holds rigidly: both hands press).
      if (s.support[i] != Support::None && st.grip_normal_N[0] > 0.0 && st.grip_normal_N[1] > 0.0 &&
          st.contact.mode != ContactMode::Airborne) {
        // The hull of the soles' hull and the object's touching vertices.
        wide_points.assign(poly.vertices.begin(), poly.vertices.end());
        for (int v = 0; v < 4; ++v)
          if (st.contact.touching[static_cast<std::size_t>(v)])
            wide_points.push_back((p + R * models::vertex_position_O(sc.object, static_cast<models::Vertex>(v))).head<2>());
        const Polygon wide = convex_hull(wide_points);
        const Eigen::Vector2d p_g = (p + R * sc.object.p_OOcm_O).head<2>();
        const Eigen::Vector2d combined = (M_R * com.head<2>() + M * p_g) / (M_R + M);
        const double wm = signed_margin(wide, combined).signed_distance_m;
        s.widened_margin_m[i] = wm;
        track(out.widened_margin, wm, t[i], i);
        if (out.margin.index == i) out.worst_widened_polygon = wide;
      }
    } else {
      // No pose: the floor reaction implied by eq. (2), the grip normal along the hands' line.
      const Eigen::Vector3d f = f_floor ? *f_floor
                                        : Eigen::Vector3d(-(hands[0].f_W + hands[1].f_W + Eigen::Vector3d(0, 0, -M * g)));
      s.floor_normal_N[i] = f.z();
      s.f_floor_N[i] = f;
      s.floor_force_N[i] = f.norm();
      s.floor_margin_N[i] = friction_margin(f, Eigen::Vector3d::UnitZ(), sc.floor.friction);
      if (f_floor) {
        s.force_residual_N[i] = (*f_floor + hands[0].f_W + hands[1].f_W + Eigen::Vector3d(0, 0, -M * g)).norm();
        force_share.push_back(s.force_residual_N[i] / (M * g));
      }
      std::array<double, 2> normal{};
      const auto m = grip_friction_margins_without_pose(hands, sc.grasp.friction, &normal);
      for (int h = 0; h < 2; ++h) {
        s.grip_margin_N[h][i] = m[static_cast<std::size_t>(h)];
        s.grip_normal_N[h][i] = normal[static_cast<std::size_t>(h)];
      }
    }
    for (int h = 0; h < 2; ++h) s.grip_force_N[h][i] = hands[static_cast<std::size_t>(h)].f_W.norm();
    track(out.grip_right, s.grip_margin_N[0][i], t[i], i);
    track(out.grip_left, s.grip_margin_N[1][i], t[i], i);
    track(out.floor_friction, s.floor_margin_N[i], t[i], i);
    const auto maxin = [](double& acc, double v) {
      if (!std::isnan(v)) acc = std::isnan(acc) ? v : std::max(acc, v);
    };
    maxin(out.max_force_residual_N, s.force_residual_N[i]);
    maxin(out.max_moment_residual_Nm, s.moment_residual_Nm[i]);
    maxin(out.max_printed_eq3_residual_Nm, s.printed_eq3_residual_Nm[i]);
  }
  if (n_cop) out.rms_ps_minus_cop_m = std::sqrt(ss_cop / static_cast<double>(n_cop));
  if (n_dyn) out.rms_pdyn_minus_cop_m = std::sqrt(ss_dyn / static_cast<double>(n_dyn));

  // ---- checks ----
  {
    Check c = extremum_check(tr, "balance: static balancing point inside the support polygon", out.margin, "m",
                             "signed distance from p_s to the boundary of the soles' convex hull, positive inside");
    c.signal = "margin_m";
    if (out.samples_lifting_feet) {
      c.passed = false;
      c.detail += "; at " + std::to_string(out.samples_lifting_feet) +
                  " samples the hand forces would lift the robot (no balancing point)";
    }
    out.checks.push_back(c);
  }
  {
    std::string d = "samples at which neither sole is in contact";
    if (out.first_without_support_t_s)
      d += "; first at " + at(tr, *out.first_without_support_t_s, out.first_without_support_index);
    out.checks.push_back(make_check("support: a sole in contact at every sample",
                                    static_cast<double>(out.samples_without_support), Check::Relation::AtMost, 0.0,
                                    "samples", d));
  }
  if (auto c = equilibrium_check(out, force_share, moment_share, opt)) out.checks.push_back(*c);
  const FrictionOptions& fr = opt.friction;
  out.friction_options = fr;
  out.grip_right_cone = friction_verdict(t, s.grip_margin_N[0], s.grip_normal_N[0], s.grip_force_N[0], sc.grasp.friction,
                                         fr.min_grip_normal_N, fr);
  out.grip_left_cone = friction_verdict(t, s.grip_margin_N[1], s.grip_normal_N[1], s.grip_force_N[1], sc.grasp.friction,
                                        fr.min_grip_normal_N, fr);
  out.floor_cone = friction_verdict(t, s.floor_margin_N, s.floor_normal_N, s.floor_force_N, sc.floor.friction,
                                    fr.min_floor_normal_N, fr);
  const std::string grip_what = "the hand's force on its face, mu = " + num(sc.grasp.friction) +
                                (out.has_pose ? "" : ", normal along the hands' line: no pose logged");
  out.checks.push_back(friction_check(tr, "grip friction: right hand", out.grip_right_cone, fr, grip_what));
  out.checks.push_back(friction_check(tr, "grip friction: left hand", out.grip_left_cone, fr, grip_what));
  out.checks.push_back(friction_check(tr, "floor friction at the object's contact", out.floor_cone, fr,
                                      "the floor's reaction on the object, mu = " + num(sc.floor.friction) +
                                          (out.has_floor_force ? ", logged" : ", implied by eq. (2)")));
  return out;
}

}  // namespace pivotal::analysis
