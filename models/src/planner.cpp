#include "pivotal/models/planner.h"

#include "pivotal/models/error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace pivotal::models {

namespace {

// A unit vector along v, whatever its length: scaled by its largest component first, so
// that huge components ([3e200, -1e200, 0]) do not overflow the norm to a zero axis.
Eigen::Vector3d direction(const Eigen::Vector3d& v) { return (v / v.cwiseAbs().maxCoeff()).normalized(); }


// The eight corners of the box in O (bottom four first, in Vertex order).
std::array<Eigen::Vector3d, 8> corners_O(const BoxObject& box) {
  std::array<Eigen::Vector3d, 8> c;
  const Vertex vs[4] = {Vertex::NearRight, Vertex::NearLeft, Vertex::FarRight, Vertex::FarLeft};
  for (int i = 0; i < 4; ++i) {
    c[i] = vertex_position_O(box, vs[i]);
    c[i + 4] = c[i] + Eigen::Vector3d(0, 0, box.size_m[2]);
  }
  return c;
}

}  // namespace

std::string PlanOptions::validate() const {
  if (!(sample_period_s >= 0.0) || !std::isfinite(sample_period_s))
    return "sample_period_s must be zero (use the control period) or positive";
  return {};
}

std::string PlannedStep::label() const {
  return "step " + std::to_string(index) + " (cycle " + std::to_string(cycle) + ", #" + std::to_string(index_in_cycle) +
         ") " + std::string(to_string(step.type)) + " " + std::string(to_string(step.vertex));
}

