#include "pivotal/analysis/margins.h"
#include "pivotal/analysis/motion.h"

#include "pivotal/models/check_macros.h"
#include "pivotal/models/trace_schema.h"
#include "pivotal/models/trace_segments.h"
#include "pivotal/models/error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <deque>
#include <cassert>
#include <cmath>
#include <optional>
#include <sstream>

#include "pivotal/models/error.h"

namespace pivotal::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// ShareMedian's bins: 0.1 % wide from 1e-9 (a residual at rounding) to 1e3 (a thousand
// times what it balances), 27,600 bins.
constexpr double kHistLo = 1e-9, kHistHi = 1e3, kHistRatio = 1.001;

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

// A sample's time and, for a trace read from a file, its line (the header is line 1; the
// rows are contiguous); one built in memory (a simulation before its trace is written)
// has no file to name.
std::string at(const std::string& source, double t, std::size_t i) {
  std::ostringstream s;
  s << "t = " << t << " s";
  if (!source.empty()) s << " (" << source << " line " << i + 2 << ")";
  return s.str();
}

Check extremum_check(const std::string& tr, const std::string& name, const Extremum& e, const char* unit,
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

// The object's equilibrium (eqs. 2-3): can the logged forces hold it? The larger of the
// two median residual shares against MarginsOptions::max_median_equilibrium_share. When
// neither residual is defined (no floor force and no pose logged) there is no check: the
// floor's reaction implied by eq. (2) balances any hand forces, and the summary says why
// (MarginsSummary::equilibrium_not_judged).
std::optional<Check> equilibrium_check(MarginsSummary& out, const ShareMedian& force_share, const ShareMedian& moment_share,
                                       const MarginsOptions& opt) {
  out.force_residual_samples = force_share.count();
  out.moment_residual_samples = moment_share.count();
  out.median_force_residual_share = force_share.median();
  out.median_moment_residual_share = moment_share.median();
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
                          : num(f) + " over " + std::to_string(force_share.count()) + " samples";
  detail += "; eq. (3) about the floor contact / the weight's moment about it ";
  detail += std::isnan(m) ? std::string(out.has_pose ? "not judged (the object never on a vertex or an edge)"
                                                     : "not judged (no object pose logged)")
                          : num(m) + " over " + std::to_string(moment_share.count()) + " samples";
  Check c = make_check("object equilibrium: the logged forces hold the object", value, Check::Relation::AtMost,
                       opt.max_median_equilibrium_share, "", detail);
  c.signal = std::isnan(f) ? "moment_residual_Nm" : "force_residual_N";
  return c;
}

// A friction check: the time spent at (or outside) the cone, limit 0 s.
Check friction_check(const std::string& tr, const std::string& name, const FrictionVerdict& v,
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
  if (!(max_hand_force_ripple_N > 0.0 && std::isfinite(max_hand_force_ripple_N))) return "the hand-force ripple limit must be positive";
  if (!(equilibrium_window_s > 0.0 && std::isfinite(equilibrium_window_s))) return "the equilibrium window must be positive";
  if (!(max_window_unbalanced_share > 0.0 && max_window_unbalanced_share <= 1.0))
    return "the equilibrium window's limit must be a share in (0, 1]";
  if (!(contact_on_sigmas > 0.0 && std::isfinite(contact_on_sigmas))) return "the contact threshold must be positive";
  if (!(equilibrium_window_min_tilt_deg >= 0.0 && equilibrium_window_min_tilt_deg < 90.0))
    return "the equilibrium window's least tilt must be in [0, 90) deg";
  if (const std::string e = tare.validate(); !e.empty()) return e;
  if (!(max_balancing_point_cop_disagreement_m > 0.0 && std::isfinite(max_balancing_point_cop_disagreement_m)))
    return "the balancing point's disagreement limit must be positive";
  return friction.validate();
}

std::optional<ConeInterval> FrictionVerdict::longest() const {
  if (intervals.empty()) return std::nullopt;
  return *std::max_element(intervals.begin(), intervals.end(),
                           [](const ConeInterval& a, const ConeInterval& b) { return a.duration_s() < b.duration_s(); });
}

FrictionVerdictBuilder::FrictionVerdictBuilder(double mu, double min_normal_N, const FrictionOptions& o) : o_(o) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("friction options", 0, 0, why);
  v_.mu = mu;
  v_.min_normal_N = min_normal_N;
}

void FrictionVerdictBuilder::close() {
  if (run_ && run_->duration_s() >= o_.min_duration_s) {
    v_.intervals.push_back(*run_);
    v_.at_cone_samples += run_->last - run_->first + 1;
    v_.outside_samples += run_outside_;
    v_.at_cone_s += run_->duration_s();
  }
  run_.reset();
  run_outside_ = 0;
}

