#include "replay.h"

#include <Eigen/Geometry>
#include <cmath>

#include "pivotal/analysis/support.h"
#include "pivotal/models/phase.h"
#include "pivotal/models/robot_model.h"
#include "pivotal/reports/report.h"
#include "pivotal/models/trace_schema.h"

namespace pivotal::reports {

namespace {

nlohmann::json pose7(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
}

nlohmann::json robot_json(const models::RobotModel& r) {
  nlohmann::json links = nlohmann::json::array();
  for (const auto& l : r.links) {
    nlohmann::json vis = nlohmann::json::array();
    for (const auto& v : l.visuals) {
      nlohmann::json j = {{"origin", pose7(v.X_LV)}};
      switch (v.shape) {
        case models::RobotVisual::Shape::Box:
          j["shape"] = "box", j["size"] = {v.size_m.x(), v.size_m.y(), v.size_m.z()};
          break;
        case models::RobotVisual::Shape::Cylinder:
          j["shape"] = "cylinder", j["radius"] = v.radius_m, j["length"] = v.length_m;
          break;
        case models::RobotVisual::Shape::Sphere: j["shape"] = "sphere", j["radius"] = v.radius_m; break;
        case models::RobotVisual::Shape::Mesh:
          j["shape"] = "mesh", j["filename"] = v.filename, j["scale"] = {v.scale.x(), v.scale.y(), v.scale.z()};
          break;
      }
      vis.push_back(j);
    }
    const char* type = l.type == models::RobotLink::Joint::Root    ? "root"
                       : l.type == models::RobotLink::Joint::Fixed ? "fixed"
                                                                   : "revolute";
    links.push_back({{"name", l.name},
                     {"parent", l.parent},
                     {"joint", l.joint},
                     {"type", type},
                     {"origin", pose7(l.X_PJ)},
                     {"axis", {l.axis_J.x(), l.axis_J.y(), l.axis_J.z()}},
                     {"visuals", vis}});
  }
  return {{"links", links}};
}

// The soles' outlines and their support polygon (analysis/support.h: the convex hull of the
// soles in contact) at the replay's frames, for the page to draw as they are: an entry at
// each frame where a sole moved more than kSupportMove_m, turned more than kSupportTurn_rad
// or touched down or lifted since the last entry (the page draws the last entry at or
// before its frame). A standing log has one entry, a stepping run one per few frames of
// each swing. Null without the feet columns.
constexpr double kSupportMove_m = 5e-4;  // a tenth of a line width at the replay's scale
constexpr double kSupportTurn_rad = 0.1 * M_PI / 180.0;
nlohmann::json support_json(const models::Trace& tr, const models::Scenario& sc, const std::vector<std::size_t>& rows) {
  if (!models::has_column_group(tr, models::kFootColumns, "feet")) return nullptr;
  const auto& f = models::kFootColumns;  // lf_x lf_y lf_yaw lf_contact rf_x rf_y rf_yaw rf_contact
  const auto sole = [&](std::size_t i, std::size_t from) {
    analysis::SolePlacement s;
    s.p_W = {tr.column(f[from])[i], tr.column(f[from + 1])[i]};
    s.yaw_rad = tr.column(f[from + 2])[i];
    s.in_contact = tr.column(f[from + 3])[i] != 0.0;
    return s;
  };
  const auto xy = [](const auto& points) {
    nlohmann::json a = nlohmann::json::array();
    for (const Eigen::Vector2d& p : points) a.push_back({json_number(p.x()), json_number(p.y())});
    return a;
  };
  nlohmann::json frames = nlohmann::json::array(), soles = nlohmann::json::array(), hulls = nlohmann::json::array();
  std::array<analysis::SolePlacement, 2> last{};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::array<analysis::SolePlacement, 2> now{sole(rows[k], 0), sole(rows[k], 4)};
    bool changed = k == 0;
    for (std::size_t s = 0; s < 2 && !changed; ++s)
      changed = (now[s].p_W - last[s].p_W).norm() > kSupportMove_m || std::abs(now[s].yaw_rad - last[s].yaw_rad) > kSupportTurn_rad ||
                now[s].in_contact != last[s].in_contact;
    if (!changed) continue;
    last = now;
    frames.push_back(k);
    soles.push_back({xy(analysis::sole_corners(now[0], sc.robot.sole_m)), xy(analysis::sole_corners(now[1], sc.robot.sole_m))});
    hulls.push_back(xy(analysis::support_polygon(now, sc.robot.sole_m).vertices));
  }
  return {{"frame", frames}, {"soles", soles}, {"polygon", hulls}};
}

}  // namespace

