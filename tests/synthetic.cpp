#include "synthetic.h"

#include "pivotal/models/check_macros.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <random>

#include "pivotal/models/constants.h"

namespace pivotal::testing {

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
}  // namespace

models::Trace synthetic_trace(const models::Scenario& sc, const models::Plan& plan, const SyntheticOptions& o) {
  const double g = kStandardGravity_mps2;
  const double M = o.true_mass_kg > 0 ? o.true_mass_kg : sc.object.mass_kg;
  const Eigen::Vector3d com_O = std::isnan(o.true_com_O.x()) ? sc.object.p_OOcm_O : o.true_com_O;
  const Eigen::Vector3d Mg(0, 0, -M * g);
  const double W = sc.robot.mass_kg * g;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const auto spike = [&]() -> Eigen::Vector3d {
    if (!(uni(rng) < o.spike_fraction)) return Eigen::Vector3d::Zero();
    Eigen::Vector3d d(noise(rng), noise(rng), noise(rng));
    return d.normalized() * (o.spike_min_N + (o.spike_max_N - o.spike_min_N) * uni(rng));
  };
  const auto noisy = [&](const Eigen::Vector3d& f) {
    return Eigen::Vector3d(f + o.force_noise_N * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  };

  models::Trace tr;
  std::vector<std::string> cols = {"t"};
  for (const auto* grp : {&models::kObjectPoseColumns, &models::kHandPointColumns, &models::kHandForceColumns,
                          &models::kRobotComColumns, &models::kFootColumns})
    cols.insert(cols.end(), grp->begin(), grp->end());
  if (o.floor_force) cols.insert(cols.end(), models::kFloorForceColumns.begin(), models::kFloorForceColumns.end());
  if (o.zmp) cols.insert(cols.end(), models::kZmpColumns.begin(), models::kZmpColumns.end());
  if (o.log_couples) cols.insert(cols.end(), {"rh_tx", "rh_ty", "rh_tz", "lh_tx", "lh_ty", "lh_tz"});
  if (o.log_contact_point) cols.insert(cols.end(), {"vtx_x", "vtx_y", "vtx_z"});
  for (auto& c : cols) tr.add_column(c);
  const Eigen::Vector2d sole_mid(0.0, 0.0);  // SPEC.md: the soles' midpoint at the world origin
  const double half = sc.robot.stance_width_m / 2;

  const models::Trace pose = models::plan_trace(plan);
  // The object's rates (world): angular velocity and acceleration, the CoM's acceleration.
  const std::size_t n_rows = plan.t_s.size();
  std::vector<Eigen::Vector3d> w(n_rows, Eigen::Vector3d::Zero()), al(n_rows, Eigen::Vector3d::Zero()),
      ag(n_rows, Eigen::Vector3d::Zero());
  if (o.dynamics && n_rows >= 3) {
    const auto com_at = [&](std::size_t i) { return Eigen::Vector3d(plan.p_WO[i] + plan.R_WO[i] * com_O); };
    for (std::size_t i = 1; i + 1 < n_rows; ++i) {
      const double dt = plan.t_s[i + 1] - plan.t_s[i - 1];
      const Eigen::AngleAxisd d(plan.R_WO[i + 1] * plan.R_WO[i - 1].transpose());
      w[i] = d.angle() * d.axis() / dt;
      const double h1 = plan.t_s[i] - plan.t_s[i - 1], h2 = plan.t_s[i + 1] - plan.t_s[i];
      ag[i] = 2.0 * ((com_at(i + 1) - com_at(i)) / h2 - (com_at(i) - com_at(i - 1)) / h1) / (h1 + h2);
    }
    for (std::size_t i = 1; i + 1 < n_rows; ++i) al[i] = (w[i + 1] - w[i - 1]) / (plan.t_s[i + 1] - plan.t_s[i - 1]);
  }
  const Eigen::Vector3d s2 = sc.object.size_m.cwiseProduct(sc.object.size_m);
  const Eigen::Matrix3d J_c_O = M / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal();
  std::vector<double> row;
  for (std::size_t i = 0; i < plan.t_s.size(); ++i) {
    const Eigen::Matrix3d& R = plan.R_WO[i];
    const Eigen::Vector3d& p = plan.p_WO[i];
    const Eigen::Vector3d pR = plan.p_WRH[i], pL = plan.p_WLH[i];
    const Eigen::Vector3d pg = p + R * com_O;
    const Eigen::Vector3d n = R.col(1);
    // Which single vertex is on the floor (exact planner poses); none: face contact.
    int vertex = -1, touching = 0;
    for (int v = 0; v < 4; ++v)
      if (std::abs((p + R * models::vertex_position_O(sc.object, static_cast<models::Vertex>(v))).z()) <=
          models::kOnFloorTolerance_m) {
        ++touching;
        vertex = v;
      }
    Eigen::Vector3d l = Eigen::Vector3d::Zero(), d = Eigen::Vector3d::Zero();
    const Eigen::Vector3d tR = R * o.couple_right_O, tL = R * o.couple_left_O;
    Eigen::Vector3d contact = p;  // where the floor's reaction acts (face contact: not logged as such)
    if (touching == 1) {
      const Eigen::Vector3d v = p + R * models::vertex_position_O(sc.object, static_cast<models::Vertex>(vertex)) +
                                Eigen::Vector3d(o.contact_offset_W.x(), o.contact_offset_W.y(), 0.0);
      contact = v;
      Eigen::Matrix<double, 3, 6> A;
      A << skew(pR + pL - 2 * v), skew(pR - pL);
      const Eigen::Matrix3d J_W = R * J_c_O * R.transpose();
      const Eigen::Vector3d inertial = J_W * al[i] + w[i].cross(J_W * w[i]) + (pg - v).cross(M * ag[i]);
      const Eigen::Vector3d b = inertial - (pg - v).cross(Mg) - tR - tL;
      const Eigen::Matrix<double, 6, 1> x = A.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(b);
      l = x.head<3>();
      d = x.tail<3>();
    }
    const Eigen::Vector3d fR = o.grip_N * n + l + d, fL = -o.grip_N * n + l - d;
    const Eigen::Vector3d f_floor = M * ag[i] - (fR + fL + Mg);
    // Balance control: the CoM that puts p_s at the soles' midpoint (inverse of eqs. 4-5 derived).
    const double sum_fz = fR.z() + fL.z();
    const double cx = (sole_mid.x() * (W + sum_fz) + pR.z() * fR.x() + pL.z() * fL.x() - pR.x() * fR.z() - pL.x() * fL.z()) / W;
    const double cy = (sole_mid.y() * (W + sum_fz) + pR.z() * fR.y() + pL.z() * fL.y() - pR.y() * fR.z() - pL.y() * fL.z()) / W;
    const Eigen::Vector3d fRlog = noisy(fR) + spike() + o.bias_right_N, fLlog = noisy(fL) + spike() + o.bias_left_N;
    row.clear();
    row.push_back(plan.t_s[i]);
    for (const char* c : {"obj_x", "obj_y", "obj_z", "obj_qw", "obj_qx", "obj_qy", "obj_qz"}) row.push_back(pose.column(c)[i]);
    for (const auto& v : {pR, pL}) row.insert(row.end(), {v.x(), v.y(), v.z()});
    for (const auto& f : {fRlog, fLlog}) row.insert(row.end(), {f.x(), f.y(), f.z()});
    row.insert(row.end(), {cx, cy, o.robot_com_height_m});
    row.insert(row.end(), {0.0, half, 0.0, 1.0, 0.0, -half, 0.0, 1.0});
    if (o.floor_force) {
      const Eigen::Vector3d fo = noisy(f_floor);
      row.insert(row.end(), {fo.x(), fo.y(), fo.z()});
    }
    if (o.zmp) row.insert(row.end(), {sole_mid.x(), sole_mid.y()});
    if (o.log_couples) row.insert(row.end(), {tR.x(), tR.y(), tR.z(), tL.x(), tL.y(), tL.z()});
    if (o.log_contact_point) row.insert(row.end(), {contact.x(), contact.y(), contact.z()});
    tr.append_row(row);
  }
  return tr;
}

models::Trace paper_log(const SyntheticOptions& options, const models::Scenario& scenario) {
  return synthetic_trace(scenario, models::plan_pivot(scenario), options);
}

void append_later(models::Trace& log, const models::Trace& more, double gap_s) {
  if (log.names.empty()) {
    log = more;
    return;
  }
  PIVOTAL_DEMAND_MSG(log.names == more.names, "append_later: traces of the same columns");
  const int tc = more.find("t");
  const double shift = log.column("t").back() + gap_s - more.column("t").front();
  for (std::size_t c = 0; c < more.names.size(); ++c)
    for (double v : more.columns[c]) log.columns[c].push_back(static_cast<int>(c) == tc ? v + shift : v);
}

models::Trace tiled(const models::Trace& tile, int copies, double gap_s) {
  models::Trace out;
  for (int k = 0; k < copies; ++k) append_later(out, tile, gap_s);
  return out;
}

}  // namespace pivotal::testing