void FrictionVerdictBuilder::add(std::size_t i, double t, double m, double fn, double force) {
  bool at_cone = false, outside = false;
  if (!std::isnan(m)) {
    ++v_.margin_samples;
    const double tol = std::max(o_.at_cone_tolerance_N, o_.at_cone_share * v_.mu * std::max(fn, 0.0));
    const bool judged = fn >= v_.min_normal_N;
    if (judged) {
      ++v_.judged_samples;
      track(v_.judged_margin, m, t, i);
    }
    outside = force >= o_.min_measured_force_N && m < -tol;
    at_cone = (judged && m <= tol) || outside;
  }
  if (!at_cone) return close();
  if (!run_) run_ = ConeInterval{i, i, t, t};
  run_->last = i;
  run_->t_last_s = t;
  if (outside) ++run_outside_;
}

FrictionVerdict FrictionVerdictBuilder::finish() {
  close();
  return std::move(v_);
}

FrictionVerdict friction_verdict(const std::vector<double>& t, const std::vector<double>& margin,
                                 const std::vector<double>& normal, const std::vector<double>& force, double mu,
                                 double min_normal_N, const FrictionOptions& o) {
  PIVOTAL_DEMAND(margin.size() == t.size() && normal.size() == t.size() && force.size() == t.size());
  FrictionVerdictBuilder b(mu, min_normal_N, o);
  for (std::size_t i = 0; i < t.size(); ++i) b.add(i, t[i], margin[i], normal[i], force[i]);
  return b.finish();
}

ShareMedian::ShareMedian() {
  const std::size_t bins = 2 + static_cast<std::size_t>(std::ceil(std::log(kHistHi / kHistLo) / std::log1p(kHistRatio - 1.0)));
  count_.assign(bins, 0);
  lo_.assign(bins, std::numeric_limits<double>::infinity());
  hi_.assign(bins, -std::numeric_limits<double>::infinity());
}

void ShareMedian::add(double v) {
  std::size_t b = 0;
  if (v >= kHistHi) b = count_.size() - 1;
  else if (v >= kHistLo)
    b = std::min(count_.size() - 2, 1 + static_cast<std::size_t>(std::log(v / kHistLo) / std::log1p(kHistRatio - 1.0)));
  ++count_[b];
  lo_[b] = std::min(lo_[b], v);
  hi_[b] = std::max(hi_[b], v);
  ++n_;
}

double ShareMedian::order_statistic(std::size_t k) const {
  std::size_t below = 0;
  for (std::size_t b = 0; b < count_.size(); ++b) {
    if (k < below + count_[b]) {
      const std::size_t c = count_[b], r = k - below;
      if (c == 1 || lo_[b] == hi_[b]) return lo_[b];
      return lo_[b] + (hi_[b] - lo_[b]) * static_cast<double>(r) / static_cast<double>(c - 1);
    }
    below += count_[b];
  }
  return kNaN;
}

double ShareMedian::median() const {
  if (n_ == 0) return kNaN;
  if (n_ % 2) return order_statistic(n_ / 2);
  return 0.5 * (order_statistic(n_ / 2 - 1) + order_statistic(n_ / 2));
}

double ShareMedian::quantile(double q) const {
  if (n_ == 0) return kNaN;
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(n_ - 1);
  const auto k = static_cast<std::size_t>(std::floor(pos));
  const double a = order_statistic(k);
  if (k + 1 >= n_) return a;
  return a + (pos - static_cast<double>(k)) * (order_statistic(k + 1) - a);
}

void MarginsSeries::push(const MarginsSample& x) {
  row.push_back(x.row);
  t_s.push_back(x.t_s);
  p_s.push_back(x.p_s);
  p_s_printed.push_back(x.p_s_printed);
  p_dyn.push_back(x.p_dyn);
  com_xy.push_back(x.com_xy);
  margin_m.push_back(x.margin_m);
  nearest_edge.push_back(x.nearest_edge);
  support.push_back(x.support);
  support_back_x_m.push_back(x.support_back_x_m);
  support_front_x_m.push_back(x.support_front_x_m);
  widened_margin_m.push_back(x.widened_margin_m);
  cop.push_back(x.cop);
  for (int h = 0; h < 2; ++h) {
    grip_margin_N[h].push_back(x.grip_margin_N[h]);
    grip_normal_N[h].push_back(x.grip_normal_N[h]);
    grip_force_N[h].push_back(x.grip_force_N[h]);
  }
  floor_margin_N.push_back(x.floor_margin_N);
  floor_normal_N.push_back(x.floor_normal_N);
  floor_force_N.push_back(x.floor_force_N);
  f_floor_N.push_back(x.f_floor_N);
  contact.push_back(x.contact);
  moment_residual_Nm.push_back(x.moment_residual_Nm);
  force_residual_N.push_back(x.force_residual_N);
  printed_eq3_residual_Nm.push_back(x.printed_eq3_residual_Nm);
  tipping_margin_m.push_back(x.tipping_margin_m);
}