double step_profile(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

Eigen::Vector3d hand_point_O(const Scenario& sc, Hand hand) {
  const double y = sc.object.size_m[1] / 2.0;
  return {0.0, hand == Hand::Right ? -y : y, sc.grasp.height_m};
}

Plan plan_pivot(const Scenario& sc, const PlanOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError("plan options", 0, 0, why);
  const double dt = options.sample_period_s > 0.0 ? options.sample_period_s : sc.control.period_s;
  const BoxObject& box = sc.object;
  const auto corners = corners_O(box);
  const Eigen::Vector3d p_ORH_O = hand_point_O(sc, Hand::Right), p_OLH_O = hand_point_O(sc, Hand::Left);

  Plan plan;
  Eigen::Matrix3d R = Eigen::AngleAxisd(box.pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d p(box.pose.x_m, box.pose.y_m, 0.0);
  double t = 0.0;
  const auto push = [&](double ts) {
    plan.t_s.push_back(ts);
    plan.R_WO.push_back(R);
    plan.p_WO.push_back(p);
    plan.p_WOcm.push_back(p + R * box.p_OOcm_O);
    plan.p_WRH.push_back(p + R * p_ORH_O);
    plan.p_WLH.push_back(p + R * p_OLH_O);
  };
  push(t);

  // The paper's a': the last incline axis, turned by the rotate steps since.
  Eigen::Vector3d last_incline_axis = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d turned_since_incline = Eigen::Matrix3d::Identity();
  Eigen::Vector2d com_at_robot_step = plan.p_WOcm.front().head<2>();

  int index = 0;
  for (int cycle = 1; cycle <= sc.pivot.cycles; ++cycle) {
    for (std::size_t k = 0; k < sc.pivot.steps.size(); ++k) {
      const PivotStep& st = sc.pivot.steps[k];
      PlannedStep ps;
      ps.index = ++index;
      ps.cycle = cycle;
      ps.index_in_cycle = static_cast<int>(k) + 1;
      ps.step = st;
      const Eigen::Vector3d p_OV_O = vertex_position_O(box, st.vertex);
      ps.p_WV = p + R * p_OV_O;
      ps.pivot_height_m = ps.p_WV.z();
      switch (st.type) {
        case StepType::Incline:
          ps.axis_W = direction(st.axis_W);
          last_incline_axis = ps.axis_W;
          turned_since_incline.setIdentity();
          break;
        case StepType::Rotate: ps.axis_W = direction(st.axis_W); break;
        case StepType::InclineBack: ps.axis_W = (turned_since_incline * last_incline_axis).normalized(); break;
      }
      ps.t_start_s = t;
      ps.first_sample = plan.t_s.size() - 1;
      const int n = std::max(1, static_cast<int>(std::lround(st.duration_s / dt)));
      const Eigen::Matrix3d R0 = R;
      const Eigen::Vector3d p0 = p;
      double min_corner = std::numeric_limits<double>::infinity();
      for (const auto& c : corners) min_corner = std::min(min_corner, (p + R * c).z());
      for (int i = 1; i <= n; ++i) {
        const double tau = static_cast<double>(i) / n;
        // Rotation about the axis through the pivot: X_WO(s) = [Rot(a, angle s)] X_WO(0) about p_WV.
        const Eigen::Matrix3d Rs = Eigen::AngleAxisd(st.angle_rad * step_profile(tau), ps.axis_W).toRotationMatrix();
        R = Rs * R0;
        p = ps.p_WV + Rs * (p0 - ps.p_WV);
        push(i == n ? t + st.duration_s : t + tau * st.duration_s);
        for (const auto& c : corners) min_corner = std::min(min_corner, (p + R * c).z());
      }
      t += st.duration_s;
      if (st.type == StepType::Rotate)
        turned_since_incline = Eigen::AngleAxisd(st.angle_rad, ps.axis_W).toRotationMatrix() * turned_since_incline;
      ps.t_end_s = t;
      ps.last_sample = plan.t_s.size() - 1;
      ps.min_corner_height_m = min_corner;
      double other = std::numeric_limits<double>::infinity();
      double bottom_max_abs = 0.0;
      for (int c = 0; c < 4; ++c) {
        const double z = (p + R * corners[static_cast<std::size_t>(c)]).z();
        bottom_max_abs = std::max(bottom_max_abs, std::abs(z));
        if (c != static_cast<int>(st.vertex)) other = std::min(other, z);
      }
      ps.min_other_bottom_height_m = other;

      // Stepping: once the object rests on its face again and its CoM has moved D.
      if (bottom_max_abs <= kOnFloorTolerance_m) {
        const Eigen::Vector2d moved = plan.p_WOcm.back().head<2>() - com_at_robot_step;
        if (moved.norm() >= sc.pivot.step_threshold_m) {
          plan.robot_steps.push_back({ps.index, t, moved});
          com_at_robot_step = plan.p_WOcm.back().head<2>();
        }
      }
      plan.steps.push_back(ps);
    }
  }

  double final_bottom = 0.0;
  for (int c = 0; c < 4; ++c)
    final_bottom = std::max(final_bottom, std::abs((p + R * corners[static_cast<std::size_t>(c)]).z()));
  plan.final_bottom_height_m = final_bottom;

  plan.displacement_m = plan.p_WOcm.back().head<2>() - plan.p_WOcm.front().head<2>();
  plan.final_yaw_rad = std::atan2(R(1, 0), R(0, 0));
  plan.duration_s = t;
  return plan;
}

Trace plan_trace(const Plan& plan) {
  Trace tr;
  for (const char* c : {"t", "obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz", "com_obj_x",
                        "com_obj_y", "com_obj_z", "rh_x", "rh_y", "rh_z", "lh_x", "lh_y", "lh_z"})
    tr.add_column(c);
  Eigen::Quaterniond prev = Eigen::Quaterniond::Identity();
  std::array<double, 17> row{};
  for (std::size_t i = 0; i < plan.t_s.size(); ++i) {
    Eigen::Quaterniond q(plan.R_WO[i]);
    q.normalize();
    if (q.dot(prev) < 0.0) q.coeffs() = -q.coeffs();  // keep the quaternion continuous in time
    prev = q;
    row = {plan.t_s[i],       plan.p_WO[i].x(),   plan.p_WO[i].y(),   plan.p_WO[i].z(),   q.w(),
           q.x(),             q.y(),              q.z(),              plan.p_WOcm[i].x(), plan.p_WOcm[i].y(),
           plan.p_WOcm[i].z(), plan.p_WRH[i].x(), plan.p_WRH[i].y(), plan.p_WRH[i].z(), plan.p_WLH[i].x(),
           plan.p_WLH[i].y(), plan.p_WLH[i].z()};
    tr.append_row(row);
  }
  return tr;
}

double PlanTimeline::run_time(double tau, bool after_pauses) const {
  double t = sequence_start_s + tau;
  for (const PlanPause& p : pauses)
    if (p.plan_t_s < tau || (after_pauses && p.plan_t_s == tau)) t += p.duration_s;
  return t;
}

double PlanTimeline::plan_time(double t) const {
  double tau = t - sequence_start_s;
  for (const PlanPause& p : pauses) {
    if (tau <= p.plan_t_s) break;
    tau = std::max(p.plan_t_s, tau - p.duration_s);  // inside the pause: frozen at its plan time
  }
  return tau;
}

// The pauses are in plan-time order, so every pause before k has been taken when k starts.
double PlanTimeline::pause_start_s(std::size_t k) const {
  double taken = 0.0;
  for (std::size_t j = 0; j < k; ++j) taken += pauses[j].duration_s;
  return sequence_start_s + pauses.at(k).plan_t_s + taken;
}

int PlanTimeline::pause_at(double t) const {
  double taken = 0.0;  // the pauses before k
  for (std::size_t k = 0; k < pauses.size(); ++k) {
    const double a = sequence_start_s + pauses[k].plan_t_s + taken;
    if (t > a && t <= a + pauses[k].duration_s) return static_cast<int>(k);
    taken += pauses[k].duration_s;
  }
  return -1;
}

double PlanTimeline::total_pause_s() const {
  double s = 0.0;
  for (const PlanPause& p : pauses) s += p.duration_s;
  return s;
}

}  // namespace pivotal::models
