#include "pivotal/reports/plan_report.h"

#include "pivotal/analysis/support.h"
#include "pivotal/models/reference.h"

#include "pivotal/analysis/paper_figures.h"

#include <cmath>
#include <numbers>

namespace pivotal::reports {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// The plan's time series are thinned further than the other reports' (kMaxPlotSamples):
// its page carries many of them.
constexpr std::size_t kMaxPlanPlotSamples = 4000;

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The box footprint (bottom face corners, in order around the face) projected on the floor.
nlohmann::json footprint(const models::BoxObject& box, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  using models::Vertex;
  nlohmann::json xy = nlohmann::json::array();
  for (Vertex v : {Vertex::NearRight, Vertex::FarRight, Vertex::FarLeft, Vertex::NearLeft}) {
    const Eigen::Vector3d q = p + R * models::vertex_position_O(box, v);
    xy.push_back({q.x(), q.y()});
  }
  return xy;
}

}  // namespace

nlohmann::json plan_summary(const models::Scenario& sc, const models::Plan& plan, const std::vector<Check>& checks,
                            const std::string& command,
                            double wall_s) {
  nlohmann::json s = summary_base(command, sc.name, {{"scenario", sc.source}}, checks, wall_s);
  s["object"] = {{"displacement_m", {plan.displacement_m.x(), plan.displacement_m.y()}},
                 {"final_yaw_deg", plan.final_yaw_rad * kRadToDeg}};
  s["duration_s"] = plan.duration_s;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& st : plan.steps) {
    steps.push_back({{"index", st.index},
                     {"cycle", st.cycle},
                     {"type", models::to_string(st.step.type)},
                     {"vertex", models::to_string(st.step.vertex)},
                     {"axis_W", vec(st.axis_W)},
                     {"angle_deg", st.step.angle_rad * kRadToDeg},
                     {"t_start_s", st.t_start_s},
                     {"t_end_s", st.t_end_s},
                     {"pivot_m", vec(st.p_WV)},
                     {"com_end_m", vec(plan.p_WOcm[st.last_sample])}});
  }
  s["steps"] = steps;
  nlohmann::json robot = nlohmann::json::array();
  for (const auto& r : plan.robot_steps)
    robot.push_back({{"after_step", r.after_step}, {"t_s", r.t_s},
                     {"object_moved_m", {r.object_moved_m.x(), r.object_moved_m.y()}}});
  s["robot_steps"] = robot;
  s["samples"] = plan.t_s.size();
  return s;
}

Page plan_page(const models::Scenario& sc, const models::Plan& plan, const nlohmann::json& summary) {
  Page page;
  page.title = "Pivot plan — " + sc.name;
  page.view = "plan";
  nlohmann::json& d = page.data;
  d["summary"] = summary;
  d["steps"] = summary["steps"];
  d["robot_steps"] = summary["robot_steps"];
  d["step_threshold_m"] = sc.pivot.step_threshold_m;
  for (auto& st : d["steps"]) st["pivot_xy"] = {st["pivot_m"][0], st["pivot_m"][1]};
  d["paper"] = {
      {"simulated_displacement_x_m", models::paper_figure("displacement_x_simulated")},
      {"hardware_displacement_x_m", models::paper_figure("displacement_x_hardware")},
      {"note",
       "The plan is kinematic: each incline is undone about the turned axis a', so every incline-rotate-incline "
       "back triple nets to a pure rotation about the vertical through its vertex, and the planned displacement "
       "does not depend on the incline angle. The paper's figures come from a dynamic simulation and from "
       "hardware, where grip compliance and slip at the vertex lose part of the motion; a planned x "
       "displacement larger than theirs is expected, and the simulation (pivotal simulate) is what must "
       "reproduce them."}};

  const std::size_t n = plan.t_s.size();
  nlohmann::json t = nlohmann::json::array(), dx = t, dy = t, zs[4] = {t, t, t, t}, com_xy = t;
  const Eigen::Vector3d c0 = plan.p_WOcm.front();
  const std::vector<std::size_t> rows = plot_rows(n, kMaxPlanPlotSamples);
  for (const std::size_t i : rows) {
    t.push_back(plan.t_s[i]);
    dx.push_back(plan.p_WOcm[i].x() - c0.x());
    dy.push_back(plan.p_WOcm[i].y() - c0.y());
    com_xy.push_back({plan.p_WOcm[i].x(), plan.p_WOcm[i].y()});
    for (int v = 0; v < 4; ++v)
      zs[v].push_back(
          (plan.p_WO[i] + plan.R_WO[i] * models::vertex_position_O(sc.object, static_cast<models::Vertex>(v))).z());
  }
  d["timeline"] = {{"t", t}, {"com_dx", dx}, {"com_dy", dy}, {"com_xy", com_xy},
                   {"z_nr", zs[0]}, {"z_nl", zs[1]}, {"z_fr", zs[2]}, {"z_fl", zs[3]}};

  nlohmann::json fps = nlohmann::json::array();
  fps.push_back({{"start", true}, {"xy", footprint(sc.object, plan.R_WO.front(), plan.p_WO.front())},
                 {"com_xy", {c0.x(), c0.y()}}});
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  const auto grow = [&](double x, double y) { x0 = std::min(x0, x); x1 = std::max(x1, x); y0 = std::min(y0, y); y1 = std::max(y1, y); };
  for (const auto& st : plan.steps) {
    const std::size_t k = st.last_sample;
    fps.push_back({{"start", false}, {"xy", footprint(sc.object, plan.R_WO[k], plan.p_WO[k])},
                   {"com_xy", {plan.p_WOcm[k].x(), plan.p_WOcm[k].y()}}});
  }
  for (const auto& f : fps)
    for (const auto& q : f["xy"]) grow(q[0].get<double>(), q[1].get<double>());
  // The robot's soles at the start: midpoint of the soles at the origin, facing +x (SPEC.md),
  // their outlines the analysis' (support.h).
  nlohmann::json soles = nlohmann::json::array();
  for (double side : {-1.0, 1.0}) {
    analysis::SolePlacement start;
    start.p_W = {0.0, side * sc.robot.stance_width_m / 2};
    start.in_contact = true;
    nlohmann::json xy = nlohmann::json::array();
    for (const Eigen::Vector2d& q : analysis::sole_corners(start, sc.robot.sole_m)) {
      xy.push_back({q.x(), q.y()});
      grow(q.x(), q.y());
    }
    soles.push_back({{"xy", xy}});
  }
  d["footprints"] = fps;
  d["soles"] = soles;
  d["view_extent"] = {x0, x1, y0, y1};
  return page;
}

}  // namespace pivotal::reports