MarginsSample MarginsSeries::at(std::size_t i) const {
  MarginsSample x;
  x.row = row[i];
  x.t_s = t_s[i];
  x.p_s = p_s[i];
  x.p_s_printed = p_s_printed[i];
  x.p_dyn = p_dyn[i];
  x.com_xy = com_xy[i];
  x.margin_m = margin_m[i];
  x.nearest_edge = nearest_edge[i];
  x.support = support[i];
  x.support_back_x_m = support_back_x_m[i];
  x.support_front_x_m = support_front_x_m[i];
  x.widened_margin_m = widened_margin_m[i];
  x.cop = cop[i];
  for (int h = 0; h < 2; ++h) {
    x.grip_margin_N[h] = grip_margin_N[h][i];
    x.grip_normal_N[h] = grip_normal_N[h][i];
    x.grip_force_N[h] = grip_force_N[h][i];
  }
  x.floor_margin_N = floor_margin_N[i];
  x.floor_normal_N = floor_normal_N[i];
  x.floor_force_N = floor_force_N[i];
  x.f_floor_N = f_floor_N[i];
  x.contact = contact[i];
  x.moment_residual_Nm = moment_residual_Nm[i];
  x.force_residual_N = force_residual_N[i];
  x.printed_eq3_residual_Nm = printed_eq3_residual_Nm[i];
  x.tipping_margin_m = tipping_margin_m[i];
  return x;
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

struct MarginsStream::Impl {
  const models::Scenario& sc;
  MarginsOptions opt;
  std::vector<std::string> names;
  std::string source;
  Sink sink;
  MarginsSummary out;

  // Column indices into a raw row.
  struct Cols {
    int t, lfx, lfy, lfyaw, lfc, rfx, rfy, rfyaw, rfc;
    std::array<int, 3> rh, lh, rhf, lhf, com, fo{-1, -1, -1}, L{-1, -1, -1};
    std::array<int, 2> zmp{-1, -1};
    std::array<int, 7> pose{-1, -1, -1, -1, -1, -1, -1};
  } c{};
  // The one windowed scan of a streamed trace (models/trace_segments.h): each core of rows
  // is computed once the rows within reach of its samples, behind and ahead, are in; `buf`
  // is the scan's buffer while a core is computed.
  std::optional<models::TraceSegments> segments;
  const models::Trace* buf = nullptr;
  std::vector<double> raw;  // a row's values, for the sink
  std::size_t rows_in = 0;
  double reach = 0.0;
  // A row of the buffer.
  struct Row {
    const models::Trace* b;
    std::size_t i;
    double operator[](std::size_t k) const { return b->columns[k][i]; }
  };
  int min_per_side = 2;  // point_acceleration's default

  // Summary state.
  std::array<SolePlacement, 2> feet;  // left, right
  std::array<double, 8> cached_feet{};
  bool have_cache = false;
  Polygon poly;
  double poly_back_x = std::numeric_limits<double>::quiet_NaN(), poly_front_x = std::numeric_limits<double>::quiet_NaN();  // its extent along x
  std::vector<Eigen::Vector2d> wide_points;
  double ss_cop = 0.0, ss_dyn = 0.0;
  std::size_t n_cop = 0, n_dyn = 0;
  ShareMedian force_share, moment_share;  // the equilibrium residuals as shares (MarginsOptions)
  // The hand-force ripple: each hand's force at the last sample and whether it pressed then.
  std::array<Eigen::Vector3d, 2> last_hand_force{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<bool, 2> last_pressed{false, false};
  std::array<ShareMedian, 2> ripple_hist;
  ShareMedian pdyn_cop_hist;
  std::optional<FrictionVerdictBuilder> cone_right, cone_left, cone_floor;
  // The tare (analysis/tare.h) from the clear samples so far: recomputed each time their
  // count doubles from its least; each hand's contact state (hysteresis).
  std::array<HandTare, 2> tares;
  std::array<Eigen::Vector3d, 2> offset{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> tare_noise{0.0, 0.0};
  std::array<std::size_t, 2> next_tare{0, 0};
  std::array<bool, 2> in_contact{false, false};
  // The equilibrium's window: each sample's time and whether it left over the limit unbalanced.
  std::deque<std::pair<double, bool>> eq_window;
  std::size_t eq_over = 0;
  double t_first = kNaN, t_last = kNaN;

  Impl(const models::Scenario& scenario, const MarginsOptions& o, std::vector<std::string> header, std::string src,
       Sink s)
      : sc(scenario), opt(o), names(std::move(header)), source(std::move(src)), sink(std::move(s)) {
    if (const std::string why = opt.validate(); !why.empty()) throw InputError("margins options", 0, 0, why);
    models::Trace head;  // the header alone, for the column-group checks
    head.source = source;
    head.names = names;
    out.has_pose = models::has_column_group(head, models::kObjectPoseColumns, "object pose");
    out.has_floor_force = models::has_column_group(head, models::kFloorForceColumns, "floor force");
    out.has_zmp = models::has_column_group(head, models::kZmpColumns, "centre of pressure");
    out.has_angular_momentum = models::has_column_group(head, models::kAngularMomentumColumns, "angular momentum");
    const auto col = [&](const std::string& name) {
      const int i = head.find(name);
      PIVOTAL_DEMAND_MSG(i >= 0, "column not read: list it in TraceReadOptions::required");
      return i;
    };
    // The columns by the trace schema's groups (models/trace_schema.h), three at a time from `from`.
    const auto three = [&](const std::vector<std::string>& g, std::size_t from) {
      return std::array<int, 3>{col(g[from]), col(g[from + 1]), col(g[from + 2])};
    };
    const auto& feet = models::kFootColumns;  // lf_x lf_y lf_yaw lf_contact rf_x rf_y rf_yaw rf_contact
    c.t = col(models::kTimeColumn);
    c.lfx = col(feet[0]), c.lfy = col(feet[1]), c.lfyaw = col(feet[2]), c.lfc = col(feet[3]);
    c.rfx = col(feet[4]), c.rfy = col(feet[5]), c.rfyaw = col(feet[6]), c.rfc = col(feet[7]);
    c.rh = three(models::kHandPointColumns, 0);
    c.lh = three(models::kHandPointColumns, 3);
    c.rhf = three(models::kHandForceColumns, 0);
    c.lhf = three(models::kHandForceColumns, 3);
    c.com = three(models::kRobotComColumns, 0);
    if (out.has_zmp) c.zmp = {col(models::kZmpColumns[0]), col(models::kZmpColumns[1])};
    if (out.has_floor_force) c.fo = three(models::kFloorForceColumns, 0);
    if (out.has_angular_momentum) c.L = three(models::kAngularMomentumColumns, 0);
    if (out.has_pose)
      for (std::size_t k = 0; k < 7; ++k) c.pose[k] = col(models::kObjectPoseColumns[k]);
    // The same rounding allowance as point_acceleration's window.
    reach = opt.com_acceleration_half_window_s * (1.0 + 1e-9);
    const FrictionOptions& fr = opt.friction;
    cone_right.emplace(sc.grasp.friction, fr.min_grip_normal_N, fr);
    cone_left.emplace(sc.grasp.friction, fr.min_grip_normal_N, fr);
    cone_floor.emplace(sc.floor.friction, fr.min_floor_normal_N, fr);
    segments.emplace(kCoreRows, reach, 0, [this](const models::Trace& b, std::size_t lo, std::size_t hi) {
      buf = &b;
      for (std::size_t p = lo; p < hi; ++p) compute(p);
      buf = nullptr;
    });
  }
  // Rows computed at a time: any number gives the same samples (the fits' windows are by
  // time); a few hundred keep the buffer's shifts rare.
  static constexpr std::size_t kCoreRows = 256;

  double time(std::size_t pos) const { return buf->columns[static_cast<std::size_t>(c.t)][pos]; }

  void add(const models::Trace& block) {
    PIVOTAL_DEMAND_MSG(block.names == names && block.first_row == rows_in, "margins: blocks of one trace, in order");
    models::check_positions(block, models::position_columns());
    const auto& lfc = block.columns[static_cast<std::size_t>(c.lfc)];
    const auto& rfc = block.columns[static_cast<std::size_t>(c.rfc)];
    const std::size_t n = block.rows();
    for (std::size_t i = 0; i < n; ++i)
      for (const auto* f : {&lfc, &rfc})
        if ((*f)[i] != 0.0 && (*f)[i] != 1.0)
          throw InputError(block.source, block.line_of_row(i), 0,
                           "column '" + (f == &lfc ? models::kFootColumns[3] : models::kFootColumns[7]) +
                               "': expected 0 or 1, found " + std::to_string((*f)[i]));
    rows_in += n;
    segments->add(block);
  }

  MarginsSummary finish() {
    segments->finish();
    return checks();
  }

  Eigen::Vector3d vec(const Row& v, const std::array<int, 3>& k) const {
    return {v[static_cast<std::size_t>(k[0])], v[static_cast<std::size_t>(k[1])], v[static_cast<std::size_t>(k[2])]};
  }

  // One sample's unbalanced share into the equilibrium's window (NaN: none defined).
  void equilibrium_window(double t, double share) {
    if (std::isnan(share)) return;
    const bool over = share > opt.max_median_equilibrium_share;
    eq_window.emplace_back(t, over);
    eq_over += over;
    while (t - eq_window.front().first > opt.equilibrium_window_s) {
      eq_over -= eq_window.front().second;
      eq_window.pop_front();
    }
    // A full window (its span within a sample of the length: 0.9 of it).
    if (t - eq_window.front().first < 0.9 * opt.equilibrium_window_s) return;
    const double frac = static_cast<double>(eq_over) / static_cast<double>(eq_window.size());
    if (std::isnan(out.worst_window_unbalanced_share) || frac > out.worst_window_unbalanced_share) {
      out.worst_window_unbalanced_share = frac;
      out.worst_window_t0_s = eq_window.front().first;
      out.worst_window_t1_s = t;
    }
  }

  // The sample at buffer position p.
  void compute(std::size_t p) {
    const Row v{buf, p};
    const std::size_t i = buf->first_row + p;
    const auto at_ = [&](int k) { return v[static_cast<std::size_t>(k)]; };
    MarginsSample x;
    x.row = i;
    x.t_s = at_(c.t);
    const double t = x.t_s;
    if (out.samples == 0) t_first = t;
    t_last = t;
    ++out.samples;
    const double M_R = sc.robot.mass_kg, M = sc.object.mass_kg, g = opt.statics.gravity_mps2;
    const std::array<double, 8> fk = {at_(c.lfx), at_(c.lfy), at_(c.lfyaw), at_(c.lfc),
                                      at_(c.rfx), at_(c.rfy), at_(c.rfyaw), at_(c.rfc)};
    if (!have_cache || fk != cached_feet) {  // the feet rarely move: reuse the hull while they stay
      feet[0] = {{fk[0], fk[1]}, fk[2], fk[3] == 1.0};
      feet[1] = {{fk[4], fk[5]}, fk[6], fk[7] == 1.0};
      poly = support_polygon(feet, sc.robot.sole_m);
      poly_back_x = poly_front_x = std::numeric_limits<double>::quiet_NaN();
      for (const Eigen::Vector2d& q : poly.vertices) {
        poly_back_x = std::isnan(poly_back_x) ? q.x() : std::min(poly_back_x, q.x());
        poly_front_x = std::isnan(poly_front_x) ? q.x() : std::max(poly_front_x, q.x());
      }
      cached_feet = fk;
      have_cache = true;
    }
    x.support_back_x_m = poly_back_x;
    x.support_front_x_m = poly_front_x;
    x.support = feet[0].in_contact ? (feet[1].in_contact ? Support::Double : Support::Left)
                                   : (feet[1].in_contact ? Support::Right : Support::None);
    const std::array<Eigen::Vector3d, 2> point = {vec(v, c.rh), vec(v, c.lh)};
    std::array<bool, 2> clear{false, false};  // a hand clear of the object touches nothing
    const std::array<Eigen::Vector3d, 2> f_raw = {vec(v, c.rhf), vec(v, c.lhf)};
    // The object's pose, where logged (the tare's clearance and the statics below).
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d pO = Eigen::Vector3d::Zero();
    if (out.has_pose) {
      R = Eigen::Quaterniond(at_(c.pose[3]), at_(c.pose[4]), at_(c.pose[5]), at_(c.pose[6])).normalized().toRotationMatrix();
      pO = Eigen::Vector3d(at_(c.pose[0]), at_(c.pose[1]), at_(c.pose[2]));
      for (std::size_t h = 0; h < 2; ++h) {
        clear[h] = tares[h].add(i, outside_box_m(sc.object, R, pO, point[h]), f_raw[h], opt.tare);
        if (!clear[h]) continue;
        if (tares[h].clear_samples() < std::max(next_tare[h], opt.tare.min_samples)) continue;
        const TareResult r = tares[h].result(opt.tare);
        if (r.applied) offset[h] = r.offset_N, tare_noise[h] = r.noise_N;
        next_tare[h] = 2 * tares[h].clear_samples();
      }
    }
    const std::array<HandForce, 2> hands = {HandForce{point[0], f_raw[0] - offset[0]}, HandForce{point[1], f_raw[1] - offset[1]}};
    const Eigen::Vector3d com = vec(v, c.com);
    x.com_xy = com.head<2>();
    const BalancePoint bp = static_balancing_point(com, M_R, hands, g);
    const BalancePoint printed = static_balancing_point_as_printed(com, M_R, hands, g);
    x.p_s_printed = printed.p_W;
    if (out.has_zmp) x.cop = {at_(c.zmp[0]), at_(c.zmp[1])};

    bool outside = false;
    if (x.support == Support::None) {
      ++out.samples_without_support;
      if (!out.first_without_support_t_s) {
        out.first_without_support_t_s = t;
        out.first_without_support_index = i;
      }
      outside = true;
    }
    if (!bp.valid) {
      ++out.samples_lifting_feet;
      outside = true;
    } else {
      x.p_s = bp.p_W;
      if (printed.valid) {
        const double d = (printed.p_W - bp.p_W).norm();
        if (d > out.max_printed_ps_difference_m) {
          out.max_printed_ps_difference_m = d;
          out.t_max_printed_ps_difference_s = t;
        }
      }
      if (out.has_zmp) {
        const double d = (bp.p_W - x.cop).norm();
        out.max_ps_minus_cop_m = std::isnan(out.max_ps_minus_cop_m) ? d : std::max(out.max_ps_minus_cop_m, d);
        ss_cop += d * d;
        ++n_cop;
      }
      dynamic_point(p, x, com, M_R, g);
      if (!poly.empty()) {
        const Margin m = signed_margin(poly, bp.p_W);
        x.margin_m = m.signed_distance_m;
        x.nearest_edge = m.nearest_edge;
        if (m.signed_distance_m < 0.0) outside = true;
      }
    }
    if (outside) ++out.samples_outside;

    std::optional<Eigen::Vector3d> f_floor;
    if (out.has_floor_force) f_floor = vec(v, c.fo);
    bool widened_here = false;
    Polygon wide;
    if (out.has_pose) {
      const ObjectStatics st = object_statics(sc, R, pO, hands, f_floor, opt.statics);
      x.contact = st.contact.mode;
      x.floor_margin_N = st.floor_friction_margin_N;
      x.floor_normal_N = st.floor_normal_N;
      x.f_floor_N = st.f_floor_W;
      x.floor_force_N = st.f_floor_W.norm();
      x.moment_residual_Nm = st.moment_residual_Nm;
      x.force_residual_N = st.force_residual_N;
      x.printed_eq3_residual_Nm = st.printed_eq3_residual_Nm;
      x.tipping_margin_m = st.tipping_margin_m;
      double share = kNaN;
      if (!std::isnan(st.force_residual_N)) {
        share = st.force_residual_N / (M * g);
        force_share.add(share);
      }
      if (!std::isnan(st.moment_residual_Nm)) {
        const double ms = st.moment_residual_Nm / std::max(st.weight_moment_Nm, M * g * opt.min_equilibrium_lever_m);
        moment_share.add(ms);
        share = std::isnan(share) ? ms : std::max(share, ms);
      }
      // The window judges the object inclined on its contact, not resting on its face: a
      // logged pose's noise tilts a resting box by a fraction of a degree onto a vertex it
      // does not stand on (and leaves the weight's moment "unbalanced" by free hands).
      if (std::acos(std::clamp(R(2, 2), -1.0, 1.0)) >= opt.equilibrium_window_min_tilt_deg * (M_PI / 180.0))
        equilibrium_window(t, share);
      for (std::size_t h = 0; h < 2; ++h) {
        x.grip_margin_N[h] = st.grip_friction_margin_N[h];
        x.grip_normal_N[h] = st.grip_normal_N[h];
      }
      // Widened support: soles and the object's floor contact, judged for the combined
      // CoM of robot and object (valid while the grip holds rigidly: both hands press).
      if (x.support != Support::None && st.grip_normal_N[0] > 0.0 && st.grip_normal_N[1] > 0.0 &&
          st.contact.mode != ContactMode::Airborne) {
        // The hull of the soles' hull and the object's touching vertices.
        wide_points.assign(poly.vertices.begin(), poly.vertices.end());
        for (int k = 0; k < 4; ++k)
          if (st.contact.touching[static_cast<std::size_t>(k)])
            wide_points.push_back((pO + R * models::vertex_position_O(sc.object, static_cast<models::Vertex>(k))).head<2>());
        wide = convex_hull(wide_points);
        const Eigen::Vector2d p_g = (pO + R * sc.object.p_OOcm_O).head<2>();
        const Eigen::Vector2d combined = (M_R * com.head<2>() + M * p_g) / (M_R + M);
        x.widened_margin_m = signed_margin(wide, combined).signed_distance_m;
        track(out.widened_margin, x.widened_margin_m, t, i);
        widened_here = true;
      }
    } else {
      // No pose: the floor reaction implied by eq. (2), the grip normal along the hands' line.
      const Eigen::Vector3d applied = applied_force_W(M, hands, g);
      const Eigen::Vector3d f = f_floor ? *f_floor : Eigen::Vector3d(-applied);
      x.floor_normal_N = f.z();
      x.f_floor_N = f;
      x.floor_force_N = f.norm();
      x.floor_margin_N = friction_margin(f, Eigen::Vector3d::UnitZ(), sc.floor.friction);
      if (f_floor) {
        x.force_residual_N = force_balance_residual_N(*f_floor, applied);
        force_share.add(x.force_residual_N / (M * g));
        equilibrium_window(t, x.force_residual_N / (M * g));
      }
      std::array<double, 2> normal{};
      const auto m = grip_friction_margins_without_pose(hands, sc.grasp.friction, &normal);
      for (std::size_t h = 0; h < 2; ++h) {
        x.grip_margin_N[h] = m[h];
        x.grip_normal_N[h] = normal[h];
      }
    }
    // The least margin, its polygon and its sample (the widened hull at that instant).
    if (!std::isnan(x.margin_m)) {
      const double before = out.margin.value;
      track(out.margin, x.margin_m, t, i);
      if (out.margin.value != before || out.worst_polygon.empty()) out.worst_polygon = poly;
      if (out.margin.index == i) {
        out.worst = x;
        out.worst_widened_polygon = widened_here ? wide : Polygon{};
      }
    }
    for (std::size_t h = 0; h < 2; ++h) {
      x.grip_force_N[h] = hands[h].f_W.norm();
      // In contact from the on threshold until below half of it (the tare's noise sets it).
      const double on = std::max(opt.friction.min_measured_force_N, opt.contact_on_sigmas * tare_noise[h]);
      in_contact[h] = !clear[h] && x.grip_force_N[h] >= (in_contact[h] ? 0.5 * on : on);
    }
    // The ripple: the largest component change since the last sample, both pressing.
    for (std::size_t h = 0; h < 2; ++h) {
      const bool pressed = x.grip_normal_N[h] >= opt.friction.min_grip_normal_N;
      if (pressed && last_pressed[h]) {
        const double d = (hands[h].f_W - last_hand_force[h]).cwiseAbs().maxCoeff();
        ripple_hist[h].add(d);
        MarginsSummary::Ripple& r = out.ripple[h];
        ++r.pairs;
        if (std::isnan(r.max_N) || d > r.max_N) {
          r.max_N = d;
          r.t_max_s = t;
          r.row_max = i;
        }
      }
      last_pressed[h] = pressed;
      last_hand_force[h] = hands[h].f_W;
    }
    track(out.grip_right, x.grip_margin_N[0], t, i);
    track(out.grip_left, x.grip_margin_N[1], t, i);
    track(out.floor_friction, x.floor_margin_N, t, i);
    const auto maxin = [](double& acc, double val) {
      if (!std::isnan(val)) acc = std::isnan(acc) ? val : std::max(acc, val);
    };
    maxin(out.max_force_residual_N, x.force_residual_N);
    maxin(out.max_moment_residual_Nm, x.moment_residual_Nm);
    maxin(out.max_printed_eq3_residual_Nm, x.printed_eq3_residual_Nm);
    // A hand's friction is judged while it is in contact: a free hand's force is its noise.
    cone_right->add(i, t, x.grip_margin_N[0], x.grip_normal_N[0], in_contact[0] ? x.grip_force_N[0] : 0.0);
    cone_left->add(i, t, x.grip_margin_N[1], x.grip_normal_N[1], in_contact[1] ? x.grip_force_N[1] : 0.0);
    cone_floor->add(i, t, x.floor_margin_N, x.floor_normal_N, x.floor_force_N);
    if (sink) {
      raw.resize(names.size());
      for (std::size_t k = 0; k < names.size(); ++k) raw[k] = v[k];
      sink(x, raw.data());
    }
  }

  // The dynamic balancing point at buffer position p: the CoM's acceleration, the rate of
  // its angular momentum and the hand forces from one local quadratic over +-w, as
  // point_acceleration fits them (every term of the balance at one bandwidth: faster force
  // ripple, a box chattering on its corners, 3-9 N sample to sample at 200 Hz, is taken up
  // by the arms' inertia, which the window cannot see; unsmoothed it would move p_dyn by
  // millimetres the CoP never shows, rh_fz 5 N x 0.5 m / 570 N = 4 mm).
  void dynamic_point(std::size_t p, MarginsSample& x, const Eigen::Vector3d& com, double M_R, double g) {
    std::size_t lo = p, hi = p + 1;
    const double tp = time(p);
    while (lo > 0 && tp - time(lo - 1) <= reach) --lo;
    while (hi < buf->rows() && time(hi) - tp <= reach) ++hi;
    if (p - lo < static_cast<std::size_t>(min_per_side) || hi - p - 1 < static_cast<std::size_t>(min_per_side)) return;
    const double w = opt.com_acceleration_half_window_s;
    const auto tt = [&](std::size_t j) { return time(j); };
    const auto fit = [&](const std::array<int, 3>& k) {
      return quadratic_fit_at(tt, [&](std::size_t j) { return vec(Row{buf, j}, k); }, lo, hi, p, w);
    };
    const QuadraticFit a = fit(c.com), fr = fit(c.rhf), fl = fit(c.lhf);
    std::optional<QuadraticFit> L;
    if (out.has_angular_momentum) L = fit(c.L);
    if (!(a.valid && (!L || L->valid) && fr.valid && fl.valid)) return;
    const Row v{buf, p};
    const std::array<HandForce, 2> hands_w = {HandForce{vec(v, c.rh), fr.p - offset[0]}, HandForce{vec(v, c.lh), fl.p - offset[1]}};
    const BalancePoint dyn = dynamic_balancing_point(com, a.a, L ? L->v : Eigen::Vector3d::Zero(), M_R, hands_w, g);
    if (!dyn.valid) return;
    x.p_dyn = dyn.p_W;
    if (out.has_zmp) {
      const double d = (dyn.p_W - x.cop).norm();
      out.max_pdyn_minus_cop_m = std::isnan(out.max_pdyn_minus_cop_m) ? d : std::max(out.max_pdyn_minus_cop_m, d);
      ss_dyn += d * d;
      ++n_dyn;
      pdyn_cop_hist.add(d);
    }
  }

  MarginsSummary checks() {
    const std::string& tr = source;
    const MarginsOptions& opt = this->opt;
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
  if (auto c = equilibrium_check(out, force_share, moment_share, opt)) {
    out.checks.push_back(*c);
    if (!std::isnan(out.worst_window_unbalanced_share)) {
      Check w = make_check("object equilibrium: no window the logged forces cannot hold", out.worst_window_unbalanced_share,
                           Check::Relation::AtMost, opt.max_window_unbalanced_share, "share",
                           "the largest share, over a window of " + num(opt.equilibrium_window_s) +
                               " s, of the samples leaving over " + num(opt.max_median_equilibrium_share) +
                               " of what they balance unbalanced: from t = " + num(out.worst_window_t0_s) + " to " +
                               num(out.worst_window_t1_s) + " s");
      w.signal = c->signal;
      w.t_s = out.worst_window_t0_s;
      out.checks.push_back(w);
    }
  }
  for (std::size_t h = 0; h < 2; ++h) {
    out.tare[h] = tares[h].result(opt.tare);
    out.contact_on_N[h] = std::max(opt.friction.min_measured_force_N, opt.contact_on_sigmas * tare_noise[h]);
  }
  const FrictionOptions& fr = opt.friction;
  out.friction_options = fr;
  out.grip_right_cone = cone_right->finish();
  out.grip_left_cone = cone_left->finish();
  out.floor_cone = cone_floor->finish();
  const std::string grip_what = "the hand's force on its face, mu = " + num(sc.grasp.friction) +
                                (out.has_pose ? "" : ", normal along the hands' line: no pose logged");
  out.checks.push_back(friction_check(tr, "grip friction: right hand", out.grip_right_cone, fr, grip_what));
  out.checks.push_back(friction_check(tr, "grip friction: left hand", out.grip_left_cone, fr, grip_what));
  out.checks.push_back(friction_check(tr, "floor friction at the object's contact", out.floor_cone, fr,
                                      "the floor's reaction on the object, mu = " + num(sc.floor.friction) +
                                          (out.has_floor_force ? ", logged" : ", implied by eq. (2)")));
  // A limit cycle: the hand forces' ripple from sample to sample, judged where there are
  // enough pairs for a 95th percentile to mean something.
  constexpr std::size_t kMinRipplePairs = 20;
  for (std::size_t h = 0; h < 2; ++h) {
    MarginsSummary::Ripple& r = out.ripple[h];
    r.p95_N = ripple_hist[h].quantile(0.95);
    if (r.pairs < kMinRipplePairs) continue;
    const double dt = (t_last - t_first) / static_cast<double>(std::max<std::size_t>(out.samples - 1, 1));
    out.checks.push_back(make_check(
        std::string("hand force ripple: ") + (h == 0 ? "right" : "left") + " hand", r.p95_N, Check::Relation::AtMost,
        opt.max_hand_force_ripple_N, "N",
        "95th percentile of the largest change of a component of the hand's force from one sample to the next, over " +
            std::to_string(r.pairs) + " pairs of samples where it presses (f_n >= " + num(fr.min_grip_normal_N) +
            " N; a sample every " + num(1e3 * dt) + " ms on average); largest " + num(r.max_N) + " N at " +
            at(tr, r.t_max_s, r.row_max) + "; a loop cycling at the control rate shows here"));
  }
  if (out.has_zmp && n_dyn >= kMinRipplePairs) {
    out.pdyn_cop_samples = n_dyn;
    out.p99_pdyn_minus_cop_m = pdyn_cop_hist.quantile(0.99);
    out.checks.push_back(make_check(
        "balance: dynamic balancing point agrees with the measured centre of pressure", out.p99_pdyn_minus_cop_m,
        Check::Relation::AtMost, opt.max_balancing_point_cop_disagreement_m, "m",
        "99th percentile of |p_dyn - CoP| over " + std::to_string(n_dyn) + " samples (largest " +
            num(out.max_pdyn_minus_cop_m) + " m, rms " + num(out.rms_pdyn_minus_cop_m) +
            " m): p_dyn from the hand forces, the CoM's acceleration and its angular momentum's rate, the CoP from the "
            "logged zmp_*; a hand force cycling, or a wrong model of the hands or the robot, shows here"));
  }
  return std::move(out);
  }
};

MarginsStream::MarginsStream(const models::Scenario& scenario, const MarginsOptions& options, std::vector<std::string> names,
                             std::string source, Sink sink)
    : impl_(std::make_unique<Impl>(scenario, options, std::move(names), std::move(source), std::move(sink))) {}
MarginsStream::~MarginsStream() = default;
void MarginsStream::add(const models::Trace& block) { impl_->add(block); }
MarginsSummary MarginsStream::finish() { return impl_->finish(); }
bool MarginsStream::has_pose() const { return impl_->out.has_pose; }
bool MarginsStream::has_zmp() const { return impl_->out.has_zmp; }

MarginsSummary compute_margins(const models::Trace& tr, const models::Scenario& sc, const MarginsOptions& opt) {
  MarginsSeries series;
  MarginsStream stream(sc, opt, tr.names, tr.source, [&](const MarginsSample& x, const double*) { series.push(x); });
  // In blocks, as a streamed log comes: the scan's buffer stays a block and its context.
  for (std::size_t r = 0; r < tr.rows(); r += models::kTraceBlockRows)
    stream.add(models::rows_of(tr, r, std::min(tr.rows(), r + models::kTraceBlockRows)));
  MarginsSummary out = stream.finish();
  out.series = std::move(series);
  return out;
}

}  // namespace pivotal::analysis
