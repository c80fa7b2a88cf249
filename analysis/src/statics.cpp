#include "pivotal/analysis/statics.h"

#include "pivotal/models/error.h"

#include <Eigen/Geometry>
#include <cmath>

#include "pivotal/analysis/support.h"

namespace pivotal::analysis {

double friction_margin(const Eigen::Vector3d& f, const Eigen::Vector3d& n, double mu) {
  const double fn = f.dot(n);
  return mu * fn - (f - fn * n).norm();
}

std::array<double, 2> grip_friction_margins_without_pose(const std::array<HandForce, 2>& hands, double mu,
                                                          std::array<double, 2>* normal_N) {
  // The right hand presses the object towards the left hand, and vice versa.
  const Eigen::Vector3d d = hands[1].p_W - hands[0].p_W;
  const double len = d.norm();
  std::array<double, 2> m{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  if (!(len > 0.0)) return m;
  const Eigen::Vector3d n_right = d / len;
  m[0] = friction_margin(hands[0].f_W, n_right, mu);
  m[1] = friction_margin(hands[1].f_W, -n_right, mu);
  if (normal_N) *normal_N = {hands[0].f_W.dot(n_right), -hands[1].f_W.dot(n_right)};
  return m;
}

Eigen::Vector3d applied_force_W(double mass_kg, const std::array<HandForce, 2>& hands, double g) {
  return hands[0].f_W + hands[1].f_W + Eigen::Vector3d(0.0, 0.0, -mass_kg * g);
}

double force_balance_residual_N(const Eigen::Vector3d& f_floor_W, const Eigen::Vector3d& applied_W) {
  return (f_floor_W + applied_W).norm();
}

std::string StaticsOptions::validate() const {
  if (const std::string e = contact.validate(); !e.empty()) return e;
  if (!(gravity_mps2 > 0.0) || !std::isfinite(gravity_mps2)) return "gravity must be positive";
  return {};
}

ObjectStatics object_statics(const models::Scenario& sc, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                             const std::array<HandForce, 2>& hands, const std::optional<Eigen::Vector3d>& f_floor_W,
                             const StaticsOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError("statics options", 0, 0, why);
  const models::BoxObject& box = sc.object;
  ObjectStatics s;
  s.contact = classify_contact(box, R_WO, p_WO, opt.contact);
  const Eigen::Vector3d Mg(0.0, 0.0, -box.mass_kg * opt.gravity_mps2);
  const Eigen::Vector3d p_Wg = p_WO + R_WO * box.p_OOcm_O;
  const Eigen::Vector3d F_applied = applied_force_W(box.mass_kg, hands, opt.gravity_mps2);  // all but the floor
  s.floor_logged = f_floor_W.has_value();
  s.f_floor_W = s.floor_logged ? *f_floor_W : Eigen::Vector3d(-F_applied);
  if (s.floor_logged) s.force_residual_N = force_balance_residual_N(s.f_floor_W, F_applied);

  // Eq. (3) as printed: positions from the world origin, no floor term.
  s.printed_eq3_residual_Nm = (hands[0].p_W.cross(hands[0].f_W) + hands[1].p_W.cross(hands[1].f_W) + p_Wg.cross(Mg)).norm();

  const auto vertex_W = [&](int i) {
    return Eigen::Vector3d(p_WO + R_WO * models::vertex_position_O(box, static_cast<models::Vertex>(i)));
  };
  const auto moment_about = [&](const Eigen::Vector3d& c) {
    return Eigen::Vector3d((hands[0].p_W - c).cross(hands[0].f_W) + (hands[1].p_W - c).cross(hands[1].f_W) +
                           (p_Wg - c).cross(Mg));
  };
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  switch (s.contact.mode) {
    case ContactMode::Vertex:
      s.p_WC = vertex_W(s.contact.vertex);
      s.moment_residual_Nm = moment_about(s.p_WC).norm();
      s.weight_moment_Nm = (p_Wg - s.p_WC).cross(Mg).norm();
      break;
    case ContactMode::Edge: {
      const Eigen::Vector3d a = vertex_W(s.contact.edge[0]), b = vertex_W(s.contact.edge[1]);
      s.p_WC = (a + b) / 2;
      s.moment_residual_Nm = std::abs(moment_about(a).dot((b - a).normalized()));
      s.weight_moment_Nm = std::abs((p_Wg - a).cross(Mg).dot((b - a).normalized()));
      break;
    }
    case ContactMode::Face: {
      s.p_WC = p_WO;
      // Where the floor's resultant must act: horizontal moments about it vanish.
      const Eigen::Vector3d M0 = moment_about(Eigen::Vector3d::Zero());
      const double Fz = F_applied.z();
      if (Fz < 0.0) {
        s.floor_cop_W = {-M0.y() / Fz, M0.x() / Fz};
        std::vector<Eigen::Vector2d> foot;
        for (int i = 0; i < 4; ++i) foot.push_back(vertex_W(i).head<2>());
        s.tipping_margin_m = signed_margin(convex_hull(foot), s.floor_cop_W).signed_distance_m;
      }
      break;
    }
    case ContactMode::Airborne:
    case ContactMode::Penetrating: break;
  }
  if (s.contact.mode != ContactMode::Airborne) {
    s.floor_normal_N = s.f_floor_W.dot(up);
    s.floor_friction_margin_N = friction_margin(s.f_floor_W, up, sc.floor.friction);
  }
  // Grip: the side faces' inward normals are +y_O (right hand, on the -y face) and -y_O.
  const Eigen::Vector3d n_right = R_WO.col(1);
  s.grip_normal_N = {hands[0].f_W.dot(n_right), -hands[1].f_W.dot(n_right)};
  s.grip_friction_margin_N = {friction_margin(hands[0].f_W, n_right, sc.grasp.friction),
                              friction_margin(hands[1].f_W, -n_right, sc.grasp.friction)};
  return s;
}

}  // namespace pivotal::analysis