nlohmann::json replay_json(const models::Trace& tr, const models::Scenario& sc, const analysis::MarginsSummary* m) {
  nlohmann::json j;
  const std::size_t n = tr.rows();
  if (n == 0) return nullptr;
  const auto& t = tr.column("t");
  const double span = t.back() - t.front();
  const std::vector<std::size_t> rows = plot_rows(n, static_cast<std::size_t>(span * kReplayRate_Hz) + 2);
  const auto series = [&](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (std::size_t i : rows) a.push_back(json_number(v[i]));
    return a;
  };
  // A group of columns prefix+suffix, or null when any is missing.
  const auto group = [&](const std::string& prefix, std::initializer_list<const char*> names) -> nlohmann::json {
    nlohmann::json g;
    for (const char* s : names) {
      const std::string& name = models::trace_schema::column(prefix + s);
      if (!tr.has(name)) return nullptr;
      g[s] = series(tr.column(name));
    }
    return g;
  };
  nlohmann::json ts = nlohmann::json::array();
  for (std::size_t i : rows) ts.push_back(t[i]);
  j["t"] = ts;
  j["object"] = {{"size_m", {sc.object.size_m.x(), sc.object.size_m.y(), sc.object.size_m.z()}}};
  j["sole_m"] = {sc.robot.sole_m.x(), sc.robot.sole_m.y()};
  j["force_scale_m_per_N"] = kForceArrowScale_m_per_N;
  j["obj"] = group("obj_", {"x", "y", "z", "qw", "qx", "qy", "qz"});
  j["rh"] = group("rh_", {"x", "y", "z", "fx", "fy", "fz"});
  j["lh"] = group("lh_", {"x", "y", "z", "fx", "fy", "fz"});
  j["vtx"] = group("vtx_", {"x", "y", "z"});
  j["feet"] = group("", {"lf_x", "lf_y", "lf_yaw", "lf_contact", "rf_x", "rf_y", "rf_yaw", "rf_contact"});
  j["support"] = support_json(tr, sc, rows);
  j["com"] = group("com_", {"x", "y", "z"});
  j["cop"] = nullptr;
  if (models::has_column_group(tr, models::kZmpColumns, models::trace_schema::kCop.name))
    j["cop"] = {{"x", series(tr.column(models::kZmpColumns[0]))}, {"y", series(tr.column(models::kZmpColumns[1]))}};
  j["ps"] = nullptr;
  if (m && m->series.p_s.size() == n) {
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = m->series.p_s[i].x(), y[i] = m->series.p_s[i].y();
    j["ps"] = {{"x", series(x)}, {"y", series(y)}};
  }
  // The robot: its URDF posed by the base (waist_x/y/z, waist_q*) and every joint angle.
  j["robot"] = nullptr;
  j["base"] = group("waist_", {"x", "y", "z", "qw", "qx", "qy", "qz"});
  try {
    const models::RobotModel& robot = sc.robot.robot_model();
    nlohmann::json q = nlohmann::json::object();
    bool all = true;
    for (const auto& l : robot.links)
      if (l.type == models::RobotLink::Joint::Revolute) {
        if (!tr.has(models::kJointColumnPrefix + l.joint)) {
          all = false;
          break;
        }
        q[l.joint] = series(tr.column(models::kJointColumnPrefix + l.joint));
      }
    if (!all || j["base"].is_null())
      j["robot_why"] = "the trace has no base pose (waist_*, waist_q*) or joint angles (q_*): a log of the robot's joints would draw it";
    else
      j["robot"] = robot_json(robot), j["q"] = q;
  } catch (const std::exception& e) {
    j["robot_why"] = std::string("the robot's URDF could not be read: ") + e.what();
  }
  return j;
}

nlohmann::json phase_marks(const models::Trace& tr) {
  nlohmann::json marks = nlohmann::json::array();
  if (!tr.has(models::kPhaseColumn) || tr.rows() == 0) return marks;
  const auto& t = tr.column("t");
  const auto& ph = tr.column(models::kPhaseColumn);
  std::size_t from = 0;
  for (std::size_t i = 1; i <= t.size(); ++i) {
    if (i < t.size() && ph[i] == ph[from]) continue;
    const int code = static_cast<int>(ph[from]);
    marks.push_back({{"kind", "phase"},
                     {"label", code >= 0 && code < static_cast<int>(models::kPhaseNames.size())
                                  ? std::string(models::kPhaseNames[static_cast<std::size_t>(code)])
                                  : "phase " + std::to_string(code)},
                     {"t_start_s", t[from]},
                     {"t_end_s", i < t.size() ? t[i] : t.back()}});
    from = i;
  }
  return marks;
}

}  // namespace pivotal::reports
